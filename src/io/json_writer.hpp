#pragma once
// summary.json and other JSON files: written atomically (see atomic_file.hpp), read leniently.
#include <filesystem>

#include <nlohmann/json.hpp>

namespace scribesph::io {

// Writes `value` to `path` as indented JSON followed by a newline, atomically. Doubles are written
// so that they read back bit for bit; NaN and infinity become null (JSON has no spelling for them).
// Invalid UTF-8 in strings is replaced rather than refused, so a summary is never lost to a name.
// Throws RunError naming the path on I/O failure.
void write_json(const std::filesystem::path& path, const nlohmann::json& value, int indent = 2);

// The JSON file at `path`, or null when it is missing or does not parse (a torn or foreign file
// counts as not there).
nlohmann::json read_json(const std::filesystem::path& path);

}  // namespace scribesph::io
