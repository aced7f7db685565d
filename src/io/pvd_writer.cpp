#include "io/pvd_writer.hpp"

#include <cerrno>
#include <charconv>
#include <fstream>
#include <iterator>
#include <optional>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/vtu_writer.hpp"

namespace scribesph::io {

namespace {

std::string xml_unescape(std::string_view text) {
  static constexpr std::pair<std::string_view, char> entities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string plain;
  for (std::size_t i = 0; i < text.size();) {
    bool replaced = false;
    for (const auto& [entity, c] : entities) {
      if (text.substr(i, entity.size()) == entity) {
        plain += c;
        i += entity.size();
        replaced = true;
        break;
      }
    }
    if (!replaced) plain += text[i++];
  }
  return plain;
}

// The value of attribute `name` in the tag text `tag`, or nullopt.
std::optional<std::string_view> attribute(std::string_view tag, std::string_view name) {
  const std::string key = fmt::format(" {}=\"", name);
  const std::size_t start = tag.find(key);
  if (start == std::string_view::npos) return std::nullopt;
  const std::size_t value_start = start + key.size();
  const std::size_t end = tag.find('"', value_start);
  if (end == std::string_view::npos) return std::nullopt;
  return tag.substr(value_start, end - value_start);
}

// The <DataSet .../> entries of a collection written by rewrite(): one tag per line, our spelling.
std::vector<PvdWriter::Entry> read_entries(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::throw_io_error("open", path, errno);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.find("<VTKFile type=\"Collection\"") == std::string::npos) {
    throw RunError(fmt::format("cannot resume '{}': not a ParaView collection", path.string()));
  }
  std::vector<PvdWriter::Entry> entries;
  for (std::size_t pos = text.find("<DataSet "); pos != std::string::npos;
       pos = text.find("<DataSet ", pos + 1)) {
    const std::size_t end = text.find("/>", pos);
    const std::string_view tag = std::string_view(text).substr(pos, end - pos);
    const auto time = attribute(tag, "timestep");
    const auto file = attribute(tag, "file");
    double time_s = 0.0;
    if (end == std::string::npos || !time || !file ||
        std::from_chars(time->data(), time->data() + time->size(), time_s).ec != std::errc()) {
      throw RunError(fmt::format("cannot resume '{}': unreadable <DataSet> entry", path.string()));
    }
    entries.push_back({time_s, xml_unescape(*file)});
  }
  return entries;
}

}  // namespace

std::string frame_file_name(std::size_t index) { return fmt::format("frame_{:06d}.vtu", index); }
std::string pvtu_file_name(std::size_t index) { return fmt::format("frame_{:06d}.pvtu", index); }
std::string piece_file_name(std::size_t index, int rank) { return fmt::format("frame_{:06d}_p{:04d}.vtu", index, rank); }

PvdWriter::PvdWriter(std::filesystem::path pvd_path, std::vector<Entry> entries)
    : path_(std::move(pvd_path)), entries_(std::move(entries)) {}

PvdWriter::PvdWriter(std::filesystem::path pvd_path) : path_(std::move(pvd_path)) { rewrite(); }

PvdWriter PvdWriter::resume(std::filesystem::path pvd_path, double keep_until_s) {
  if (!std::filesystem::exists(pvd_path)) return PvdWriter(std::move(pvd_path));
  std::vector<Entry> entries = read_entries(pvd_path);
  const std::size_t found = entries.size();
  std::erase_if(entries, [keep_until_s](const Entry& e) { return e.time_s > keep_until_s; });
  PvdWriter writer(std::move(pvd_path), std::move(entries));
  if (writer.entries_.size() != found) writer.rewrite();
  return writer;
}

void PvdWriter::add(double time_s, const std::filesystem::path& frame) {
  const std::filesystem::path folder = std::filesystem::absolute(path_).parent_path();
  const std::filesystem::path relative =
      std::filesystem::absolute(frame).lexically_normal().lexically_relative(folder.lexically_normal());
  entries_.push_back({time_s, relative.generic_string()});
  try {
    rewrite();
  } catch (...) {
    entries_.pop_back();  // the file on disk still lists the frames before this one
    throw;
  }
}

void PvdWriter::rewrite() const {
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  auto out = std::back_inserter(xml);
  for (const Entry& entry : entries_) {
    fmt::format_to(out, "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", entry.time_s,
                   detail::xml_escape(entry.file));
  }
  xml += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(path_, xml);
}

}  // namespace scribesph::io
