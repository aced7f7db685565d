#pragma once
// Whole-file writes that a reader never sees half done: the bytes go to "<target>.tmp", are flushed
// and fsync'ed, and the temporary is renamed over the target (rename is atomic on POSIX). A crash or
// a full disk leaves either the previous file or the new one, never a torn one. Every output that is
// rewritten as a whole (VTU frames, the .pvd collection, summary.json) goes through this one helper.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace scribesph::io {

// A file being written. Nothing appears at `target` until commit(); an AtomicFile destroyed without
// commit() (an exception on the way) removes its temporary. Writes are buffered, so many small
// write() calls are cheap. Every I/O failure throws RunError naming the path and the system's reason.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t size);
  void write(std::string_view text) { write(text.data(), text.size()); }

  // Flushes, fsyncs, closes and renames the temporary over the target, then fsyncs the directory so
  // the rename itself survives a power cut. After commit() the object accepts no more writes.
  void commit();

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return temporary_; }

 private:
  void flush_buffer();

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  int fd_ = -1;
  std::string buffer_;
  bool committed_ = false;
};

// The whole of `contents` as the new content of `target`, atomically.
void write_file_atomically(const std::filesystem::path& target, std::string_view contents);

// The temporary name used for `target`: "<target>.tmp".
std::filesystem::path temporary_path(const std::filesystem::path& target);

namespace detail {
// RunError "cannot <action> '<path>': <strerror(err)>".
[[noreturn]] void throw_io_error(std::string_view action, const std::filesystem::path& path, int err);
// write(2) until all bytes are out, retrying on EINTR and short writes; throws RunError on failure.
void write_all(int fd, const void* data, std::size_t size, const std::filesystem::path& path);
}  // namespace detail

}  // namespace scribesph::io
