#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::io {

namespace {
// Large enough that a frame of a million particles is a few hundred write(2) calls, small enough
// that no output needs a buffer the size of the file.
constexpr std::size_t buffer_capacity = 1 << 20;
}  // namespace

namespace detail {

void throw_io_error(std::string_view action, const std::filesystem::path& path, int err) {
  throw RunError(fmt::format("cannot {} '{}': {}", action, path.string(),
                             std::error_code(err, std::generic_category()).message()));
}

void write_all(int fd, const void* data, std::size_t size, const std::filesystem::path& path) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(fd, bytes, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      throw_io_error("write", path, errno);
    }
    if (written == 0) throw_io_error("write", path, ENOSPC);  // no progress: treat as a full disk
    bytes += written;
    size -= static_cast<std::size_t>(written);
  }
}

}  // namespace detail

std::filesystem::path temporary_path(const std::filesystem::path& target) {
  std::filesystem::path tmp = target;
  tmp += ".tmp";
  return tmp;
}

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temporary_(temporary_path(target_)) {
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) detail::throw_io_error("create", temporary_, errno);
  buffer_.reserve(buffer_capacity);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(temporary_.c_str());
}

void AtomicFile::write(const void* data, std::size_t size) {
  if (committed_) throw std::logic_error("AtomicFile::write after commit: " + target_.string());
  if (size == 0) return;
  if (buffer_.size() + size > buffer_capacity) {
    flush_buffer();
    if (size >= buffer_capacity) {  // a large block goes straight out, no copy
      detail::write_all(fd_, data, size, temporary_);
      return;
    }
  }
  buffer_.append(static_cast<const char*>(data), size);
}

void AtomicFile::flush_buffer() {
  detail::write_all(fd_, buffer_.data(), buffer_.size(), temporary_);
  buffer_.clear();
}

void AtomicFile::commit() {
  if (committed_) return;
  flush_buffer();
  if (::fsync(fd_) != 0) detail::throw_io_error("sync", temporary_, errno);
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) detail::throw_io_error("close", temporary_, errno);
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) {
    detail::throw_io_error("rename to '" + target_.string() + "'", temporary_, errno);
  }
  committed_ = true;
  // Make the rename durable. Best effort: some file systems refuse fsync on a directory, and the
  // data itself is already safe.
  std::filesystem::path directory = target_.parent_path();
  if (directory.empty()) directory = ".";
  const int dir_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

void write_file_atomically(const std::filesystem::path& target, std::string_view contents) {
  AtomicFile file(target);
  file.write(contents);
  file.commit();
}

}  // namespace scribesph::io
