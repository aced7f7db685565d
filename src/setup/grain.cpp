#include "setup/grain.hpp"
#include "setup/grain_paths.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "contact/rigid_surface.hpp"
#include "core/error.hpp"

namespace scribesph::setup {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// The lower layers (grain_shapes, stl, penalty) name the key or the file but not the case file.
[[noreturn]] void rethrow_with_source(const std::string& source, const InputError& e,
                                      std::string_view prefix) {
  throw InputError(fmt::format("{}: {}{}", source, prefix, e.what()));
}

// A lower layer's message about a grain key ("tool.friction: ...") for the grain's own table, with
// the case file in front; a message without a key gets `prefix`.
[[noreturn]] void rethrow_for_grain(const GrainKeys& keys, const InputError& e, const std::string& prefix) {
  std::string_view what = e.what();
  if (what.starts_with("tool.")) {
    what.remove_prefix(5);
    throw InputError(fmt::format("{}: {}.{}", keys.file, keys.table, what));
  }
  rethrow_with_source(keys.file, e, prefix);
}

// The times t >= 0 that satisfy a set of strict linear inequalities a + b t > 0.
struct TimeWindow {
  double begin = 0.0, end = infinity;
  bool empty() const { return !(begin < end); }
  void require(double a, double b) {
    if (b == 0.0) {
      if (!(a > 0.0)) end = -infinity;
      return;
    }
    const double t = -a / b;
    if (b > 0.0)
      begin = std::max(begin, t);
    else
      end = std::min(end, t);
  }
};

double softest_p_wave_modulus(const Case& c, const Workpiece& w) {
  // Workpiece::materials may have moved into the solver already; the case describes them as well.
  std::vector<std::unique_ptr<material::Model>> rebuilt;
  const std::vector<std::unique_ptr<material::Model>>* models = &w.materials;
  // A graded block's homogenised material (after c.materials) lies on the coarse levels, which the
  // grain does not meet.
  const bool usable =
      w.materials.size() >= c.materials.size() &&
      std::all_of(w.materials.begin(), w.materials.end(), [](const auto& m) { return m != nullptr; });
  if (!usable) {
    rebuilt = material_models(c);
    models = &rebuilt;
  }
  double softest = infinity;
  for (std::size_t i = 0; i < c.materials.size(); ++i) {
    // A material no particle uses (a fibre phase defined but not placed) does not touch the grain.
    if (i < w.particles_per_material.size() && w.particles_per_material[i] == 0) continue;
    const material::Model& m = *(*models)[i];
    softest = std::min(softest, m.bulk_modulus() + 4.0 * m.shear_modulus() / 3.0);
  }
  if (!std::isfinite(softest)) {
    throw InputError(
        fmt::format("{}: workpiece.material: the workpiece has no material with particles", c.source));
  }
  return softest;
}

geometry::GrainGeometry grain_geometry(const GrainSettings& t, const GrainKeys& keys) {
  try {
    return geometry::make_grain_geometry(t);
  } catch (const InputError& e) {
    // The STL reader's messages start with the file, the others with their key ("tool.ab_length:
    // ...", which a grain of [[tools]] names by its own table).
    const std::string_view what = e.what();
    const auto* stl = std::get_if<geometry::shapes::Stl::Parameters>(&t.shape);
    const bool names_file = stl && !stl->file.empty() && what.starts_with(stl->file);
    if (names_file) rethrow_with_source(keys.file, e, keys.table + ".file: ");
    rethrow_for_grain(keys, e, keys.table + ": ");
  }
}

// The grain's reference point at t = 0.
Vec3 start_position(const GrainSettings& t, const geometry::GrainGeometry& g) {
  if (t.start) return *t.start;
  // The reference point is the lowest point of every shape; the cutting part is what lies below
  // z = 0, i.e. at or below the grain-frame height reference.z + depth_of_cut.
  const std::optional<double> front = front_below(g, g.reference_point.z + t.depth_of_cut);
  const double front_x = front.value_or(g.reference_point.x) - g.reference_point.x;
  return {-t.start_gap - front_x, 0.0, -t.depth_of_cut};
}

// The key a placement error is about: the start when the user gave one, else `fallback`.
std::string_view placement_key(const GrainSettings& t, std::string_view fallback) {
  return t.start ? "start" : fallback;
}

}  // namespace

Vec3 grain_velocity(const GrainSettings& t, const GrainKeys& source) {
  if (!std::isfinite(t.speed) || t.speed <= 0.0) {
    fail(source, "speed", fmt::format("must be positive, got {:.6g} m/s", t.speed));
  }
  const Vec3 d0 = t.direction;
  if (!std::isfinite(norm2(d0)) || norm2(d0) == 0.0)
    fail(source, "direction", "must be a finite, non-zero vector");
  const Vec3 d = normalized(d0);
  Vec3 path = d;
  if (t.inclination != 0.0) {
    // e: perpendicular to d in the vertical plane through d, upwards. d vertical has none; such a
    // direction is refused by build_grain anyway (no +x component).
    Vec3 e = Vec3{0.0, 0.0, 1.0} - d.z * d;
    if (norm2(e) > 0.0) e = normalized(e);
    path = std::cos(t.inclination) * d - std::sin(t.inclination) * e;
  }
  return t.speed * path;
}

std::vector<double> path_sample_times(const contact::GrainPath& path, double end_time, double step,
                                      std::size_t max_samples) {
  const double length = path.length(end_time);
  const auto samples =
      static_cast<std::size_t>(std::min(static_cast<double>(max_samples), std::ceil(length / step))) + 1;
  std::vector<double> times(samples);
  for (std::size_t s = 0; s < samples; ++s) {
    times[s] = s + 1 == samples ? end_time : path.time_at_length(length * static_cast<double>(s) / (samples - 1));
  }
  return times;
}

std::optional<double> front_below(const geometry::GrainGeometry& grain, double z_cut) {
  return front_along(grain, z_cut, {1.0, 0.0, 0.0});
}

std::optional<double> front_along(const geometry::GrainGeometry& grain, double z_cut, const Vec3& d) {
  // Along x (d = [1, 0, 0]) the coordinate is p.x itself, so that front_below keeps its bits.
  const bool along_x = d == Vec3{1.0, 0.0, 0.0};
  auto coordinate = [&](const Vec3& p) { return along_x ? p.x : dot(p, d); };
  if (const geometry::Sphere* sphere = std::get_if<geometry::Sphere>(&grain.analytic)) {
    const geometry::Sphere& s = *sphere;
    const double below_centre = s.centre.z - z_cut;  // > 0: the cut is below the centre
    if (below_centre >= s.radius) return std::nullopt;
    if (below_centre <= 0.0) return coordinate(s.centre) + s.radius;
    return coordinate(s.centre) + std::sqrt(s.radius * s.radius - below_centre * below_centre);
  }
  // The part of a mesh below a plane is bounded by the vertices below it and the points where edges
  // cross it; a linear function (x) takes its maximum over that part at one of them.
  std::optional<double> front;
  auto take = [&](double x) { front = front ? std::max(*front, x) : x; };
  const auto& v = grain.mesh.vertices;
  for (const Vec3& p : v)
    if (p.z <= z_cut) take(coordinate(p));
  for (const auto& tri : grain.mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      const Vec3& a = v[tri[e]];
      const Vec3& b = v[tri[(e + 1) % 3]];
      if ((a.z < z_cut) != (b.z < z_cut) && a.z != b.z)
        take(coordinate(a) + (coordinate(b) - coordinate(a)) * (z_cut - a.z) / (b.z - a.z));
    }
  }
  return front;
}

namespace {

// The grain's straight path: its reference point at t = 0, its velocity, and its grain-frame
// bounds moved to the world at t = 0 (the box at time t is this one moved by velocity t).
struct LinePath {
  Vec3 start, velocity;
  Vec3 shift;           // grain frame -> world at t = 0
  Vec3 box_lo, box_hi;  // world box of the grain at t = 0
  std::string text;     // "from [..] along [..]", for the messages
};

// When the grain is over the block: the reference point leaves it at t_exit; it is over the block
// (in x and y) and low enough to cut from cutting_begin on.
struct BlockPassage {
  double t_exit = 0.0;
  double cutting_begin = 0.0;
};

// The path must cross the block, low enough to cut it but above its bottom, else InputError naming
// the key to change.
BlockPassage check_path(const GrainSettings& t, const GrainKeys& source, const LinePath& path,
                        const Vec3& block_lo, const Vec3& block_hi) {
  const Vec3 velocity = path.velocity;
  const double lowest0 = path.start.z;  // the reference point is the lowest point of every shape
  // Times at which the grain's box overlaps the block along x: the rest of the checks look there.
  TimeWindow over_block;
  over_block.require(path.box_hi.x - block_lo.x, velocity.x);
  over_block.require(block_hi.x - path.box_lo.x, -velocity.x);
  if (over_block.empty()) {
    if (velocity.x > 0.0) {
      fail(source, placement_key(t, "start_gap"),
           fmt::format("the grain starts past the block's back face x = {} (its path {})", um(block_hi.x),
                       path.text));
    }
    fail(source, placement_key(t, "direction"),
         fmt::format("the grain's path {} passes beside the block (x in [{}, {}]) and never reaches it", path.text,
                     um(block_lo.x), um(block_hi.x)));
  }
  TimeWindow beside = over_block;
  beside.require(path.box_hi.y - block_lo.y, velocity.y);
  beside.require(block_hi.y - path.box_lo.y, -velocity.y);
  if (beside.empty()) {
    fail(source, placement_key(t, "direction"),
         fmt::format("the grain's path {} passes beside the block (y in [{}, {}]) and never reaches it",
                     path.text, um(block_lo.y), um(block_hi.y)));
  }
  TimeWindow cutting = beside;
  cutting.require(block_hi.z - lowest0, -velocity.z);
  cutting.require(path.box_hi.z - block_lo.z, velocity.z);
  if (cutting.empty()) {
    const bool above = lowest0 >= block_hi.z || velocity.z > 0.0;
    fail(source, placement_key(t, t.inclination != 0.0 ? "inclination" : "depth_of_cut"),
         fmt::format("the grain's path {} passes {} the block (z in [{}, 0]) and never cuts it", path.text,
                     above ? "above" : "below", um(block_lo.z)));
  }

  // The reference point leaves the block's footprint at t_exit (through the face it moves towards in
  // x or in y, whichever comes first); until then the grain must stay above its bottom.
  double t_exit = infinity;
  if (velocity.x != 0.0) t_exit = ((velocity.x > 0.0 ? block_hi.x : block_lo.x) - path.start.x) / velocity.x;
  if (velocity.y != 0.0)
    t_exit = std::min(t_exit, ((velocity.y > 0.0 ? block_hi.y : block_lo.y) - path.start.y) / velocity.y);
  const double lowest_exit = lowest0 + velocity.z * std::max(t_exit, 0.0);
  if (std::min(lowest0, lowest_exit) <= block_lo.z) {
    const std::string_view key = t.start ? (lowest0 <= block_lo.z ? "start" : "inclination")
                                         : (lowest0 <= block_lo.z ? "depth_of_cut" : "inclination");
    fail(source, key,
         fmt::format(
             "the grain's lowest point reaches z = {}, at or below the block's bottom z = {}: it would cut "
             "through the whole block",
             um(std::min(lowest0, lowest_exit)), um(block_lo.z)));
  }
  return {t_exit, cutting.begin};
}

// First contact: the first time the grain's part below the top surface reaches the front face, or
// -1 when it does not before `horizon`. Found on a grid of the travel and refined by bisection (the
// part below z = 0 changes with time on an inclined path, so there is no closed form for every shape).
double first_contact_time(const geometry::GrainGeometry& g, const LinePath& path, const Vec3& block_lo,
                          const Vec3& block_hi, double horizon) {
  // Along +x the front face x = 0; along another horizontal direction d the line across d where the
  // reference point's path enters the block's footprint.
  const Vec3 d = normalized(Vec3{path.velocity.x, path.velocity.y, 0.0});
  const bool along_x = d == Vec3{1.0, 0.0, 0.0};
  double entry = block_lo.x;
  if (!along_x) {
    double s_in = -infinity;  // the slab entry of the reference point's horizontal line
    for (int k = 0; k < 2; ++k) {
      if (d[k] != 0.0) s_in = std::max(s_in, ((d[k] > 0.0 ? block_lo[k] : block_hi[k]) - path.start[k]) / d[k]);
    }
    entry = dot(Vec3{path.start.x, path.start.y, 0.0}, d) + s_in;
  }
  auto reaches_front = [&](double time) {
    const Vec3 tr = path.shift + path.velocity * time;  // grain frame -> world
    if (along_x) {
      const std::optional<double> front = front_below(g, block_hi.z - tr.z);
      return front && *front + tr.x >= block_lo.x;
    }
    const std::optional<double> front = front_along(g, block_hi.z - tr.z, d);
    return front && *front + dot(tr, d) >= entry;
  };
  if (reaches_front(0.0)) return 0.0;
  constexpr int samples = 512;
  double before = 0.0;
  for (int s = 1; s <= samples; ++s) {
    const double time = horizon * s / samples;
    if (reaches_front(time)) {
      double lo = before, hi = time;
      for (int it = 0; it < 100 && hi - lo > 1e-15 * horizon; ++it) {
        const double mid = 0.5 * (lo + hi);
        (reaches_front(mid) ? hi : lo) = mid;
      }
      return hi;
    }
    before = time;
  }
  return -1.0;
}

}  // namespace

namespace {

// A straight scribe (not an indentation): placed by tool.start, or by depth_of_cut and start_gap in
// front of the face x = 0 for a path with a +x component.
PathPlan plan_straight(const GrainSettings& t, const GrainKeys& source, const geometry::GrainGeometry& g,
                       const geometry::Box& bounds, const Vec3& block_lo, const Vec3& block_hi, double lateral) {
  LinePath path;
  path.velocity = grain_velocity(t, source);
  path.start = start_position(t, g) + Vec3{0.0, lateral, 0.0};
  const Vec3 velocity = path.velocity;
  if (!t.start && !(velocity.x > 1e-12 * t.speed)) {
    fail(source, t.inclination != 0.0 && t.direction.x > 0.0 ? "inclination" : "direction",
         fmt::format(
             "the grain's path [{:.6g}, {:.6g}, {:.6g}] m/s has no +x component; depth_of_cut and start_gap "
             "place a grain that scribes along +x, entering the block through its front face x = 0: give "
             "tool.start for a path along another direction",
             velocity.x, velocity.y, velocity.z));
  }
  if (velocity.x == 0.0 && velocity.y == 0.0) {
    fail(source, "direction",
         "a vertical path must point into the surface (z < 0: an indentation); this one rises from below the block");
  }
  // World box of the grain at time t: grain-frame bounds + shift + velocity t.
  path.shift = path.start - g.reference_point;
  path.box_lo = bounds.min + path.shift;
  path.box_hi = bounds.max + path.shift;
  path.text = fmt::format("from {} along [{:.4g}, {:.4g}, {:.4g}]", um(path.start), velocity.x / t.speed,
                          velocity.y / t.speed, velocity.z / t.speed);

  const BlockPassage passage = check_path(t, source, path, block_lo, block_hi);
  const double horizon = std::max(passage.t_exit, passage.cutting_begin);
  const double first_contact = first_contact_time(g, path, block_lo, block_hi, horizon);
  if (first_contact < 0.0) {
    fail(source, placement_key(t, t.inclination != 0.0 ? "inclination" : "depth_of_cut"),
         fmt::format("the grain's path {} stays above the top surface z = 0 until it has passed the block",
                     path.text));
  }
  const double speed = norm(velocity);
  return {contact::StraightPath{path.start, velocity}, speed * first_contact,
          speed * std::max(0.0, passage.t_exit - first_contact)};
}

}  // namespace

Grain build_grain(const Case& c, std::size_t k, const Workpiece& workpiece) {
  if (k >= c.grains.size()) throw std::logic_error("build_grain: the case has no such grain");
  const GrainSettings& t = c.grains[k];
  const GrainKeys source = c.grain_keys(k);

  Grain grain;
  grain.geometry = grain_geometry(t, source);
  const geometry::GrainGeometry& g = grain.geometry;
  contact::RigidSurface surface = contact::RigidSurface::from_grain(g, t.surface == setup::GrainSurface::analytic);
  const Vec3 block_lo = workpiece.lattice.lower_corner();
  const Vec3 block_hi = workpiece.lattice.upper_corner();
  const double lateral = c.continuation.lateral_shift();
  const PathPlan plan = t.path == GrainPathKind::arc ? plan_arc(t, source, g, block_lo, block_hi, lateral)
                        : is_indentation(t)
                            ? plan_indentation(t, source, block_lo, block_hi, lateral)
                            : plan_straight(t, source, g, surface.bounds(), block_lo, block_hi, lateral);
  grain.travel_to_block = plan.travel_to_block;
  grain.travel_through_block = plan.travel_through_block;

  grain.p_wave_modulus = softest_p_wave_modulus(c, workpiece);
  contact::PenaltyParameters penalty;
  try {
    penalty = contact::default_penalty_parameters(grain.p_wave_modulus, workpiece.lattice.spacing, t.friction,
                                                  t.stiffness_scale);
  } catch (const InputError& e) {
    rethrow_for_grain(source, e, "");
  }
  grain.contact = std::make_unique<contact::GrainContact>(std::move(surface), g.reference_point, plan.path, penalty,
                                                          workpiece.particles.size());
  if (c.workpiece.levels() > 1) grain.contact->grade_stiffness(c.solver.smoothing_factor * c.workpiece.spacing);
  return grain;
}

std::vector<Grain> build_grains(const Case& c, const Workpiece& workpiece) {
  std::vector<Grain> grains;
  for (std::size_t k = 0; k < c.grains.size(); ++k) grains.push_back(build_grain(c, k, workpiece));
  return grains;
}

std::vector<const contact::GrainContact*> grain_contacts(const std::vector<Grain>& grains) {
  std::vector<const contact::GrainContact*> contacts;
  for (const Grain& g : grains) contacts.push_back(g.contact.get());
  return contacts;
}

double travel(const contact::GrainContact* grain, double time) { return grain ? grain->path().length(time) : 0.0; }

Vec3 horizontal_travel_direction(const contact::GrainContact* grain) {
  if (!grain) return {};
  const Vec3 d = grain->path().tangent(0.0);
  const double h = std::hypot(d.x, d.y);
  return h > 1e-12 ? Vec3{d.x / h, d.y / h, 0.0} : Vec3{};
}

double run_end_time(const Case& c, std::span<const contact::GrainContact* const> grains) {
  double end = c.run.end_time.value_or(std::numeric_limits<double>::infinity());
  if (c.run.travel && !grains.empty()) {
    double travelled = 0.0;  // when the last grain has travelled run.travel
    for (const contact::GrainContact* g : grains) travelled = std::max(travelled, g->path().time_at_length(*c.run.travel));
    end = std::min(end, travelled);
  }
  if (!std::isfinite(end)) {
    throw InputError(fmt::format("{}: run.end_time: the run has no end; give run.end_time or run.travel", c.source));
  }
  return end;
}

}  // namespace scribesph::setup
