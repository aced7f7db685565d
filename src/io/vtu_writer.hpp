#pragma once
// Field frames for ParaView: a point cloud as a VTK XML UnstructuredGrid (.vtu), binary.
//
// Layout: every array lives in one <AppendedData encoding="raw"> block, each array preceded by its
// size in bytes as a UInt64 (header_type="UInt64"), in the machine's byte order (little-endian on
// every machine we build for), no compression. Each point is a VTK_VERTEX cell, so ParaView shows the
// points with any representation. The file is written atomically (atomic_file.hpp): a reader never
// sees half a frame.
//
// This knows nothing of particles: the caller hands in positions and named arrays.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec3.hpp"

namespace scribesph::io {

// One named array of per-point values: `components` values of `type` per point, point after point,
// for every point of the cloud (a subset, if any, is applied when writing).
struct PointField {
  enum class Type : std::uint8_t { Float64, Int32, UInt8 };
  std::string name;
  Type type = Type::Float64;
  int components = 1;          // 1 scalar, 3 vector, 6 or 9 tensor (ParaView's conventions)
  const void* data = nullptr;  // not owned; must live until the frame is written
};

// The VTK type name ("Float64", "Int32", "UInt8") and the size of one value in bytes.
const char* vtk_type_name(PointField::Type type);
std::size_t value_size(PointField::Type type);

// A frame being put together. It holds views, not copies: the arrays must outlive write().
//   VtuFrame frame(positions);
//   frame.add_vector("velocity", velocities).add_scalar("damage", damage)
//        .add_scalar("failed", failed).exclude_flagged(failed).set_time(t);
//   frame.write(dir / "frame_000012.vtu");
// Sizes that do not match the positions, empty or repeated names, or a component count outside 1..9
// are programming errors: std::invalid_argument.
class VtuFrame {
 public:
  explicit VtuFrame(std::span<const Vec3> positions);

  VtuFrame& add_scalar(std::string name, std::span<const double> values);
  VtuFrame& add_scalar(std::string name, std::span<const std::int32_t> values);
  VtuFrame& add_scalar(std::string name, std::span<const std::uint8_t> values);
  VtuFrame& add_vector(std::string name, std::span<const Vec3> values);
  // `components` doubles per point, e.g. a stress tensor as 6 (xx, yy, zz, xy, yz, xz) or 9 values.
  VtuFrame& add_components(std::string name, std::span<const double> values, int components);
  // Any field; `field.data` must hold positions.size() * components values.
  VtuFrame& add_field(PointField field);

  // Writes only the points with these indices, in this order (replaces any earlier selection).
  VtuFrame& select(std::vector<std::size_t> indices);
  // Writes only the points whose flag is 0 (e.g. leaves out failed or eroded particles).
  VtuFrame& exclude_flagged(std::span<const std::uint8_t> flags);
  // Records the simulated time as the frame's TimeValue field data (ParaView shows it).
  VtuFrame& set_time(double time_s);

  std::size_t points_written() const { return subset_ ? subset_->size() : positions_.size(); }
  std::span<const PointField> fields() const { return fields_; }

  // Throws RunError naming the path on any I/O failure (missing directory, full disk, ...); the
  // previous file at `path`, if any, is then left as it was.
  void write(const std::filesystem::path& path) const;

 private:
  std::span<const Vec3> positions_;
  std::vector<PointField> fields_;
  std::optional<std::vector<std::size_t>> subset_;
  std::optional<double> time_s_;
};

namespace detail {
// `text` with &, <, >, " and ' replaced by their XML entities, for attribute values.
std::string xml_escape(std::string_view text);
}  // namespace detail

// The parallel file (.pvtu) that joins the pieces piece_file_name(index, r), r = 0 .. pieces - 1, in
// the same folder, each with these fields (names, types, components; their data is not read).
// Written atomically; RunError naming the path on failure.
void write_pvtu(const std::filesystem::path& path, std::span<const PointField> fields, std::size_t index,
                int pieces);

// All points, these fields: VtuFrame with add_field for each, then write.
void write_vtu(const std::filesystem::path& path, std::span<const Vec3> points,
               std::span<const PointField> fields);

}  // namespace scribesph::io
