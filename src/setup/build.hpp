#pragma once
// Model set-up: turns a Case (plain data) into what the solver runs: the particles with their
// materials and boundary flags, the material models, and the solver's parameters. The grain and its
// contact are set up in setup/grain.hpp.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "geometry/lattice.hpp"
#include "material/model.hpp"
#include "setup/case.hpp"
#include "sph/particles.hpp"
#include "sph/solver.hpp"

namespace scribesph::setup {

struct Workpiece {
  sph::Particles particles;
  std::vector<std::unique_ptr<material::Model>> materials;  // index = Particles::material
  // The [materials] keys, same order; then, on a graded block with fibres or pores whose coarse
  // levels do not resolve them, the homogenised material of those levels ("matrix+fiber",
  // "matrix+pores", "matrix+fiber+pores": setup/grading.hpp, material/homogenise.hpp).
  std::vector<std::string> material_names;
  std::vector<std::size_t> particles_per_material;
  geometry::Lattice lattice;
  std::optional<double> fiber_ratio;  // measured on the fine lattice, when there are fibres
  std::size_t pores_removed = 0;      // particles (a graded block's cubes) cut out by the pores
  // A graded block: the levels that place fibres and pores themselves (setup::resolved_levels); the
  // coarser ones hold the homogenised material, index homogenised_material.
  int resolved_levels = 1;
  std::optional<std::size_t> homogenised_material;
  std::size_t fixed_particles = 0;
  sph::SolverParameters solver;
};

// Builds the workpiece of a case. Throws InputError (naming the case file and key) for inconsistent
// input that only shows here: a material parameter out of range, a velocity region with no particle.
Workpiece build_workpiece(const Case& c);

// The material models of c.materials, in their order (Workpiece::materials' order); a parameter out
// of range is an InputError naming the case file and materials.<name>.
std::vector<std::unique_ptr<material::Model>> material_models(const Case& c);

// The index of a material name in `names`, or throws naming `key`.
std::size_t material_index(const std::vector<std::string>& names, const std::string& name,
                           const std::string& key, const std::string& source);

// f(), with an InputError from a layer that does not know the case file (geometry) given the file's
// name in front, as every set-up error names it.
template <class F>
auto with_source(const std::string& source, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
}

}  // namespace scribesph::setup
