#include "driver/run_folder.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <system_error>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/case_reader.hpp"
#include "io/free_space.hpp"

namespace scribesph::driver {
namespace fs = std::filesystem;
namespace {

// The folder must be creatable and writable, and not hold an earlier result unless forced. `key`
// names where the folder came from, "<case file>: output.directory" or "... --out", for the messages.
void prepare_output_directory(const fs::path& dir, bool force, const std::string& key) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw InputError(fmt::format("{}: '{}' exists and is not a folder", key, dir.string()));
    }
    if (!fs::is_empty(dir, ec) && !force) {
      throw InputError(fmt::format(
          "{}: '{}' already holds files; choose another folder or pass --force to "
          "overwrite", key, dir.string()));
    }
  } else {
    fs::create_directories(dir, ec);
    if (ec) {
      throw InputError(fmt::format("{}: cannot create '{}': {}", key, dir.string(), ec.message()));
    }
  }
  const fs::path probe = dir / ".scribesph-write-test";
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (!f) throw InputError(fmt::format("{}: '{}' is not writable", key, dir.string()));
  std::fclose(f);
  fs::remove(probe, ec);
}

}  // namespace

setup::Case case_to_run(const setup::Case& input, const RunOptions& options, const RestartPoint* restart) {
  setup::Case c = restart ? restart->c : input;
  if (!options.output_directory.empty()) {
    if (restart && fs::weakly_canonical(options.output_directory) != fs::weakly_canonical(c.output.directory)) {
      throw InputError(fmt::format("--out {} --restart {}: a restarted run continues in the checkpoint's folder; "
                                   "leave out --out",
                                   options.output_directory.string(), restart->file.string()));
    }
    c.output.directory = options.output_directory.string();
  }
  return c;
}

RunFolder prepare_output(const setup::Case& c, const RunOptions& options, std::size_t particles,
                         const RestartPoint* restart) {
  RunFolder folder;
  folder.dir = c.output.directory;
  const std::string key =
      fmt::format("{}: {}", c.source, options.output_directory.empty() ? "output.directory" : "--out");
  // Room for the first frames and two checkpoints (the old one stays until the new one is complete).
  io::require_free_space(folder.dir,
                         2 * io::frame_bytes_estimate(particles) + 2 * io::checkpoint_bytes_estimate(particles), key,
                         "two frames and two checkpoints");
  prepare_output_directory(folder.dir, restart ? true : options.force, key);
  folder.resolved_case = io::write_resolved_case(c);
  if (!restart) io::write_file_atomically(folder.dir / "case.toml", folder.resolved_case);
  return folder;
}

}  // namespace scribesph::driver
