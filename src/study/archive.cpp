#include "study/archive.hpp"

#include <fmt/format.h>

#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/case_hash.hpp"
#include "io/case_reader.hpp"
#include "io/json_writer.hpp"

namespace scribesph::study {
namespace fs = std::filesystem;
namespace {

constexpr const char* record_name = "archive.json";

nlohmann::json record(const ResolvedVariant& v) {
  return {{"variant", v.variant.name}, {"case_hash", archive_key(v)}, {"results_version", results_version}};
}

// forces.csv with at most `rows` data rows: every k-th, and the row of the largest F_n (column
// fn_N) so that the archived history keeps the peak summary.json reports.
std::string decimated_forces(const std::string& text, std::size_t rows) {
  std::istringstream in(text);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> data;
  while (std::getline(in, line)) {
    if (!line.empty()) data.push_back(line);
  }
  if (data.size() <= rows) return text;
  std::size_t fn_column = 0;
  {
    std::istringstream h(header);
    std::string name;
    for (std::size_t c = 0; std::getline(h, name, ','); ++c) {
      if (name == "fn_N") fn_column = c;
    }
  }
  const auto fn_of = [&](const std::string& row) {
    std::istringstream r(row);
    std::string cell;
    for (std::size_t c = 0; c <= fn_column && std::getline(r, cell, ','); ++c) {
    }
    return std::strtod(cell.c_str(), nullptr);
  };
  std::size_t peak = 0;
  for (std::size_t i = 1; i < data.size(); ++i) {
    if (fn_of(data[i]) > fn_of(data[peak])) peak = i;
  }
  const std::size_t step = (data.size() + rows - 1) / rows;
  std::string out = header + "\n";
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (i % step == 0 || i == peak || i + 1 == data.size()) out += data[i] + "\n";
  }
  return out;
}

}  // namespace

std::string archive_key(const ResolvedVariant& v) {
  setup::Case c = v.resolved;
  c.source.clear();
  c.output.directory.clear();
  return io::case_hash(io::write_resolved_case(c));
}

bool is_archived(const fs::path& archive, const ResolvedVariant& v) {
  const fs::path dir = archive / v.variant.name;
  const nlohmann::json r = read_json(dir / record_name);
  return !r.is_null() && r == record(v) && read_json(dir / "summary.json").is_object();
}

void archive_run(const fs::path& archive, const ResolvedVariant& v, const fs::path& run) {
  const fs::path dir = archive / v.variant.name;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RunError(fmt::format("cannot create the archive folder '{}': {}", dir.string(), ec.message()));
  fs::remove(dir / record_name, ec);  // no record while the files change: a torn archive is not taken
  for (const char* name : {"summary.json", "case.toml", "groove.csv"}) {
    const std::string text = read_text(run / name);
    if (!text.empty()) io::write_file_atomically(dir / name, text);
  }
  if (const std::string forces = read_text(run / "forces.csv"); !forces.empty()) {
    io::write_file_atomically(dir / "forces.csv", decimated_forces(forces, archive_force_rows));
  }
  io::write_json(dir / record_name, record(v));
}

}  // namespace scribesph::study
