#pragma once
// tetra: the paper's grain, a tetrahedron ABCD with A the lowest vertex and the reference point
// (geometry/grain_shapes.hpp: make_tetra, the presets, the default height of C and D). Convex: the
// contact's exact surface is its face planes.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "geometry/grain_shape.hpp"

namespace scribesph::geometry::shapes {

namespace tetra_keys {
using schema::Dimension;
using schema::KeySpec;
using schema::ValueKind;
inline constexpr std::array<std::string_view, 2> presets{"paper_20ms", "paper_40ms"};
inline constexpr KeySpec preset{.name = "preset",
                                .kind = ValueKind::text,
                                .choices = presets,
                                .choice_noun = "grain preset",
                                .default_text = "none",
                                .help = "the grains the paper measured for 20 and 40 m/s"};
inline constexpr KeySpec ab_length{.name = "ab_length",
                                   .dimension = Dimension::length,
                                   .range = schema::positive,
                                   .default_text = "from the preset",
                                   .help = "length AB"};
inline constexpr KeySpec ac{.name = "ac",
                            .kind = ValueKind::vector,
                            .default_text = "from the preset",
                            .range_text = "z > 0",
                            .help = "direction of the edge AC (normalised)"};
inline constexpr KeySpec ad{.name = "ad",
                            .kind = ValueKind::vector,
                            .default_text = "from the preset",
                            .range_text = "z > 0, not parallel to `ac`",
                            .help = "direction of the edge AD (normalised)"};
inline constexpr KeySpec edge_height{.name = "edge_height",
                                     .dimension = Dimension::length,
                                     .range = schema::positive,
                                     .default_text = "at least 1.5 × depth_of_cut",
                                     .help = "height of C and D above A"};
inline constexpr std::array<const KeySpec*, 5> keys{&preset, &ab_length, &ac, &ad, &edge_height};
}  // namespace tetra_keys

struct Tetra {
  static constexpr std::string_view name = "tetra";
  static constexpr bool analytic = true;
  static constexpr std::span<const schema::KeySpec* const> keys = tetra_keys::keys;
  struct Parameters {
    std::string preset;                 // "paper_20ms", "paper_40ms"; may be empty
    std::optional<double> ab_length;    // m (without preset)
    std::optional<Vec3> ac, ad;         // unit vectors (without preset)
    std::optional<double> edge_height;  // m, height of C and D above A
    friend bool operator==(const Parameters&, const Parameters&) = default;
  };
  // The paper's grain of that preset ("paper_20ms", "paper_40ms").
  static Parameters with_preset(std::string preset) {
    Parameters p;
    p.preset = std::move(preset);
    return p;
  }
  static Parameters read(const ShapeKeyReader& keys);
  static void write(ShapeKeyWriter& out, const Parameters& p);
  // C and D at edge_height, or default_edge_height of the depth (-start.z with a start).
  static GrainGeometry build(const Parameters& p, const ShapePlacement& at);
};

}  // namespace scribesph::geometry::shapes
