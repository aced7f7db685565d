#include "io/vtu_writer.hpp"

#include <bit>
#include <iterator>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "io/pvd_writer.hpp"

namespace scribesph::io {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is written as three packed doubles");

namespace {

constexpr std::uint8_t vtk_vertex = 1;  // VTK's cell type VTK_VERTEX
using BlockHeader = std::uint64_t;      // header_type="UInt64": each block starts with its byte count

// One array of the appended block: where its values come from and how many bytes one point has.
struct Block {
  const char* data;  // nullptr: generated (cell arrays)
  std::size_t bytes_per_point;
};

// The bytes of one field for the points written, in order, preceded by the block header.
void write_block(AtomicFile& file, const Block& block, std::size_t points,
                 const std::vector<std::size_t>* subset) {
  const BlockHeader bytes = static_cast<BlockHeader>(points * block.bytes_per_point);
  file.write(&bytes, sizeof bytes);
  if (subset == nullptr) {
    file.write(block.data, points * block.bytes_per_point);
    return;
  }
  for (const std::size_t index : *subset) {
    file.write(block.data + index * block.bytes_per_point, block.bytes_per_point);
  }
}

// Point k of the output is cell k: connectivity k, offset k+1, type VTK_VERTEX.
void write_vertex_cells(AtomicFile& file, std::size_t points) {
  BlockHeader bytes = static_cast<BlockHeader>(points * sizeof(std::int64_t));
  file.write(&bytes, sizeof bytes);
  for (std::size_t k = 0; k < points; ++k) {
    const auto connectivity = static_cast<std::int64_t>(k);
    file.write(&connectivity, sizeof connectivity);
  }
  file.write(&bytes, sizeof bytes);
  for (std::size_t k = 0; k < points; ++k) {
    const auto offset = static_cast<std::int64_t>(k + 1);
    file.write(&offset, sizeof offset);
  }
  bytes = static_cast<BlockHeader>(points * sizeof(std::uint8_t));
  file.write(&bytes, sizeof bytes);
  for (std::size_t k = 0; k < points; ++k) file.write(&vtk_vertex, sizeof vtk_vertex);
}

std::string data_array_tag(std::string_view type, std::string_view name, int components,
                           std::uint64_t offset) {
  return fmt::format(
      "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" "
      "offset=\"{}\"/>\n",
      type, detail::xml_escape(name), components, offset);
}

}  // namespace

namespace detail {

std::string xml_escape(std::string_view text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&apos;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

}  // namespace detail

const char* vtk_type_name(PointField::Type type) {
  switch (type) {
    case PointField::Type::Float64:
      return "Float64";
    case PointField::Type::Int32:
      return "Int32";
    case PointField::Type::UInt8:
      return "UInt8";
  }
  throw std::invalid_argument("unknown PointField::Type");
}

std::size_t value_size(PointField::Type type) {
  switch (type) {
    case PointField::Type::Float64:
      return sizeof(double);
    case PointField::Type::Int32:
      return sizeof(std::int32_t);
    case PointField::Type::UInt8:
      return sizeof(std::uint8_t);
  }
  throw std::invalid_argument("unknown PointField::Type");
}

VtuFrame::VtuFrame(std::span<const Vec3> positions) : positions_(positions) {}

namespace {
void require_size(std::string_view name, std::size_t values, std::size_t expected) {
  if (values != expected) {
    throw std::invalid_argument(
        fmt::format("VTU field '{}' has {} values, expected {}", name, values, expected));
  }
}
}  // namespace

VtuFrame& VtuFrame::add_scalar(std::string name, std::span<const double> values) {
  require_size(name, values.size(), positions_.size());
  return add_field({std::move(name), PointField::Type::Float64, 1, values.data()});
}

VtuFrame& VtuFrame::add_scalar(std::string name, std::span<const std::int32_t> values) {
  require_size(name, values.size(), positions_.size());
  return add_field({std::move(name), PointField::Type::Int32, 1, values.data()});
}

VtuFrame& VtuFrame::add_scalar(std::string name, std::span<const std::uint8_t> values) {
  require_size(name, values.size(), positions_.size());
  return add_field({std::move(name), PointField::Type::UInt8, 1, values.data()});
}

VtuFrame& VtuFrame::add_vector(std::string name, std::span<const Vec3> values) {
  require_size(name, values.size(), positions_.size());
  return add_field({std::move(name), PointField::Type::Float64, 3, values.data()});
}

VtuFrame& VtuFrame::add_components(std::string name, std::span<const double> values, int components) {
  if (components >= 1) require_size(name, values.size(), positions_.size() * components);
  return add_field({std::move(name), PointField::Type::Float64, components, values.data()});
}

VtuFrame& VtuFrame::add_field(PointField field) {
  if (field.name.empty()) throw std::invalid_argument("VTU field without a name");
  if (field.components < 1 || field.components > 9) {
    throw std::invalid_argument(
        fmt::format("VTU field '{}' has {} components, not 1..9", field.name, field.components));
  }
  if (field.data == nullptr && !positions_.empty()) {
    throw std::invalid_argument(fmt::format("VTU field '{}' has no data", field.name));
  }
  for (const PointField& existing : fields_) {
    if (existing.name == field.name) {
      throw std::invalid_argument(fmt::format("VTU field '{}' added twice", field.name));
    }
  }
  value_size(field.type);  // refuses an out-of-range enum value now, not while writing
  fields_.push_back(std::move(field));
  return *this;
}

VtuFrame& VtuFrame::select(std::vector<std::size_t> indices) {
  for (const std::size_t index : indices) {
    if (index >= positions_.size()) {
      throw std::invalid_argument(
          fmt::format("VTU subset index {} is outside the {} points", index, positions_.size()));
    }
  }
  subset_ = std::move(indices);
  return *this;
}

VtuFrame& VtuFrame::exclude_flagged(std::span<const std::uint8_t> flags) {
  require_size("exclusion flags", flags.size(), positions_.size());
  std::vector<std::size_t> kept;
  kept.reserve(flags.size());
  for (std::size_t i = 0; i < flags.size(); ++i) {
    if (flags[i] == 0) kept.push_back(i);
  }
  subset_ = std::move(kept);
  return *this;
}

VtuFrame& VtuFrame::set_time(double time_s) {
  time_s_ = time_s;
  return *this;
}

void VtuFrame::write(const std::filesystem::path& path) const {
  const std::size_t points = points_written();
  const std::vector<std::size_t>* subset = subset_ ? &*subset_ : nullptr;

  // The XML part: every array's offset is the running size of the blocks before it.
  std::uint64_t offset = 0;
  const auto next_offset = [&offset, points](std::size_t bytes_per_point) {
    const std::uint64_t here = offset;
    offset += sizeof(BlockHeader) + points * bytes_per_point;
    return here;
  };
  std::string xml;
  auto out = std::back_inserter(xml);
  fmt::format_to(out,
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"{}\" "
                 "header_type=\"UInt64\">\n"
                 "  <UnstructuredGrid>\n",
                 std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian");
  if (time_s_) {
    fmt::format_to(out,
                   "    <FieldData>\n"
                   "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
                   "format=\"ascii\">{}</DataArray>\n"
                   "    </FieldData>\n",
                   *time_s_);
  }
  fmt::format_to(out, "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n      <PointData>\n", points,
                 points);
  for (const PointField& field : fields_) {
    xml += data_array_tag(vtk_type_name(field.type), field.name, field.components,
                          next_offset(field.components * value_size(field.type)));
  }
  xml += "      </PointData>\n      <Points>\n";
  xml += data_array_tag("Float64", "Points", 3, next_offset(sizeof(Vec3)));
  xml += "      </Points>\n      <Cells>\n";
  xml += data_array_tag("Int64", "connectivity", 1, next_offset(sizeof(std::int64_t)));
  xml += data_array_tag("Int64", "offsets", 1, next_offset(sizeof(std::int64_t)));
  xml += data_array_tag("UInt8", "types", 1, next_offset(sizeof(std::uint8_t)));
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n    _";

  // The binary part, in the same order as the offsets above.
  AtomicFile file(path);
  file.write(xml);
  for (const PointField& field : fields_) {
    write_block(file, {static_cast<const char*>(field.data), field.components * value_size(field.type)},
                points, subset);
  }
  write_block(file, {reinterpret_cast<const char*>(positions_.data()), sizeof(Vec3)}, points, subset);
  write_vertex_cells(file, points);
  file.write("\n  </AppendedData>\n</VTKFile>\n");
  file.commit();
}

void write_pvtu(const std::filesystem::path& path, std::span<const PointField> fields, std::size_t index,
                int pieces) {
  std::string xml =
      "<?xml version=\"1.0\"?>\n" +
      fmt::format("<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"{}\" header_type=\"UInt64\">\n",
                  std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian") +
      "  <PUnstructuredGrid GhostLevel=\"0\">\n    <PPointData>\n";
  for (const PointField& field : fields) {
    xml += fmt::format("      <PDataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"/>\n",
                       vtk_type_name(field.type), detail::xml_escape(field.name), field.components);
  }
  xml += "    </PPointData>\n    <PPoints>\n      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n"
         "    </PPoints>\n";
  for (int r = 0; r < pieces; ++r) xml += fmt::format("    <Piece Source=\"{}\"/>\n", piece_file_name(index, r));
  xml += "  </PUnstructuredGrid>\n</VTKFile>\n";
  AtomicFile file(path);
  file.write(xml);
  file.commit();
}

void write_vtu(const std::filesystem::path& path, std::span<const Vec3> points,
               std::span<const PointField> fields) {
  VtuFrame frame(points);
  for (const PointField& field : fields) frame.add_field(field);
  frame.write(path);
}

}  // namespace scribesph::io
