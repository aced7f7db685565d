#pragma once
// The case file's schema as data: every key of every section, with its type, dimension, range or
// choices, whether it is required, its default as a user would write it, and one line of help.
//
// Declared once, used everywhere: the case reader (io/case_reader.cpp and the files it calls)
// converts and range-checks each value through its KeySpec, the resolved-case writer
// (io/case_writer.cpp) takes the key's name and unit from it, the unknown-key suggestions come from
// the section lists, and the tables of docs/case-file.md are generated from it
// (`scribesph schema --markdown`; a test fails when the committed page differs).
//
// What stays code next to its section: checks that span keys (a velocity box inside the block, a
// cut shallower than the block, a grain whose path reaches the block) and conversions with their
// own words (a face name, a fibre orientation given as a word or an axis).
//
// The defaults themselves are the initialisers of the setup:: settings structs (setup/case.hpp);
// default_text is how the page shows them, and tests/io/test_case_schema.cpp checks that the two
// agree for every key with a number.
#include <array>
#include <span>
#include <string>
#include <string_view>

#include "core/key_spec.hpp"
#include "core/units.hpp"
#include "geometry/grain_shape_list.hpp"

namespace scribesph::io::schema {

using units::Dimension;
using scribesph::schema::Bound;
using scribesph::schema::interval;
using scribesph::schema::KeySpec;
using scribesph::schema::non_negative;
using scribesph::schema::positive;
using scribesph::schema::Range;
using scribesph::schema::ValueKind;

// One table of the case file. `variant` names a part of a section that applies only to one value of
// a key (the keys of one grain shape); `doc` says whether the page has a table of it.
struct SectionSpec {
  std::string_view path;     // "solver", "workpiece.fibers", ...
  std::string_view variant;  // "" or the grain shape ("tetra", "stl", "sphere", "cone")
  std::span<const KeySpec* const> keys;
};

// ---- [run] -------------------------------------------------------------------------------------
namespace run {
inline constexpr KeySpec end_time{.name = "end_time", .dimension = Dimension::time, .range = positive,
                                  .default_text = "—",
                                  .help = "simulated time at which the run ends"};
inline constexpr KeySpec travel{.name = "travel", .dimension = Dimension::length, .range = positive,
                                .default_text = "—",
                                .help = "the run ends when the grain has travelled this far; needs a `[tool]`"};
inline constexpr std::array<const KeySpec*, 2> keys{&end_time, &travel};
}  // namespace run

// ---- [solver] ----------------------------------------------------------------------------------
namespace solver {
inline constexpr std::array<std::string_view, 2> kernels{"wendland_c2", "cubic_spline"};
inline constexpr std::array<std::string_view, 2> failures{"erode", "fluid"};
inline constexpr KeySpec kernel{.name = "kernel", .kind = ValueKind::text, .choices = kernels, .choice_noun = "kernel",
                                .default_text = "`\"wendland_c2\"`",
                                .help = "SPH smoothing kernel (support radius 2h)"};
inline constexpr KeySpec smoothing_factor{.name = "smoothing_factor", .kind = ValueKind::number,
                                          .range = interval(1.0, 3.0, false, false), .default_text = "1.3",
                                          .help = "h = smoothing_factor × spacing"};
inline constexpr KeySpec cfl{
    .name = "cfl", .kind = ValueKind::number, .range = interval(0.0, 1.0, true, false), .default_text = "0.55",
    .help = "time step dt = cfl · min(h / (c + \\|v\\|)), h = `smoothing_factor` · spacing, c the current P-wave "
            "speed; a stiff grain contact may allow less (`docs/stability.md`)"};
inline constexpr KeySpec failure{
    .name = "failure", .kind = ValueKind::text, .choices = failures, .choice_noun = "failure mode",
    .default_text = "`\"erode\"`",
    .help = "failed particles leave the interactions and move ballistically (`erode`), or stay in them as a "
            "fluid with a pressure in compression only (`fluid`: no deviatoric stress, no tension; once its "
            "pressure has fallen to zero its density no longer falls, so failed material pulled apart "
            "separates rather than stretches)"};
inline constexpr KeySpec viscosity_alpha{.name = "viscosity_alpha", .kind = ValueKind::number, .range = non_negative,
                                         .default_text = "1.0",
                                         .help = "Monaghan artificial viscosity, linear term"};
inline constexpr KeySpec viscosity_beta{.name = "viscosity_beta", .kind = ValueKind::number, .range = non_negative,
                                        .default_text = "2.0",
                                        .help = "Monaghan artificial viscosity, quadratic term"};
inline constexpr KeySpec artificial_stress{
    .name = "artificial_stress", .kind = ValueKind::number, .range = interval(0.0, 1.0, false, false),
    .default_text = "0.3",
    .help = "Gray–Monaghan artificial stress ε against the tensile instability; 0 switches it off"};
inline constexpr KeySpec neighbour_skin{
    .name = "neighbour_skin", .kind = ValueKind::number, .range = interval(0.0, 1.0, false, false),
    .default_text = "0.08",
    .help = "Verlet-list skin as a fraction of the support radius 2h (0.08 keeps the list inside the √8 Δp "
            "lattice shell at h = 1.3 Δp; `docs/performance.md`)"};
inline constexpr KeySpec max_speed_factor{
    .name = "max_speed_factor", .kind = ValueKind::number, .range = positive, .default_text = "1.0",
    .help = "the run stops as blown up when a particle is faster than this times the sound speed"};
inline constexpr std::array<const KeySpec*, 9> keys{&kernel,         &smoothing_factor,  &cfl,
                                                    &failure,        &viscosity_alpha,   &viscosity_beta,
                                                    &artificial_stress, &neighbour_skin, &max_speed_factor};
}  // namespace solver

// ---- [workpiece] -------------------------------------------------------------------------------
namespace workpiece {
inline constexpr std::array<std::string_view, 7> faces{"top",  "bottom", "front",           "back",
                                                       "left", "right",  "front_lower_half"};
inline constexpr KeySpec size{.name = "size", .kind = ValueKind::vector, .dimension = Dimension::length,
                              .default_text = "`[\"119 um\", \"120 um\", \"68 um\"]`", .range_text = "each > 0",
                              .help = "block edges along x, y, z"};
inline constexpr KeySpec spacing{.name = "spacing", .dimension = Dimension::length, .range = positive,
                                 .default_text = "`\"1 um\"`", .range_text = "> 0, ≤ the shortest edge",
                                 .help = "particle spacing of the cubic lattice"};
inline constexpr KeySpec material{.name = "material", .kind = ValueKind::text, .required = true,
                                  .range_text = "a name under `[materials]`",
                                  .help = "material of the block (the matrix, with fibres)"};
inline constexpr KeySpec fixed{.name = "fixed", .kind = ValueKind::text_list, .choices = faces, .choice_noun = "face",
                               .default_text = "`[\"bottom\", \"back\", \"left\", \"right\", \"front_lower_half\"]`",
                               .range_text = "face names",
                               .help = "faces whose particles are held fixed; `[]` for none"};
inline constexpr KeySpec initial_velocity{.name = "initial_velocity", .kind = ValueKind::vector,
                                          .dimension = Dimension::speed, .default_text = "`[0, 0, 0]`",
                                          .help = "initial velocity of the whole block"};
inline constexpr KeySpec velocity_region{.name = "velocity_region", .kind = ValueKind::table_list,
                                         .help = "initial velocities in boxes"};
inline constexpr KeySpec fibers{.name = "fibers", .kind = ValueKind::table, .help = "a fibre array"};
inline constexpr KeySpec porosity{.name = "porosity", .kind = ValueKind::table, .help = "pores"};
inline constexpr KeySpec grading{.name = "grading", .kind = ValueKind::table,
                                 .help = "a graded block: fine near the grain, coarser outward"};
inline constexpr KeySpec jitter{.name = "jitter", .kind = ValueKind::table,
                                .help = "particles displaced off the lattice by a random fraction of the spacing"};
inline constexpr std::array<const KeySpec*, 10> keys{&size,     &spacing,         &material, &fixed,
                                                     &initial_velocity, &velocity_region, &fibers, &porosity,
                                                     &grading,  &jitter};
}  // namespace workpiece

namespace velocity_region {
inline constexpr KeySpec min{.name = "min", .kind = ValueKind::vector, .dimension = Dimension::length,
                             .required = true, .range_text = "inside the block (± spacing/2)",
                             .help = "lower corner"};
inline constexpr KeySpec max{.name = "max", .kind = ValueKind::vector, .dimension = Dimension::length,
                             .required = true,
                             .range_text = "inside the block (± spacing/2), > `min` in every component",
                             .help = "upper corner"};
inline constexpr KeySpec velocity{.name = "velocity", .kind = ValueKind::vector, .dimension = Dimension::speed,
                                  .required = true, .help = "initial velocity of the particles in the box"};
inline constexpr std::array<const KeySpec*, 3> keys{&min, &max, &velocity};
}  // namespace velocity_region

namespace fibers {
inline constexpr std::array<std::string_view, 3> orientations{"transversal", "normal", "longitudinal"};
inline constexpr std::array<std::string_view, 2> packings{"square", "hexagonal"};
inline constexpr KeySpec material{.name = "material", .kind = ValueKind::text, .required = true,
                                  .range_text = "a name under `[materials]`", .help = "fibre material"};
inline constexpr KeySpec diameter{.name = "diameter", .dimension = Dimension::length, .range = positive,
                                  .default_text = "`\"15 um\"`", .range_text = "> 0, ≥ spacing, ≤ pitch",
                                  .help = "fibre diameter"};
inline constexpr KeySpec pitch{.name = "pitch", .dimension = Dimension::length, .range = positive,
                               .default_text = "`\"17 um\"`",
                               .help = "distance between neighbouring fibre axes"};
inline constexpr KeySpec orientation{
    .name = "orientation", .kind = ValueKind::text_or_vector, .choices = orientations,
    .choice_noun = "fibre orientation", .default_text = "`\"transversal\"`",
    .range_text = "`\"transversal\"` (axes along Y), `\"normal\"` (along Z), `\"longitudinal\"` (along X), or an "
                  "axis `[x, y, z]` (normalised)",
    .help = "direction of the fibre axes"};
inline constexpr KeySpec packing{.name = "packing", .kind = ValueKind::text, .choices = packings,
                                 .choice_noun = "fibre packing", .default_text = "`\"square\"`",
                                 .help = "fibre array in the cross-section plane"};
inline constexpr KeySpec offset{.name = "offset", .kind = ValueKind::pair, .dimension = Dimension::length,
                                .default_text = "`[0, 0]`",
                                .help = "shift of the fibre array in its cross-section plane"};
inline constexpr std::array<const KeySpec*, 6> keys{&material, &diameter, &pitch, &orientation, &packing, &offset};
}  // namespace fibers

namespace porosity {
inline constexpr std::array<std::string_view, 3> locations{"matrix", "interface", "anywhere"};
inline constexpr KeySpec volume_fraction{
    .name = "volume_fraction", .kind = ValueKind::number,
    .range = interval(0.0, 1.0, false, true, " (a volume fraction, not a percentage)"), .default_text = "0",
    .help = "pore volume / block volume (a fraction, not a percentage)"};
inline constexpr KeySpec pore_diameter{.name = "pore_diameter", .dimension = Dimension::length, .range = positive,
                                       .default_text = "`\"3 um\"`", .help = "pore diameter"};
inline constexpr KeySpec seed{.name = "seed", .kind = ValueKind::integer, .range = non_negative,
                              .default_text = "1", .help = "random seed of the pore positions"};
inline constexpr KeySpec location{
    .name = "location", .kind = ValueKind::text, .choices = locations, .choice_noun = "pore location",
    .default_text = "`\"anywhere\"`",
    .help = "where pores are placed; `\"interface\"` needs `[workpiece.fibers]`"};
inline constexpr std::array<const KeySpec*, 4> keys{&volume_fraction, &pore_diameter, &seed, &location};
}  // namespace porosity

namespace grading {
inline constexpr KeySpec levels{.name = "levels", .kind = ValueKind::integer, .range = interval(1.0, 16.0, false, false),
                                .default_text = "1",
                                .range_text = "≥ 1; the coarsest cube (2^(levels−1) spacings) within the block's "
                                              "thinnest side",
                                .help = "lattice levels, each doubling the spacing outward; 1 is the uniform block"};
inline constexpr KeySpec fine_min{.name = "fine_min", .kind = ValueKind::vector, .dimension = Dimension::length,
                                  .default_text = "the grain's swept box − `margin`",
                                  .range_text = "inside the block (± spacing/2); with `fine_max`",
                                  .help = "lower corner of the fine box"};
inline constexpr KeySpec fine_max{.name = "fine_max", .kind = ValueKind::vector, .dimension = Dimension::length,
                                  .default_text = "the grain's swept box + `margin`",
                                  .range_text = "inside the block (± spacing/2), > `fine_min` in every component",
                                  .help = "upper corner of the fine box"};
inline constexpr KeySpec margin{.name = "margin", .dimension = Dimension::length, .range = positive,
                                .default_text = "3 h (fine smoothing lengths)", .range_text = "≥ h",
                                .help = "how far the default fine box reaches beyond the grain's swept volume"};
inline constexpr KeySpec layers{.name = "layers", .kind = ValueKind::integer, .range = interval(2.0, 1000.0, false, false),
                                .default_text = "4",
                                .help = "particle layers each level keeps around the next finer one"};
inline constexpr std::array<const KeySpec*, 5> keys{&levels, &fine_min, &fine_max, &margin, &layers};
}  // namespace grading

namespace jitter {
inline constexpr KeySpec amplitude{.name = "amplitude", .kind = ValueKind::number,
                                   .range = interval(0.0, 0.3, false, false, " (a fraction of the spacing)"),
                                   .default_text = "0",
                                   .help = "largest displacement of each coordinate, as a fraction of the particle's "
                                           "spacing"};
inline constexpr KeySpec seed{.name = "seed", .kind = ValueKind::integer, .range = non_negative,
                              .default_text = "1", .help = "random seed of the displacements"};
inline constexpr std::array<const KeySpec*, 2> keys{&amplitude, &seed};
}  // namespace jitter

// ---- [materials.NAME] ----------------------------------------------------------------------------
namespace material {
inline constexpr KeySpec model{.name = "model", .kind = ValueKind::text, .required = true,
                               .range_text = "`\"jh2\"`, `\"elastic\"`",
                               .help = "material model: `\"jh2\"` (Johnson–Holmquist 2) or `\"elastic\"`"};
inline constexpr KeySpec preset{.name = "preset", .kind = ValueKind::text, .default_text = "none",
                                .range_text = "`\"sic_matrix\"`, `\"sic_fiber\"` (jh2)",
                                .help = "a named parameter set of the model"};
inline constexpr KeySpec parameter{
    .name = "*", .kind = ValueKind::any, .default_text = "from the preset or the model's defaults",
    .range_text = "the model's",
    .help = "overrides that parameter of the model, e.g. `FS = 0.3`, `G = \"170 GPa\"`"};
inline constexpr std::array<const KeySpec*, 3> keys{&model, &preset, &parameter};
}  // namespace material

// ---- [tool]: the table that describes the grain ------------------------------------------------
namespace tool {
// The grain shapes, and each shape's own keys, come from their list (geometry/grain_shape_list.hpp).
inline constexpr const auto& shapes = geometry::GrainShapes::names;
inline constexpr std::array<std::string_view, 2> surfaces{"analytic", "mesh"};
inline constexpr KeySpec shape{.name = "shape", .kind = ValueKind::text, .choices = shapes,
                               .choice_noun = "grain shape", .default_text = "`\"tetra\"`",
                               .help = "grain geometry; `berkovich`, `vickers`, `cone`: indenters, apex down"};
inline constexpr KeySpec depth_of_cut{.name = "depth_of_cut", .dimension = Dimension::length, .range = non_negative,
                                      .default_text = "`\"10 um\"`", .range_text = "≥ 0, < Lz",
                                      .help = "lowest point of the grain below z = 0"};
inline constexpr KeySpec start_gap{.name = "start_gap", .dimension = Dimension::length, .range = non_negative,
                                   .default_text = "`\"2 um\"`",
                                   .help = "clearance between the grain and the front face at t = 0"};
inline constexpr KeySpec speed{.name = "speed", .dimension = Dimension::speed, .range = positive,
                               .default_text = "`\"20 m/s\"`", .help = "grain speed along `direction`"};
inline constexpr KeySpec direction{.name = "direction", .kind = ValueKind::vector, .default_text = "`[1, 0, 0]`",
                                   .range_text = "non-zero", .help = "direction of travel (normalised)"};
inline constexpr KeySpec start{
    .name = "start", .kind = ValueKind::vector, .dimension = Dimension::length, .default_text = "none",
    .range_text = "outside the block",
    .help = "the grain's reference point at t = 0 (tetra: A; sphere, stl: its lowest point; berkovich, "
            "vickers, cone: the apex); replaces "
            "`depth_of_cut` and `start_gap`"};
inline constexpr KeySpec friction{.name = "friction", .kind = ValueKind::number, .range = non_negative,
                                  .default_text = "0.35",
                                  .help = "Coulomb friction coefficient grain–workpiece"};
inline constexpr KeySpec inclination{
    .name = "inclination", .dimension = Dimension::angle, .default_text = "0", .range_text = "(−90°, 90°)",
    .help = "the path is `direction` tilted down by this angle, at `speed`: for a horizontal direction the "
            "depth of cut grows by tan(inclination) per unit of horizontal travel (`depth_of_cut` is the depth "
            "at t = 0)"};
inline constexpr KeySpec stiffness_scale{.name = "stiffness_scale", .kind = ValueKind::number, .range = positive,
                                         .default_text = "1.0",
                                         .help = "multiplies the default contact penalty stiffness"};
inline constexpr KeySpec surface{
    .name = "surface", .kind = ValueKind::text, .choices = surfaces, .choice_noun = "contact surface",
    .default_text = "`\"analytic\"` (stl: `\"mesh\"`)",
    .help = "the contact surface: the exact shape (tetra, berkovich, vickers: signed distance of the convex "
            "solid; sphere, cone: of the analytic solid) or its triangle mesh with pseudo-normals (every shape; "
            "an STL grain has only this)"};
inline constexpr std::array<std::string_view, 2> paths{"straight", "arc"};
inline constexpr KeySpec path{
    .name = "path", .kind = ValueKind::text, .choices = paths, .choice_noun = "grain path",
    .default_text = "`\"straight\"`",
    .help = "the grain's path: a straight line along `direction` (a scribe; an indentation when `direction` "
            "points into the surface, z < 0), or the arc of a point on the wheel (`wheel_radius`, `feed`), "
            "its lowest point at `depth_of_cut` under the middle of the top face"};
inline constexpr KeySpec hold{.name = "hold", .dimension = Dimension::time, .range = non_negative,
                              .default_text = "0",
                              .help = "indentation only: time at rest at the depth of cut before unloading"};
inline constexpr KeySpec unload{
    .name = "unload", .kind = ValueKind::boolean, .default_text = "false",
    .help = "indentation only: after the hold, withdraw along the path at `speed` until no particle touches "
            "the grain; from then on the grain touches nothing (docs/contact.md) and the run ends there"};
inline constexpr KeySpec wheel_radius{
    .name = "wheel_radius", .dimension = Dimension::length, .range = positive,
    .default_text = "**required** for `path = \"arc\"`", .range_text = "> depth_of_cut",
    .help = "arc only: the radius of the circle the grain's reference point describes on the wheel"};
inline constexpr KeySpec feed{
    .name = "feed", .dimension = Dimension::speed, .default_text = "0", .range_text = "< speed",
    .help = "arc only: the workpiece's (table's) speed along x, tilted with it by `inclination`; positive "
            "along the grain's motion at the bottom of the wheel (down-grinding), negative against it "
            "(up-grinding)"};
inline constexpr std::array<const KeySpec*, 15> keys{&shape,    &depth_of_cut, &start_gap,   &speed,
                                                     &direction, &start,       &friction,    &inclination,
                                                     &stiffness_scale, &surface, &path,     &hold,
                                                     &unload,   &wheel_radius, &feed};
}  // namespace tool

// ---- [output] ----------------------------------------------------------------------------------
namespace output {
inline constexpr KeySpec directory{
    .name = "directory", .kind = ValueKind::text, .default_text = "`\"results/case\"`", .range_text = "non-empty",
    .help = "output folder, relative to the current folder; `--out` replaces it"};
inline constexpr KeySpec force_sample_rate{
    .name = "force_sample_rate", .dimension = Dimension::frequency, .range = positive,
    .default_text = "`\"100 MHz\"`",
    .help = "rows per second of simulated time in `forces.csv`, `energy.csv`, `probes.csv`"};
inline constexpr KeySpec frame_interval{.name = "frame_interval", .dimension = Dimension::time, .range = positive,
                                        .default_text = "`\"0.5 us\"`",
                                        .help = "simulated time between ParaView frames"};
inline constexpr KeySpec probes{
    .name = "probes", .kind = ValueKind::point_list, .dimension = Dimension::length, .default_text = "`[]`",
    .range_text = "inside the block",
    .help = "points whose fields are written to `probes.csv`: `[[\"50 um\", 0, \"-10 um\"], ...]`"};
inline constexpr KeySpec checkpoint_interval{
    .name = "checkpoint_interval", .dimension = Dimension::time, .range = positive,
    .default_text = "none (wall-clock checkpoints only, `--checkpoint-every`)",
    .help = "simulated time between checkpoints (`docs/running.md`)"};
inline constexpr KeySpec final_state{
    .name = "final_state", .kind = ValueKind::boolean, .default_text = "false",
    .help = "write the run's end state to `final_state.bin`, from which `scribesph run --continue-from` "
            "starts another pass on the same workpiece (`docs/grinding.md`)"};
inline constexpr std::array<const KeySpec*, 6> keys{&directory, &force_sample_rate, &frame_interval, &probes,
                                                    &checkpoint_interval, &final_state};
}  // namespace output

// ---- [continue] --------------------------------------------------------------------------------
namespace continuation {
inline constexpr KeySpec groove_offset{
    .name = "groove_offset", .kind = ValueKind::number, .default_text = "0",
    .help = "the pass's grains moved along +y by this many widths of the groove the continued run left "
            "(`groove_width`): 0 cuts along the first groove, 0.5 half a groove beside it"};
inline constexpr KeySpec groove_width{
    .name = "groove_width", .dimension = Dimension::length, .range = positive,
    .default_text = "measured: the continued run's `summary.json` `groove.width_m`",
    .help = "the width `groove_offset` counts in"};
inline constexpr KeySpec drop_debris{
    .name = "drop_debris", .kind = ValueKind::boolean, .default_text = "false",
    .help = "stop the eroded particles the first pass left where they are (they take part in no sum; their "
            "number, mass and kinetic energy go to `summary.json` `continuation.debris`)"};
inline constexpr KeySpec relax_time{
    .name = "relax_time", .dimension = Dimension::time, .range = non_negative, .default_text = "0 (none)",
    .help = "before the pass's clock starts, step the inherited block with no grain for this long, its "
            "velocities damped with the time constant `relax_time`/5, so that the first pass's ringing does "
            "not load the second grain (`summary.json` `continuation.relaxation`)"};
inline constexpr std::array<const KeySpec*, 4> keys{&groove_offset, &groove_width, &drop_debris, &relax_time};
}  // namespace continuation

// ---- The sections ------------------------------------------------------------------------------

inline constexpr std::string_view materials_path = "materials.NAME";

// The top level: the tables a case may have.
inline constexpr std::array<std::string_view, 8> top_level{"run",  "solver", "workpiece", "materials",
                                                           "tool", "tools",  "output",    "continue"};

// Every table with fixed keys, in the order of docs/case-file.md (also the order in which the
// unknown-key hint looks for "'spacing' is a key of [workpiece]").
// The tables of the page in order: the fixed ones, then one per grain shape with keys of its own
// (from the list of shapes) after [tool], then [output].
constexpr auto make_sections() {
  using Shapes = geometry::GrainShapes;
  constexpr std::array<SectionSpec, 10> before{{
      {"run", "", run::keys},
      {"solver", "", solver::keys},
      {"workpiece", "", workpiece::keys},
      {"workpiece.velocity_region", "", velocity_region::keys},
      {"workpiece.fibers", "", fibers::keys},
      {"workpiece.porosity", "", porosity::keys},
      {"workpiece.grading", "", grading::keys},
      {"workpiece.jitter", "", jitter::keys},
      {materials_path, "", material::keys},
      {"tool", "", tool::keys},
  }};
  std::array<SectionSpec, before.size() + Shapes::with_keys + 2> all{};
  std::size_t n = 0;
  for (const SectionSpec& s : before) all[n++] = s;
  for (std::size_t i = 0; i < Shapes::size; ++i) {
    if (!Shapes::keys(i).empty()) all[n++] = {"tool", Shapes::names[i], Shapes::keys(i)};
  }
  all[n++] = {"output", "", output::keys};
  all[n] = {"continue", "", continuation::keys};
  return all;
}
inline constexpr auto sections = make_sections();

// The page's tables: one Markdown table per section, each between the markers
//   <!-- schema: PATH[ (VARIANT)] -->  and  <!-- /schema -->
// that docs/case-file.md carries where the table belongs.
std::string markdown_table(const SectionSpec& section);
std::string marker_of(const SectionSpec& section);
inline constexpr std::string_view end_marker = "<!-- /schema -->";

// The page `text` with every marked table replaced by the generated one. Throws InputError naming
// `source` when a section has no markers, or a marker no section.
std::string with_generated_tables(std::string_view text, std::string_view source);

// A short plain-text listing for the terminal: one line per key.
std::string plain_listing();

}  // namespace scribesph::io::schema
