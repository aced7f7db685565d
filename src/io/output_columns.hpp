#pragma once
// The column headers of the time-series outputs. These are a contract (SPEC.md, docs/outputs.md):
// scripts, studies and users' own tools read the columns by these names, so change them only by
// adding columns at the end.
#include <array>
#include <string_view>

namespace scribesph::io {

// forces.csv: the force on the grain (N) and the grain's reference point (m) over time (s), in the
// workpiece's frame. fn_N = fz_N (the workpiece pushes the grain up); ft_N is along the horizontal
// direction of travel, positive when it resists the motion (0 for a vertical path).
// penetration_m: the reference point's depth below the original surface (contact::GrainPath::
// penetration: along the loading direction for an indentation, vertical otherwise).
// fn_path_N, ft_path_N: the force normal to the path (in the vertical plane through its tangent,
// up) and along its tangent (resisting = positive; for an indentation the load along the loading
// direction, through the unloading too).
inline constexpr std::array<std::string_view, 12> forces_columns{
    "time_s", "tool_x_m", "tool_y_m", "tool_z_m", "fx_N", "fy_N", "fz_N", "fn_N", "ft_N",
    "penetration_m", "fn_path_N", "ft_path_N"};

// forces.csv with several grains ([[tools]]): the columns above are the totals, then these five per
// grain k = 1, 2, ... in the case's order, named "grain<k>_" + the name ("grain1_fx_N"): the force on
// grain k, its F_n and its F_t along its own horizontal direction of travel.
inline constexpr std::array<std::string_view, 5> grain_force_columns{"fx_N", "fy_N", "fz_N", "fn_N", "ft_N"};

// energy.csv: energies (J) and the workpiece's linear momentum (kg m/s) over time (s). kinetic_J and
// internal_J are of the particles still in the model, the eroded_* columns what eroded particles
// carried away; total_J = kinetic_J + internal_J + contact_spring_J + friction_heat_J +
// eroded_kinetic_J + eroded_internal_J - contact_work_J: constant in exact arithmetic.
inline constexpr std::array<std::string_view, 12> energy_columns{
    "time_s",     "kinetic_J",        "internal_J",      "contact_work_J",   "total_J",
    "momentum_x", "momentum_y",       "momentum_z",      "contact_spring_J", "friction_heat_J",
    "eroded_kinetic_J", "eroded_internal_J"};

// probes.csv: one row per probe per sample; `probe` is the probe's index in [output] probes.
inline constexpr std::array<std::string_view, 12> probes_columns{
    "time_s",   "probe",          "x_m",   "y_m", "z_m", "vx", "vy", "vz", "pressure_Pa",
    "mises_Pa", "plastic_strain", "damage"};

}  // namespace scribesph::io
