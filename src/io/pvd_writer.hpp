#pragma once
// The .pvd collection that ties the frames of a run together for ParaView: one <DataSet> per frame
// with its simulated time and its file. Rewritten atomically after every frame, so it is valid at
// any moment, also while the run goes on or after it crashed.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace scribesph::io {

class PvdWriter {
 public:
  struct Entry {
    double time_s;
    std::string file;  // relative to the .pvd's folder, with '/' separators
  };

  // A collection at `pvd_path` with no frames yet; the file is written at once (an empty, valid
  // collection) and replaces any earlier one.
  explicit PvdWriter(std::filesystem::path pvd_path);

  // For a restart: reads the collection this class wrote at `pvd_path` and keeps the frames with
  // time <= keep_until_s (those written up to the checkpoint), rewriting the file if any were
  // dropped. A missing file gives an empty collection; a file that is not ours throws RunError.
  static PvdWriter resume(std::filesystem::path pvd_path, double keep_until_s);

  // Registers a frame that has been written and rewrites the collection. `frame` is a path as the
  // caller would open it (absolute or relative to the working directory); it is stored relative to
  // the .pvd's folder. Throws RunError on I/O failure.
  void add(double time_s, const std::filesystem::path& frame);

  const std::vector<Entry>& entries() const { return entries_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  PvdWriter(std::filesystem::path pvd_path, std::vector<Entry> entries);
  void rewrite() const;

  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

// The file name of frame number `index`: "frame_000012.vtu" (zero-padded to six digits, so the
// names sort in time order).
std::string frame_file_name(std::size_t index);
// A distributed run's frame as pieces: "frame_000012.pvtu" joining "frame_000012_p0003.vtu", ...
std::string pvtu_file_name(std::size_t index);
std::string piece_file_name(std::size_t index, int rank);

}  // namespace scribesph::io
