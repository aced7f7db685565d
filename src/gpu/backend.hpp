#pragma once
// The GPU backend's time step, written once over an executor (gpu/host_executor.hpp runs it on the
// CPU for the tests, gpu/cuda_executor.cuh on a CUDA device). It is sph::Solver::step() stage by
// stage (sph/solver.hpp has the equations), with the per-particle and per-pair physics taken from
// the shared headers (SCRIBESPH_HD: kernel, pair terms, gradient correction, JH-2 and elastic
// updates, penalty law, surface distances, CFL step):
//   kick, drift, neighbour lists when due (cell lists by a counting sort on the device, each
//   particle's list sorted by index), stage 3 (velocity gradient, continuity, material update,
//   σM⁻¹, artificial stress), erosion, the grain contact, stage 4 (momentum, energy, viscosity,
//   artificial stress), kick, the CFL step.
// Determinism: every sum over neighbours is a gather over the index-sorted list, split into eight
// lanes (entry e to lane e mod 8) and the lanes added in the fixed order of sph/pair_terms.hpp,
// exactly as the CPU's SIMD loops do; no atomics touch a floating-point sum (integer counts of the
// cell sort use them; the lists are sorted afterwards). Sums over particles (the grain's force and
// energies, the supports' reaction) are executor reductions of a fixed shape. The host executor's
// are serial in index order, the CPU solver's order, so on the host this backend reproduces the
// CPU solver's bits (tests/gpu/test_backend.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/particle_contact.hpp"
#include "core/hd.hpp"
#include "core/symmetric_eigen.hpp"
#include "gpu/device_solver.hpp"
#include "sph/gradient_correction.hpp"
#include "sph/kick_work.hpp"
#include "sph/particle_health.hpp"
#include "sph/pair_terms.hpp"
#include "sph/time_step.hpp"

#if defined(__CUDACC__)
#define SCRIBESPH_DEVICE_LAMBDA [=] __host__ __device__
#else
#define SCRIBESPH_DEVICE_LAMBDA [=]
#endif

namespace scribesph::gpu {

// The particle flags of sph/particles.hpp (not included here: it is host-only).
inline constexpr std::uint8_t device_flag_fixed = 1u << 0;
inline constexpr std::uint8_t device_flag_eroded = 1u << 1;

SCRIBESPH_HD inline std::uint32_t fetch_increment(std::uint32_t* counter) {
#if defined(__CUDA_ARCH__)
  return atomicAdd(counter, 1u);
#else
  return (*counter)++;
#endif
}

// Sums of one grain evaluation, reduced over the particles.
struct ContactSums {
  Vec3 force;                  // on the particles in contact
  double energy = 0.0;         // spring energy
  std::uint64_t contacts = 0;
  double max_penetration = 0.0;
};

struct Bounds {
  Vec3 lo, hi;
  std::uint64_t count = 0;
};

// The cell grid of one neighbour build: cubes of the list radius from the active particles' lower
// corner, nx · ny · nz of them.
struct CellGrid {
  Vec3 lo;
  double cell = 0.0;
  std::int64_t nx = 0, ny = 0, nz = 0;
  std::uint64_t cells = 0;
};

// The cell grid's largest size, in cells per particle (and at least 2^22 cells): beyond it the
// particles have spread far (a blow-up) and the dense grid of the device would not fit.
inline constexpr std::uint64_t max_cells_per_particle = 64;

// Particle x's cell in the grid g (x inside g's box).
SCRIBESPH_HD inline std::uint64_t cell_index(const CellGrid& g, const Vec3& x) {
  const std::int64_t cx = static_cast<std::int64_t>((x.x - g.lo.x) / g.cell);
  const std::int64_t cy = static_cast<std::int64_t>((x.y - g.lo.y) / g.cell);
  const std::int64_t cz = static_cast<std::int64_t>((x.z - g.lo.z) / g.cell);
  return static_cast<std::uint64_t>((cz * g.ny + cy) * g.nx + cx);
}

// A graded block's neighbour search (docs/gpu.md, "A graded block"): one dense grid per list radius
// R_c over the active particles of that radius, cells of edge R_c, numbered one grid after the
// other (grid c's cells from first_cell[c]); particle i looks into grid c as far as (R_i + R_c)/2,
// as sph::NeighbourList's grid per radius does on the CPU, so that a fine particle's candidates
// are those of fine cells, not of cells of the coarsest radius.
inline constexpr int max_radius_classes = 8;
struct ClassGrids {
  int classes = 0;
  double radius[max_radius_classes] = {};
  CellGrid grid[max_radius_classes] = {};  // cells = 0: no active particle of that radius
  std::uint64_t first_cell[max_radius_classes] = {};
  std::uint64_t cells = 0;  // of all grids
};

// Each active particle's cell: one grid of the list radius, or its own radius's grid.
struct UniformCells {
  CellGrid grid;
  SCRIBESPH_HD std::uint64_t operator()(std::size_t, const Vec3& x) const { return cell_index(grid, x); }
};
struct ClassCells {
  ClassGrids grids;
  const std::uint8_t* class_of;
  SCRIBESPH_HD std::uint64_t operator()(std::size_t i, const Vec3& x) const {
    const int c = class_of[i];
    return grids.first_cell[c] + cell_index(grids.grid[c], x);
  }
};

template <class Exec>
class Backend final : public DeviceSolver {
 public:
  template <class T>
  using Buffer = typename Exec::template Buffer<T>;

  Backend(BackendInput in, GrainHooks* grain) : grain_(grain) {
    n_ = in.position.size();
    position_.upload(in.position.data(), n_);
    velocity_.upload(in.velocity.data(), n_);
    acceleration_.upload(in.acceleration.data(), n_);
    dissipative_acceleration_.upload(in.dissipative_acceleration.data(), n_);
    external_acceleration_.upload(in.external_acceleration.data(), n_);
    external_work_.upload(in.external_work.data(), n_);
    mass_.upload(in.mass.data(), n_);
    density_.upload(in.density.data(), n_);
    sound_speed_.upload(in.sound_speed.data(), n_);
    energy_.upload(in.specific_internal_energy.data(), n_);
    material_.upload(in.material.data(), n_);
    state_.upload(in.state.data(), n_);
    flags_.upload(in.flags.data(), n_);
    fixed_count_ = in.fixed.size();
    fixed_.upload(in.fixed.data(), fixed_count_);
    materials_.upload(in.materials.data(), in.materials.size());
    kernel_ = in.kernel;
    cfl_ = in.parameters.cfl;
    erode_ = in.parameters.failure == sph::FailureMode::erode;
    eps_ = in.parameters.artificial_stress;
    list_skin_ = in.list_skin;
    list_radius_ = 2.0 * kernel_.h + list_skin_;
    graded_ = !in.smoothing_length.empty();
    if (graded_) set_list_radii(in);
    contact_h_ = in.graded_contact_h;
    time_ = in.time;
    dt_ = in.dt;
    first_dt_ = in.first_dt;
    steps_ = in.steps;
    reaction_ = in.reaction_impulse;
    pair_ = {};
    pair_.wendland = kernel_.wendland;
    pair_.h = kernel_.h;
    pair_.inv_h = 1.0 / kernel_.h;
    pair_.support2 = (2.0 * kernel_.h) * (2.0 * kernel_.h);
    pair_.kernel_norm = sph::kernel_value(kernel_, 0.0);
    pair_.inv_w_spacing = 1.0 / sph::kernel_value(kernel_, in.parameters.spacing);
    pair_.eta2 = 0.01 * pair_.h * pair_.h;
    pair_.alpha = in.parameters.viscosity_alpha;
    pair_.beta = in.parameters.viscosity_beta;
    pair_.artificial_stress_on = in.parameters.artificial_stress > 0.0;
    f0_ = sph::kernel_gradient_factor(kernel_, 0.0);

    records_.resize(n_);
    stress_.resize(n_);
    scalars_.resize(n_);
    artificial_.resize(6 * n_);
    stress_power_.resize(n_);
    newly_failed_.resize(n_);
    active_.resize(n_);
    built_.resize(n_);
    offsets_.resize(n_ + 1);
    counts_.resize(n_);
    cell_of_.resize(n_);
    cell_particles_.resize(n_);
    has_grain_ = in.grain && grain_ != nullptr;
    surface_ = in.surface;
    penalty_ = in.penalty;
    external_force_.resize(has_grain_ ? n_ : 0);
    history_.upload(in.tangential_history.data(), has_grain_ ? n_ : 0);
    particle_force_.upload(in.particle_force.data(), has_grain_ ? n_ : 0);
    in_contact_.resize(has_grain_ ? n_ : 0);
    particle_energy_.resize(has_grain_ ? n_ : 0);
    // The lists of the CPU solver's last build, rebuilt from the positions and active mask it
    // was built with (sph::NeighbourList::restore): the same lists, the same later rebuilds.
    build_lists(in.neighbour_build_positions.data(), in.neighbour_build_active.data());
    builds_ = in.neighbour_builds;
  }

  // sph::Solver::step.
  void step() override {
    const double dt = dt_;
    kick(0.5 * dt);
    drift(dt);
    time_ += dt;
    if (needs_rebuild()) rebuild();
    update_rates_and_stress(dt);
    compute_accelerations(dt);
    kick(0.5 * dt);
    ++steps_;
    dt_ = stable_dt();
  }

  double time() const override { return time_; }
  double dt() const override { return dt_; }
  std::uint64_t steps() const override { return steps_; }
  std::uint64_t neighbour_builds() const override { return builds_; }
  Vec3 reaction_impulse() const override { return reaction_; }
  std::string device_name() const override { return Exec::name(); }

  std::size_t device_bytes() const override {
    return planned_device_bytes(n_, indices_.size(), cell_start_.size() ? cell_start_.size() - 1 : 0, has_grain_,
                                graded_);
  }

  std::size_t first_problem() const override {
    const std::size_t n = n_;
    const Vec3* x = position_.data();
    const Vec3* v = velocity_.data();
    const std::uint8_t* flags = flags_.data();
    const material::PointState* state = state_.data();
    const double* density = density_.data();
    const std::uint16_t* material = material_.data();
    const MaterialConstants* materials = materials_.data();
    return exec_.reduce(
        n, n,
        SCRIBESPH_DEVICE_LAMBDA(std::size_t i)->std::size_t {
          const bool eroded = (flags[i] & device_flag_eroded) != 0;
          const sph::Health h = sph::particle_health(x[i], v[i], eroded, state[i].stress(), density[i],
                                                     materials[material[i]].speed_limit,
                                                     materials[material[i]].stress_limit);
          return h == sph::Health::ok ? n : i;
        },
        SCRIBESPH_DEVICE_LAMBDA(std::size_t a, std::size_t b) { return b < a ? b : a; });
  }

  void download(BackendOutput& out) const override {
    out.position.resize(n_);
    out.velocity.resize(n_);
    out.acceleration.resize(n_);
    out.dissipative_acceleration.resize(n_);
    out.external_acceleration.resize(n_);
    out.external_work.resize(n_);
    out.density.resize(n_);
    out.sound_speed.resize(n_);
    out.specific_internal_energy.resize(n_);
    out.state.resize(n_);
    out.flags.resize(n_);
    out.neighbour_build_positions.resize(n_);
    out.neighbour_build_active.resize(n_);
    position_.download(out.position.data(), n_);
    velocity_.download(out.velocity.data(), n_);
    acceleration_.download(out.acceleration.data(), n_);
    dissipative_acceleration_.download(out.dissipative_acceleration.data(), n_);
    external_acceleration_.download(out.external_acceleration.data(), n_);
    external_work_.download(out.external_work.data(), n_);
    density_.download(out.density.data(), n_);
    sound_speed_.download(out.sound_speed.data(), n_);
    energy_.download(out.specific_internal_energy.data(), n_);
    state_.download(out.state.data(), n_);
    flags_.download(out.flags.data(), n_);
    built_.download(out.neighbour_build_positions.data(), n_);
    active_.download(out.neighbour_build_active.data(), n_);
    if (has_grain_) {
      out.tangential_history.resize(n_);
      out.particle_force.resize(n_);
      history_.download(out.tangential_history.data(), n_);
      particle_force_.download(out.particle_force.data(), n_);
    }
  }

  // A graded block: each particle's list radius (sph::list_radius_of, as the CPU solver's lists)
  // and its radius class (the index among the sorted distinct radii) for the grid per radius.
  void set_list_radii(const BackendInput& in) {
    std::vector<double> radii(n_);
    for (std::size_t i = 0; i < n_; ++i) radii[i] = sph::list_radius_of(in.parameters, in.smoothing_length[i]);
    classes_ = radii;
    std::sort(classes_.begin(), classes_.end());
    classes_.erase(std::unique(classes_.begin(), classes_.end()), classes_.end());
    if (classes_.size() > static_cast<std::size_t>(max_radius_classes)) {
      throw std::runtime_error("the GPU backend: " + std::to_string(classes_.size()) +
                               " distinct list radii, more than its " + std::to_string(max_radius_classes) +
                               " grids (workpiece.grading.levels)");
    }
    std::vector<std::uint8_t> class_of(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      class_of[i] = static_cast<std::uint8_t>(std::lower_bound(classes_.begin(), classes_.end(), radii[i]) -
                                              classes_.begin());
    }
    smoothing_length_.upload(in.smoothing_length.data(), n_);
    list_radii_.upload(radii.data(), n_);
    class_of_.upload(class_of.data(), n_);
  }

  // ---- The stages (public: CUDA's device lambdas may not live in private member functions).

  // sph::Solver::kick, with the kick's work of the dissipative and external parts (sph/kick_work.hpp).
  void kick(double half_dt) {
    Vec3* v = velocity_.data();
    const Vec3* a = acceleration_.data();
    const Vec3* ad = dissipative_acceleration_.data();
    const Vec3* ae = external_acceleration_.data();
    const double* m = mass_.data();
    double* energy = energy_.data();
    double* work = external_work_.data();
    const std::uint8_t* flags = flags_.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) {
      if (flags[i] & device_flag_fixed) return;
      const Vec3 before = v[i];
      v[i] += a[i] * half_dt;
      const sph::KickWork w = sph::kick_work(ad[i], ae[i], before, v[i], half_dt);
      energy[i] += w.heat;
      work[i] += m[i] * w.external;
    });
    // The supports' reaction: minus the force the fixed particles receive, summed over them.
    const std::uint32_t* fixed = fixed_.data();
    const Vec3 received = exec_.reduce(
        fixed_count_, Vec3{},
        SCRIBESPH_DEVICE_LAMBDA(std::size_t k)->Vec3 {
          const std::uint32_t i = fixed[k];
          return (flags[i] & device_flag_eroded) ? Vec3{} : a[i] * (m[i] * half_dt);
        },
        SCRIBESPH_DEVICE_LAMBDA(const Vec3& p, const Vec3& q) { return p + q; });
    reaction_ += -received;
  }

  void drift(double dt) {
    Vec3* x = position_.data();
    const Vec3* v = velocity_.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) { x[i] += v[i] * dt; });
  }

  // sph::NeighbourList::needs_rebuild: a particle still in the sums moved more than skin/2.
  bool needs_rebuild() const {
    const double limit2 = 0.25 * list_skin_ * list_skin_;
    const Vec3* x = position_.data();
    const Vec3* built = built_.data();
    const std::uint8_t* flags = flags_.data();
    const int moved = exec_.reduce(
        n_, 0,
        SCRIBESPH_DEVICE_LAMBDA(std::size_t i)->int {
          return (!(flags[i] & device_flag_eroded) && norm2(x[i] - built[i]) > limit2) ? 1 : 0;
        },
        SCRIBESPH_DEVICE_LAMBDA(int p, int q) { return p | q; });
    return moved != 0;
  }

  void rebuild() {
    std::uint8_t* active = active_.data();
    const std::uint8_t* flags = flags_.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) { active[i] = (flags[i] & device_flag_eroded) ? 0 : 1; });
    ++builds_;
    build_lists(nullptr, nullptr);
  }

  // The lists of every active particle: all other active particles within the list radius, sorted
  // by index (sph::NeighbourList::build, the same set by the same test). From the current
  // positions and active_, or from the given host arrays (set-up).
  void build_lists(const Vec3* host_positions, const std::uint8_t* host_active) {
    if (host_positions) {
      built_.upload(host_positions, n_);
      active_.upload(host_active, n_);
    } else {
      copy(position_, built_);
    }
    const Bounds box = active_bounds();
    if (box.count == 0) {
      clear_lists();
      return;
    }
    if (graded_) {
      const ClassGrids grids = class_grids();
      sort_into_cells(grids.cells, ClassCells{grids, class_of_.data()});
      fill_lists(GradedVisit{built_.data(), cell_of_.data(), cell_start_.data(), cell_particles_.data(),
                             list_radii_.data(), class_of_.data(), grids});
      return;
    }
    const CellGrid grid = cell_grid(box, list_radius_);
    reserve_cells(grid.cells);
    sort_into_cells(grid.cells, UniformCells{grid});
    fill_lists(UniformVisit{built_.data(), cell_of_.data(), cell_start_.data(), cell_particles_.data(), grid.nx,
                            grid.ny, grid.nz, list_radius_ * list_radius_});
  }

  // The box around the active particles at their build positions (of radius class `of_class`
  // only, when it is not negative), and their number.
  Bounds active_bounds(int of_class = -1) const {
    const Vec3* x = built_.data();
    const std::uint8_t* active = active_.data();
    const std::uint8_t* class_of = class_of_.data();
    constexpr double big = 1.7976931348623157e308;
    const Bounds none{{big, big, big}, {-big, -big, -big}, 0};
    return exec_.reduce(
        n_, none,
        SCRIBESPH_DEVICE_LAMBDA(std::size_t i)->Bounds {
          if (!active[i] || (of_class >= 0 && class_of[i] != of_class)) return Bounds{{big, big, big}, {-big, -big, -big}, 0};
          return Bounds{x[i], x[i], 1};
        },
        SCRIBESPH_DEVICE_LAMBDA(const Bounds& p, const Bounds& q) {
          Bounds b;
          b.lo = {q.lo.x < p.lo.x ? q.lo.x : p.lo.x, q.lo.y < p.lo.y ? q.lo.y : p.lo.y,
                  q.lo.z < p.lo.z ? q.lo.z : p.lo.z};
          b.hi = {p.hi.x < q.hi.x ? q.hi.x : p.hi.x, p.hi.y < q.hi.y ? q.hi.y : p.hi.y,
                  p.hi.z < q.hi.z ? q.hi.z : p.hi.z};
          b.count = p.count + q.count;
          return b;
        });
  }

  // No active particle: every list empty.
  void clear_lists() {
    std::uint32_t* counts = counts_.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) { counts[i] = 0; });
    exec_.exclusive_scan(counts_.data(), offsets_.data(), n_);
    total_pairs_ = 0;
  }

  // Cells of edge `cell` over the box; throws where the particles have spread over more cells than
  // a device grid holds (a blow-up).
  CellGrid cell_grid(const Bounds& box, double cell) const {
    CellGrid grid;
    grid.cell = cell;
    grid.lo = box.lo;
    std::int64_t dims[3];
    for (int k = 0; k < 3; ++k) {
      const double extent = (box.hi[k] - grid.lo[k]) / grid.cell;
      if (!(extent < static_cast<double>(std::int64_t{1} << 40))) {
        throw std::runtime_error("neighbour search on the device: the particles spread over too many cells (blow-up?)");
      }
      dims[k] = static_cast<std::int64_t>(extent) + 1;
    }
    grid.cells = static_cast<std::uint64_t>(dims[0]) * dims[1] * dims[2];
    grid.nx = dims[0];
    grid.ny = dims[1];
    grid.nz = dims[2];
    return grid;
  }

  // Room for `cells` cells on the device, within the grid's largest size.
  void reserve_cells(std::uint64_t cells) {
    if (cells > std::max<std::uint64_t>(max_cells_per_particle * n_, std::uint64_t{1} << 22)) {
      throw std::runtime_error("neighbour search on the device: the particles spread over " + std::to_string(cells) +
                               " cells, more than the device grid holds (blow-up?)");
    }
    if (cell_start_.size() < cells + 1) {
      cell_start_.resize(cells + 1);
      cell_fill_.resize(cells + 1);
    }
  }

  // A graded block's grid per list radius, each over its own active particles' box.
  ClassGrids class_grids() {
    ClassGrids g;
    g.classes = static_cast<int>(classes_.size());
    for (int c = 0; c < g.classes; ++c) {
      g.radius[c] = classes_[static_cast<std::size_t>(c)];
      g.first_cell[c] = g.cells;
      const Bounds box = active_bounds(c);
      if (box.count == 0) continue;  // an empty grid: nothing to look into
      g.grid[c] = cell_grid(box, g.radius[c]);
      g.cells += g.grid[c].cells;
    }
    reserve_cells(g.cells);
    return g;
  }

  // Counting sort by cell: each active particle's cell (`cell_of_particle`), cell_start from the
  // counts (a scan), then each particle into a slot of its cell (the order within a cell is
  // arbitrary on the GPU; the lists are sorted in fill_lists).
  template <class CellOf>
  void sort_into_cells(std::uint64_t cells, CellOf cell_of_particle) {
    const Vec3* x = built_.data();
    const std::uint8_t* active = active_.data();
    std::uint32_t* cell_count = cell_fill_.data();
    exec_.for_each(cells + 1, SCRIBESPH_DEVICE_LAMBDA(std::size_t c) { cell_count[c] = 0; });
    std::uint64_t* cell_of = cell_of_.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) {
      if (!active[i]) return;
      const std::uint64_t c = cell_of_particle(i, x[i]);
      cell_of[i] = c;
      fetch_increment(cell_count + c);
    });
    scan_cells(cells);
    const std::uint32_t* cell_start = cell_start_.data();
    exec_.for_each(cells, SCRIBESPH_DEVICE_LAMBDA(std::size_t c) { cell_count[c] = 0; });
    std::uint32_t* cell_particles = cell_particles_.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) {
      if (!active[i]) return;
      const std::uint64_t c = cell_of[i];
      cell_particles[cell_start[c] + fetch_increment(cell_count + c)] = static_cast<std::uint32_t>(i);
    });
  }

  // Per particle: count its neighbours (`visit`: UniformVisit or GradedVisit), then (offsets from a
  // scan of the counts) fill its list and sort it by index.
  template <class Visit>
  void fill_lists(Visit visit) {
    const std::uint8_t* active = active_.data();
    std::uint32_t* counts = counts_.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) {
      std::uint32_t k = 0;
      if (active[i]) visit(i, [&](std::uint32_t) { ++k; });
      counts[i] = k;
    });
    exec_.exclusive_scan(counts_.data(), offsets_.data(), n_);
    total_pairs_ = Exec::read(offsets_, n_);
    if (indices_.size() < total_pairs_) {
      // Room for growth, so that the lists rarely reallocate in the time loop.
      indices_.resize(total_pairs_ + total_pairs_ / 8);
      shapes_.resize(total_pairs_ + total_pairs_ / 8);
    }
    const std::uint64_t* offsets = offsets_.data();
    std::uint32_t* indices = indices_.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) {
      if (!active[i]) return;
      std::uint32_t* list = indices + offsets[i];
      std::uint32_t k = 0;
      visit(i, [&](std::uint32_t j) { list[k++] = j; });
      for (std::uint32_t a = 1; a < k; ++a) {  // insertion sort: ~100 entries, mostly in order
        const std::uint32_t v = list[a];
        std::uint32_t b = a;
        for (; b > 0 && list[b - 1] > v; --b) list[b] = list[b - 1];
        list[b] = v;
      }
    });
  }

  // The active particles within the list radius of i (r2, its square) in the 27 cells around its own.
  struct UniformVisit {
    const Vec3* x;
    const std::uint64_t* cell_of;
    const std::uint32_t* cell_start;
    const std::uint32_t* cell_particles;
    std::int64_t nx, ny, nz;
    double r2;
    template <class Emit>
    SCRIBESPH_HD void operator()(std::size_t i, Emit emit) const {
      const std::uint64_t c = cell_of[i];
      const std::int64_t cx = static_cast<std::int64_t>(c % nx);
      const std::int64_t cy = static_cast<std::int64_t>((c / nx) % ny);
      const std::int64_t cz = static_cast<std::int64_t>(c / (nx * ny));
      const Vec3 pi = x[i];
      for (std::int64_t z = cz > 0 ? cz - 1 : 0; z <= cz + 1 && z < nz; ++z)
        for (std::int64_t y = cy > 0 ? cy - 1 : 0; y <= cy + 1 && y < ny; ++y)
          for (std::int64_t xx = cx > 0 ? cx - 1 : 0; xx <= cx + 1 && xx < nx; ++xx) {
            const std::uint64_t cell = static_cast<std::uint64_t>((z * ny + y) * nx + xx);
            for (std::uint32_t k = cell_start[cell]; k < cell_start[cell + 1]; ++k) {
              const std::uint32_t j = cell_particles[k];
              if (j != i && norm2(x[j] - pi) < r2) emit(j);
            }
          }
    }
  };

  // A graded block: the active particles j within (R_i + R_j)/2 of i (sph::NeighbourList's graded
  // pair), looked for in each radius's grid as far as (R_i + R_c)/2 reaches: k = ⌈reach/R_c⌉ cells
  // around i's position in that grid (one when R_c ≥ R_i), clipped to the grid.
  struct GradedVisit {
    const Vec3* x;
    const std::uint64_t* cell_of;
    const std::uint32_t* cell_start;
    const std::uint32_t* cell_particles;
    const double* radii;
    const std::uint8_t* class_of;
    ClassGrids grids;
    template <class Emit>
    SCRIBESPH_HD void operator()(std::size_t i, Emit emit) const {
      const Vec3 pi = x[i];
      for (int c = 0; c < grids.classes; ++c) {
        const CellGrid& g = grids.grid[c];
        if (g.cells == 0) continue;
        const double reach = 0.5 * (radii[i] + grids.radius[c]);
        const double reach2 = reach * reach;
        const std::int64_t k = static_cast<std::int64_t>(std::ceil(reach / g.cell));
        const std::int64_t lo[3] = {axis_cell(pi.x, g.lo.x, g.cell) - k, axis_cell(pi.y, g.lo.y, g.cell) - k,
                                    axis_cell(pi.z, g.lo.z, g.cell) - k};
        const std::int64_t n[3] = {g.nx, g.ny, g.nz};
        std::int64_t first[3], last[3];
        bool empty = false;
        for (int a = 0; a < 3; ++a) {
          first[a] = lo[a] > 0 ? lo[a] : 0;
          last[a] = lo[a] + 2 * k < n[a] - 1 ? lo[a] + 2 * k : n[a] - 1;
          empty = empty || first[a] > last[a];
        }
        if (empty) continue;
        for (std::int64_t z = first[2]; z <= last[2]; ++z)
          for (std::int64_t y = first[1]; y <= last[1]; ++y)
            for (std::int64_t xx = first[0]; xx <= last[0]; ++xx) {
              const std::uint64_t cell = grids.first_cell[c] + static_cast<std::uint64_t>((z * g.ny + y) * g.nx + xx);
              for (std::uint32_t e = cell_start[cell]; e < cell_start[cell + 1]; ++e) {
                const std::uint32_t j = cell_particles[e];
                if (j != i && norm2(x[j] - pi) < reach2) emit(j);
              }
            }
      }
    }
    // The cell along one axis of a coordinate, below the grid negative (floor, not truncation).
    SCRIBESPH_HD static std::int64_t axis_cell(double coordinate, double lo, double cell) {
      return static_cast<std::int64_t>(std::floor((coordinate - lo) / cell));
    }
  };

  void scan_cells(std::size_t cells) {
    // cell_start[c] = Σ_{c' < c} count[c'] (32-bit: at most n particles).
    exec_.exclusive_scan32(cell_fill_.data(), cell_start_.data(), cells);
  }

  // sph::Solver::record_gradient_inputs.
  void record_gradient_inputs() {
    sph::PairRecord* rec = records_.data();
    const Vec3* x = position_.data();
    const Vec3* v = velocity_.data();
    const double* m = mass_.data();
    const double* rho = density_.data();
    const std::uint8_t* flags = flags_.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) {
      rec[i] = {x[i].x, x[i].y, x[i].z, m[i] / rho[i], v[i].x, v[i].y, v[i].z,
                (flags[i] & device_flag_eroded) ? std::int64_t{sph::pair_eroded} : std::int64_t{0}};
    });
  }

  sph::PairData pair_data() const {
    sph::PairData d = pair_;
    d.record = records_.data();
    d.stress = stress_.data();
    d.scalars = scalars_.data();
    d.artificial_stress = artificial_.data();
    d.smoothing_length = graded_ ? smoothing_length_.data() : nullptr;
    return d;
  }

  // sph::Solver::update_rates_and_stress: stage 3, lanes as the SIMD loop's.
  void update_rates_and_stress(double dt) {
    record_gradient_inputs();
    const sph::PairData d = pair_data();
    const std::uint64_t* offsets = offsets_.data();
    const std::uint32_t* indices = indices_.data();
    float* shapes = shapes_.data();
    const std::uint8_t* flags = flags_.data();
    double* density = density_.data();
    double* sound_speed = sound_speed_.data();
    material::PointState* state = state_.data();
    const std::uint16_t* material = material_.data();
    const MaterialConstants* materials = materials_.data();
    sph::PairStress* stress = stress_.data();
    sph::PairScalars* scalars = scalars_.data();
    double* stress_power = stress_power_.data();
    double* artificial = artificial_.data();
    std::uint8_t* newly_failed = newly_failed_.data();
    const double f0 = f0_, eps = eps_;
    const bool erode = erode_;
    exec_.template for_each_with_lanes<15>(
        n_,
        SCRIBESPH_DEVICE_LAMBDA(std::size_t i, int lane, double* out) {
          double m[6] = {}, g[9] = {};
          if (!(flags[i] & device_flag_eroded)) gradient_lane(d, offsets, indices, shapes, i, lane, m, g);
          for (int k = 0; k < 6; ++k) out[k] = m[k];
          for (int k = 0; k < 9; ++k) out[6 + k] = g[k];
        },
        SCRIBESPH_DEVICE_LAMBDA(std::size_t i, const double* lanes) {
          newly_failed[i] = 0;
          if (flags[i] & device_flag_eroded) return;
          double s[15];
          add_up_lanes<15>(lanes, s);
          sph::GradientSums sums;
          for (int k = 0; k < 6; ++k) sums.m[k] = s[k];
          for (int k = 0; k < 9; ++k) sums.g[k] = s[6 + k];
          Mat3 correction;
          const Mat3 l = sph::velocity_gradient_from_sums(sums, f0, &correction);
          const double trace_l = l(0, 0) + l(1, 1) + l(2, 2);
          // Continuity, integrated exactly; failed fluid that has lost its pressure keeps its
          // density (sph/solver.cpp: why).
          const double expansion = std::exp(-trace_l * dt);
          material::PointState& st = state[i];
          const bool hold = !erode && st.failed && st.pressure <= 0.0 && expansion < 1.0;
          if (!hold) density[i] *= expansion;
          material::PointIncrement inc;
          inc.rate_of_deformation = symmetric_part(l);
          inc.spin = antisymmetric_part(l);
          inc.dt = dt;
          inc.density = density[i];
          const bool was_failed = st.failed;
          const SymTensor3 sigma_old = st.stress();
          const material::PointUpdate up = material_point_update(materials[material[i]], st, inc);
          sound_speed[i] = up.sound_speed;
          if (st.failed && !was_failed && erode) newly_failed[i] = 1;
          const SymTensor3 sigma = st.stress();
          const double rho = density[i];
          store_corrected_stress(sigma, correction, stress[i], scalars[i].a22);
          stress_power[i] = 0.5 * ddot(sigma_old + sigma, inc.rate_of_deformation) / rho;
          store_artificial_stress(sigma, rho, eps, artificial + 6 * i);
        });
    apply_erosion_and_record_pair_inputs();
  }

  // One lane's share of particle i's gradient sums (sph/velocity_gradient.hpp): the entries lane,
  // lane + 8, ... of its list; each pair's φ rounded to float and cached for stage 4
  // (sph/pair_sums_body.inl: why).
  SCRIBESPH_HD static void gradient_lane(const sph::PairData& d, const std::uint64_t* offsets,
                                         const std::uint32_t* indices, float* shapes, std::size_t i, int lane,
                                         double* m, double* g) {
    const sph::PairRecord own = d.record[i];
    const std::uint64_t first = offsets[i], count = offsets[i + 1] - first;
    for (std::uint64_t e = static_cast<std::uint64_t>(lane); e < count; e += 8) {
      const sph::PairRecord& nj = d.record[indices[first + e]];
      const double rx = own.x - nj.x, ry = own.y - nj.y, rz = own.z - nj.z;
      const double r2 = rx * rx + ry * ry + rz * rz;
      const sph::PairSmoothing<double> hs = pair_h(d, i, indices[first + e]);
      if (!(r2 < hs.support2) || (nj.flags & sph::pair_eroded)) continue;
      // The uniform block's φ without the scale (its 1): the same bits as before.
      const double phi = sph::pair_gradient_shape(d, r2, hs.inv_h);
      const float shape = static_cast<float>(d.smoothing_length ? phi * hs.scale : phi);
      shapes[first + e] = shape;
      const double f = -nj.volume * static_cast<double>(shape);
      sph::add_gradient_pair(rx, ry, rz, f, own.vx - nj.vx, own.vy - nj.vy, own.vz - nj.vz, m, g);
    }
  }

  // The pair's h, 1/h, support, η² and (h/h_ij)⁵: the constants, or a graded block's h_ij
  // (sph/pair_sums_body.inl).
  SCRIBESPH_HD static sph::PairSmoothing<double> pair_h(const sph::PairData& d, std::size_t i, std::uint32_t j) {
    if (!d.smoothing_length) return {d.h, d.inv_h, d.support2, d.eta2, 1.0};
    return sph::pair_smoothing(d, d.smoothing_length[i], d.smoothing_length[j]);
  }

  // The eight lanes' partial sums of K quantities (lane-major), each added in the fixed order of
  // sph/pair_terms.hpp.
  template <int K>
  SCRIBESPH_HD static void add_up_lanes(const double* lanes, double* s) {
    for (int k = 0; k < K; ++k) {
      double v[8];
      for (int lane = 0; lane < 8; ++lane) v[lane] = lanes[K * lane + k];
      s[k] = sph::sum_of_lanes(v);
    }
  }

  // σ M⁻¹, the corrected stress stage 4 gathers: eight entries in the PairStress, a22 beside the
  // particle's scalars.
  SCRIBESPH_HD static void store_corrected_stress(const SymTensor3& sigma, const Mat3& correction,
                                                  sph::PairStress& stress, double& a22) {
    const Mat3 c = to_mat3(sigma) * correction;
    sph::PairStress ps;
    ps.a[0] = c(0, 0); ps.a[1] = c(0, 1); ps.a[2] = c(0, 2); ps.a[3] = c(1, 0);
    ps.a[4] = c(1, 1); ps.a[5] = c(1, 2); ps.a[6] = c(2, 0); ps.a[7] = c(2, 1);
    stress = ps;
    a22 = c(2, 2);
  }

  // The artificial stress −ε σ⁺/ρ² on σ's tensile principal part σ⁺ (Gray, Monaghan & Swift 2001;
  // zero without one), into r[0..5] as xx, yy, zz, xy, yz, xz.
  SCRIBESPH_HD static void store_artificial_stress(const SymTensor3& sigma, double rho, double eps, double* r) {
    SymTensor3 rs{};
    if (eps > 0.0 && may_have_positive_eigenvalue(sigma)) rs = positive_part(sigma) * (-eps / (rho * rho));
    r[0] = rs.xx; r[1] = rs.yy; r[2] = rs.zz; r[3] = rs.xy; r[4] = rs.yz; r[5] = rs.xz;
  }

  // sph::Solver::apply_erosion_and_record_pair_inputs.
  void apply_erosion_and_record_pair_inputs() {
    std::uint8_t* flags = flags_.data();
    const std::uint8_t* newly_failed = newly_failed_.data();
    sph::PairStress* stress = stress_.data();
    sph::PairScalars* scalars = scalars_.data();
    double* artificial = artificial_.data();
    sph::PairRecord* rec = records_.data();
    const double* m = mass_.data();
    const double* rho = density_.data();
    const double* c = sound_speed_.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) {
      double* r = artificial + 6 * i;
      if (newly_failed[i]) {
        flags[i] |= device_flag_eroded;
        stress[i] = sph::PairStress{};
        scalars[i].a22 = 0.0;
        for (int k = 0; k < 6; ++k) r[k] = 0.0;
      }
      const bool tensile = r[0] != 0.0 || r[1] != 0.0 || r[2] != 0.0;
      rec[i].volume = m[i] / rho[i];
      scalars[i].mass = m[i];
      scalars[i].density = rho[i];
      scalars[i].sound_speed = c[i];
      rec[i].flags = ((flags[i] & device_flag_eroded) ? std::int64_t{sph::pair_eroded} : std::int64_t{0}) |
                     (tensile ? std::int64_t{sph::pair_tensile} : std::int64_t{0});
    });
  }

  // contact::GrainContact::evaluate, the per-particle part on the device, the sums reduced.
  void evaluate_grain(double dt) {
    const Vec3 translation = grain_->translation(time_);
    const Vec3 velocity = grain_->velocity(time_);
    const contact::PenaltyParameters penalty = penalty_;
    const SurfaceConstants surface = surface_;
    const Vec3* x = position_.data();
    const Vec3* v = velocity_.data();
    const std::uint8_t* flags = flags_.data();
    Vec3* history = history_.data();
    Vec3* particle_force = particle_force_.data();
    Vec3* external = external_force_.data();
    std::uint8_t* in_contact = in_contact_.data();
    double* particle_energy = particle_energy_.data();
    const bool released = grain_->released();  // an unloading grain that has lost contact touches nothing
    // A graded block: k h_i / h_fine per particle (contact::GrainContact::grade_stiffness).
    const double* h = contact_h_ > 0.0 ? smoothing_length_.data() : nullptr;
    const double fine_h = contact_h_;
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) {
      double penetration = 0.0;
      Vec3 normal;
      const bool touching = !released && !(flags[i] & device_flag_eroded) &&
                            inside(surface, x[i] - translation, penetration, normal);
      contact::PenaltyParameters k = penalty;
      if (h && h[i] != fine_h) {
        const double scale = h[i] / fine_h;
        k.normal_stiffness *= scale;
        k.tangential_stiffness *= scale;
      }
      const contact::ParticleContact c =
          contact::particle_contact(touching, penetration, normal, v[i], velocity, dt, k, history[i]);
      particle_force[i] = c.force;
      particle_energy[i] = c.spring_energy;
      in_contact[i] = c.touching ? 1 : 0;
      external[i] = c.touching ? Vec3{} + c.force : Vec3{};
    });
    // The sums in the executor's fixed order; the largest penetration recomputed rather than stored.
    const ContactSums sums = exec_.reduce(
        n_, ContactSums{},
        SCRIBESPH_DEVICE_LAMBDA(std::size_t i)->ContactSums {
          ContactSums s;
          if (!in_contact[i]) return s;
          s.force = particle_force[i];
          s.energy = particle_energy[i];
          s.contacts = 1;
          double penetration = 0.0;
          Vec3 normal;
          inside(surface, x[i] - translation, penetration, normal);
          s.max_penetration = penetration;
          return s;
        },
        SCRIBESPH_DEVICE_LAMBDA(const ContactSums& a, const ContactSums& b) {
          ContactSums s;
          s.force = a.force + b.force;
          s.energy = a.energy + b.energy;
          s.contacts = a.contacts + b.contacts;
          s.max_penetration = a.max_penetration < b.max_penetration ? b.max_penetration : a.max_penetration;
          return s;
        });
    grain_->record(time_, sums.force, sums.energy, static_cast<std::size_t>(sums.contacts), sums.max_penetration);
  }

  // Whether grain-frame point p lies inside the grain (RigidSurface::may_contact, then the signed
  // distance of contact/surface_functions.hpp), with its penetration -d > 0 and the normal.
  SCRIBESPH_HD static bool inside(const SurfaceConstants& s, const Vec3& p, double& penetration, Vec3& normal) {
    for (int c = 0; c < 3; ++c)
      if (p[c] < s.box_min[c] - s.margin || p[c] > s.box_max[c] + s.margin) return false;
    double d = 0.0;
    if (s.kind == SurfaceKind::sphere) {
      const Vec3 q = p - s.centre;
      if (!(norm2(q) < (s.radius + s.margin) * (s.radius + s.margin))) return false;
      d = contact::sphere_distance(s.centre, s.radius, p, normal);
    } else if (s.kind == SurfaceKind::convex) {
      int deepest = 0;
      d = contact::convex_plane_distance(s.planes, s.plane_count, p, deepest);
      if (!(d <= 0.0)) return false;  // outside: a positive distance, no contact
      normal = s.planes[deepest].normal;
    } else {
      if (!contact::cone_inside_distance(s.cone_cos, s.cone_sin, s.cone_height, p, d, normal)) return false;
    }
    penetration = -d;
    return penetration > 0.0;
  }

  // sph::Solver::compute_accelerations: stage 4.
  void compute_accelerations(double dt) {
    if (has_grain_) evaluate_grain(dt);
    const sph::PairData d = pair_data();
    const std::uint64_t* offsets = offsets_.data();
    const std::uint32_t* indices = indices_.data();
    const float* shapes = shapes_.data();
    const std::uint8_t* flags = flags_.data();
    const double* density = density_.data();
    const double* mass = mass_.data();
    const sph::PairStress* stress = stress_.data();
    const double* stress_power = stress_power_.data();
    const Vec3* external = external_force_.data();
    const bool grain = has_grain_;
    Vec3* acceleration = acceleration_.data();
    Vec3* dissipative_acceleration = dissipative_acceleration_.data();
    Vec3* external_acceleration = external_acceleration_.data();
    double* energy = energy_.data();
    const double f0 = f0_;
    exec_.template for_each_with_lanes<9>(
        n_,
        SCRIBESPH_DEVICE_LAMBDA(std::size_t i, int lane, double* out) {
          double svx = 0.0, svy = 0.0, svz = 0.0, sax = 0.0, say = 0.0, saz = 0.0, stx = 0.0, sty = 0.0, stz = 0.0;
          if (!(flags[i] & device_flag_eroded)) {
            const sph::PairRecord own = d.record[i];
            const double ci = d.scalars[i].sound_speed, rhoi = d.scalars[i].density;
            const bool tensile_i = (own.flags & sph::pair_tensile) != 0;
            const double* ri = d.artificial_stress + 6 * i;
            const std::uint64_t first = offsets[i], count = offsets[i + 1] - first;
            for (std::uint64_t e = static_cast<std::uint64_t>(lane); e < count; e += 8) {
              const std::uint32_t j = indices[first + e];
              const sph::PairRecord& nj = d.record[j];
              const double rx = own.x - nj.x, ry = own.y - nj.y, rz = own.z - nj.z;
              const double r2 = rx * rx + ry * ry + rz * rz;
              const sph::PairSmoothing<double> hs = pair_h(d, i, j);
              if (!(r2 < hs.support2) || (nj.flags & sph::pair_eroded)) continue;
              const double phi = static_cast<double>(shapes[first + e]);
              const double gx = rx * phi, gy = ry * phi, gz = rz * phi;
              const double vgx = gx * nj.volume, vgy = gy * nj.volume, vgz = gz * nj.volume;
              svx += vgx; svy += vgy; svz += vgz;
              const sph::PairScalars cj = d.scalars[j];
              sph::add_stress_pair(d.stress[j].a, cj.a22, vgx, vgy, vgz, sax, say, saz);
              const double wx = own.vx - nj.vx, wy = own.vy - nj.vy, wz = own.vz - nj.vz;
              const double vr = wx * rx + wy * ry + wz * rz;
              const bool approaching = vr < 0.0;
              const bool tensile = (tensile_i || (nj.flags & sph::pair_tensile) != 0) && d.artificial_stress_on;
              if (!approaching && !tensile) continue;
              double tgx = 0.0, tgy = 0.0, tgz = 0.0;
              if (approaching) {
                const double minus_pi =
                    sph::pair_minus_viscosity(d, r2, vr, rhoi, cj.density, ci, cj.sound_speed, hs.h, hs.eta2);
                tgx = gx * minus_pi; tgy = gy * minus_pi; tgz = gz * minus_pi;
              }
              if (tensile) {
                const double f = sph::pair_artificial_stress_factor(d, r2, hs.inv_h);
                sph::add_artificial_stress_pair(ri, d.artificial_stress + 6 * j, f, gx, gy, gz, tgx, tgy, tgz);
              }
              sph::add_dissipative_pair(cj.mass, tgx, tgy, tgz, stx, sty, stz);
            }
          }
          out[0] = svx; out[1] = svy; out[2] = svz; out[3] = sax; out[4] = say;
          out[5] = saz; out[6] = stx; out[7] = sty; out[8] = stz;
        },
        SCRIBESPH_DEVICE_LAMBDA(std::size_t i, const double* lanes) {
          if (flags[i] & device_flag_eroded) {
            acceleration[i] = dissipative_acceleration[i] = external_acceleration[i] = Vec3{};  // ballistic
            return;
          }
          double s[9];
          add_up_lanes<9>(lanes, s);
          const Vec3 sum_vg{s[0], s[1], s[2]}, sum_ag{s[3], s[4], s[5]}, sum_tg{s[6], s[7], s[8]};
          const double* a = stress[i].a;
          const Mat3 own{{{{a[0], a[1], a[2]}, {a[3], a[4], a[5]}, {a[6], a[7], d.scalars[i].a22}}}};
          const Vec3 dissipative = sum_tg * f0;
          const Vec3 outside = grain ? external[i] * (1.0 / mass[i]) : Vec3{};
          acceleration[i] = (own * sum_vg + sum_ag) * (f0 / density[i]) + dissipative + outside;
          dissipative_acceleration[i] = dissipative;
          external_acceleration[i] = outside;
          energy[i] += stress_power[i] * dt;
        });
  }

  // sph::Solver::stable_dt: cfl min h/(c + |v|) over the particles in the sums, and the grain's
  // limit from the lightest of them.
  double stable_dt() const {
    const double h = kernel_.h;
    const double* hs = graded_ ? smoothing_length_.data() : nullptr;  // a graded block's h_i
    const std::uint8_t* flags = flags_.data();
    const double* c = sound_speed_.data();
    const Vec3* v = velocity_.data();
    const double* m = mass_.data();
    const auto min_of = SCRIBESPH_DEVICE_LAMBDA(double a, double b) { return b < a ? b : a; };
    const double dt_min = exec_.reduce(
        n_, static_cast<double>(INFINITY),
        SCRIBESPH_DEVICE_LAMBDA(std::size_t i)->double {
          return (flags[i] & device_flag_eroded) ? static_cast<double>(INFINITY)
                                                 : sph::particle_time_step(hs ? hs[i] : h, c[i], norm(v[i]));
        },
        min_of);
    double external = INFINITY;
    if (has_grain_) {
      const double min_mass = exec_.reduce(
          n_, static_cast<double>(INFINITY),
          SCRIBESPH_DEVICE_LAMBDA(std::size_t i)->double {
            return (flags[i] & device_flag_eroded) ? static_cast<double>(INFINITY) : m[i];
          },
          min_of);
      external = grain_->stable_dt(min_mass);
    }
    return sph::stable_time_step(cfl_, dt_min, external);
  }

  template <class T>
  void copy(const Buffer<T>& from, Buffer<T>& to) {
    const T* src = from.data();
    T* dst = to.data();
    exec_.for_each(n_, SCRIBESPH_DEVICE_LAMBDA(std::size_t i) { dst[i] = src[i]; });
  }

 private:

  Exec exec_;
  GrainHooks* grain_;
  std::size_t n_ = 0, fixed_count_ = 0;
  std::uint64_t total_pairs_ = 0, builds_ = 0, steps_ = 0;
  sph::KernelShape kernel_;
  sph::PairData pair_;
  double f0_ = 0.0, cfl_ = 0.0, eps_ = 0.0, list_skin_ = 0.0;
  double list_radius_ = 0.0;  // one radius (a uniform block): the cells and the pair test
  bool erode_ = true, has_grain_ = false;
  bool graded_ = false;     // a smoothing length per particle (docs/grading.md)
  double contact_h_ = 0.0;  // > 0: the penalty stiffness scales with h_i / contact_h_
  Buffer<double> smoothing_length_, list_radii_;
  Buffer<std::uint8_t> class_of_;  // a graded block's radius class per particle
  std::vector<double> classes_;    // its distinct list radii, ascending (host)
  double time_ = 0.0, dt_ = 0.0, first_dt_ = 0.0;
  Vec3 reaction_;
  SurfaceConstants surface_;
  contact::PenaltyParameters penalty_;

  Buffer<Vec3> position_, velocity_, acceleration_, dissipative_acceleration_, external_acceleration_, built_;
  Buffer<double> mass_, density_, sound_speed_, energy_, external_work_, stress_power_, artificial_;
  Buffer<std::uint16_t> material_;
  Buffer<material::PointState> state_;
  Buffer<std::uint8_t> flags_, active_, newly_failed_;
  Buffer<std::uint32_t> fixed_, counts_, indices_, cell_particles_, cell_start_, cell_fill_;
  Buffer<std::uint64_t> offsets_, cell_of_;
  Buffer<float> shapes_;
  Buffer<MaterialConstants> materials_;
  Buffer<sph::PairRecord> records_;
  Buffer<sph::PairStress> stress_;
  Buffer<sph::PairScalars> scalars_;
  Buffer<Vec3> history_, particle_force_, external_force_;
  Buffer<std::uint8_t> in_contact_;
  Buffer<double> particle_energy_;
};

}  // namespace scribesph::gpu
