#pragma once
// Field frames of a run: frames/frame_NNNNNN.vtu (every particle, eroded ones flagged by `failed`)
// and the frames.pvd collection. Fields and their meaning: docs/outputs.md.
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "io/pvd_writer.hpp"
#include "io/vtu_writer.hpp"
#include "sph/particles.hpp"

namespace scribesph::driver {

class FrameWriter {
 public:
  explicit FrameWriter(const std::filesystem::path& output_directory);
  // For a restart: continues the frames of an interrupted run, of which `frames_written` were
  // written up to the checkpoint, the last at `last_frame_time` (frames.pvd is cut back to them; the
  // frame files after them are overwritten as the run comes to them again).
  FrameWriter(const std::filesystem::path& output_directory, std::size_t frames_written, double last_frame_time);

  void write(const sph::Particles& p, double time);

  // A distributed run's frame as pieces (docs/mpi.md, Frames), after every process has written
  // its piece of this frame (write_frame_piece, index count()): writes frames/frame_NNNNNN.pvtu
  // joining the `ranks` pieces, which have `fields`, and adds it to frames.pvd. Rank 0 only.
  void add_pieces(double time, int ranks, std::span<const io::PointField> fields);
  std::size_t count() const { return count_; }
  double last_time() const { return last_time_; }
  // The newest frame's file (empty before the first).
  std::filesystem::path last() const;

 private:
  std::filesystem::path dir_;
  io::PvdWriter pvd_;
  std::size_t count_ = 0;
  double last_time_ = -1.0;
  bool pieces_ = false;  // the frames are .pvtu (last() names them)
};

// A process's piece of frame `index` of a distributed run: its owned particles (the first `owned`
// of `p`) with the frame's fields and an Int32 "id", as frames/frame_NNNNNN_pRRRR.vtu in
// `output_directory`. Returns the piece's fields (names and types) for the .pvtu.
std::vector<io::PointField> write_frame_piece(const std::filesystem::path& output_directory,
                                              const sph::Particles& p, std::size_t owned, double time,
                                              std::size_t index, int rank);

}  // namespace scribesph::driver
