#include "geometry/grain_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::geometry {

namespace {

bool finite(const Vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

// Reverses any triangle whose normal points towards `inside` (valid for a star-shaped mesh).
void orient_away_from(TriangleMesh& mesh, const Vec3& inside) {
  for (auto& t : mesh.triangles) {
    const Vec3 &p = mesh.vertices[t[0]], &q = mesh.vertices[t[1]], &r = mesh.vertices[t[2]];
    const Vec3 n = cross(q - p, r - p);
    if (dot(n, (p + q + r) / 3.0 - inside) < 0.0) std::swap(t[1], t[2]);
  }
}

Vec3 rotate_about(int axis, double radians, const Vec3& p) {
  const double c = std::cos(radians), s = std::sin(radians);
  switch (axis) {
    case 0:
      return {p.x, c * p.y - s * p.z, s * p.y + c * p.z};
    case 1:
      return {c * p.x + s * p.z, p.y, -s * p.x + c * p.z};
    default:
      return {c * p.x - s * p.y, s * p.x + c * p.y, p.z};
  }
}

}  // namespace

double indenter_height(const ShapePlacement& at) {
  const double depth = std::max(at.depth_of_cut, at.start ? -at.start->z : 0.0);
  return default_edge_height(std::max(depth, 0.0));
}

TetraEdges tetra_preset(std::string_view name) {
  // SPEC section 1 / the paper, section 2: |AB| and the unit vectors along AC and AD as printed.
  if (name == "paper_20ms") return {76.4e-6, {0.318, 0.844, 0.431}, {0.505, -0.634, 0.583}};
  if (name == "paper_40ms") return {38.2e-6, {0.680, 0.642, 0.355}, {0.560, -0.606, 0.564}};
  throw InputError(
      fmt::format("tool.preset: unknown tetra preset '{}' (expected paper_20ms or paper_40ms)", name));
}

double default_edge_height(double depth_of_cut) { return 1.5 * depth_of_cut + 5e-6; }

TetraGrain make_tetra(const TetraEdges& edges, double edge_height) {
  if (!std::isfinite(edges.ab_length) || edges.ab_length <= 0.0) {
    throw InputError(fmt::format("tool.ab_length: must be positive, got {} m", edges.ab_length));
  }
  if (!std::isfinite(edge_height) || edge_height <= 0.0) {
    throw InputError(fmt::format("tool.edge_height: must be positive, got {} m", edge_height));
  }
  auto direction = [](const Vec3& e, const char* key) {
    if (!finite(e) || norm(e) == 0.0)
      throw InputError(fmt::format("tool.{}: must be a finite, non-zero vector", key));
    const Vec3 unit = normalized(e);
    if (unit.z <= 1e-6) {
      throw InputError(fmt::format(
          "tool.{}: the edge [{}, {}, {}] does not rise above A (its z component must be positive)", key, e.x,
          e.y, e.z));
    }
    return unit;
  };
  const Vec3 ac = direction(edges.ac, "ac");
  const Vec3 ad = direction(edges.ad, "ad");
  TetraGrain g;
  g.a = {0, 0, 0};
  g.b = g.a - edges.ab_length * Vec3{1, 0, 0};
  g.c = g.a + (edge_height / ac.z) * ac;
  g.d = g.a + (edge_height / ad.z) * ad;
  const double six_volume = dot(g.b - g.a, cross(g.c - g.a, g.d - g.a));
  const double scale = edges.ab_length * norm(g.c - g.a) * norm(g.d - g.a);
  if (std::abs(six_volume) < 1e-9 * scale) {
    throw InputError("tool.ac: A, B, C and D are coplanar: the edges AB, AC and AD span no volume");
  }
  // A must be the lowest point (B is level with it, C and D above by construction).
  const double lowest = std::min({g.b.z, g.c.z, g.d.z});
  if (lowest < g.a.z) throw InputError("tool: A is not the lowest point of the tetra grain");
  return g;
}

TriangleMesh tetra_mesh(const TetraGrain& g) {
  TriangleMesh mesh;
  mesh.vertices = {g.a, g.b, g.c, g.d};
  mesh.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  orient_away_from(mesh, (g.a + g.b + g.c + g.d) / 4.0);
  return mesh;
}

TriangleMesh icosphere(double radius, int subdivisions, const Vec3& centre) {
  if (!std::isfinite(radius) || radius <= 0.0) {
    throw InputError(fmt::format("tool.radius: must be positive, got {} m", radius));
  }
  const double t = std::numbers::phi;
  TriangleMesh mesh;
  mesh.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  mesh.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& v : mesh.vertices) v = normalized(v);
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      mesh.vertices.push_back(normalized(mesh.vertices[a] + mesh.vertices[b]));
      const auto index = static_cast<std::uint32_t>(mesh.vertices.size() - 1);
      midpoints.emplace(key, index);
      return index;
    };
    std::vector<std::array<std::uint32_t, 3>> finer;
    finer.reserve(4 * mesh.triangles.size());
    for (const auto& f : mesh.triangles) {
      const std::uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(finer);
  }
  for (auto& v : mesh.vertices) v = centre + radius * v;
  orient_away_from(mesh, centre);
  return mesh;
}

double icosphere_chord_error(const TriangleMesh& sphere, double radius, const Vec3& centre) {
  double worst = 0.0;
  for (const auto& f : sphere.triangles) {
    const Vec3 &p = sphere.vertices[f[0]], &q = sphere.vertices[f[1]], &r = sphere.vertices[f[2]];
    const Vec3 n = normalized(cross(q - p, r - p));
    worst = std::max(worst, radius - std::abs(dot(p - centre, n)));
  }
  return worst;
}

namespace {

// Apex at the origin, a ring of `ring.size()` vertices at z = height, the side triangles (apex, k,
// k + 1) and a fan over the top from its centre; outward.
TriangleMesh apex_and_ring(const std::vector<Vec3>& ring, double height) {
  TriangleMesh mesh;
  mesh.vertices.push_back({0, 0, 0});
  mesh.vertices.insert(mesh.vertices.end(), ring.begin(), ring.end());
  mesh.vertices.push_back({0, 0, height});
  const auto n = static_cast<std::uint32_t>(ring.size());
  const std::uint32_t top = n + 1;
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t a = 1 + k, b = 1 + (k + 1) % n;
    mesh.triangles.push_back({0, a, b});
    mesh.triangles.push_back({top, b, a});
  }
  orient_away_from(mesh, {0, 0, 0.75 * height});  // the centroid of a cone or pyramid
  return mesh;
}

void check_height(double height) {
  if (!std::isfinite(height) || height <= 0.0) {
    throw InputError(fmt::format("tool.depth_of_cut: the grain's height must be positive, got {} m", height));
  }
}

}  // namespace

void check_cone_angle(double half_angle) {
  if (!(half_angle > 0.0 && half_angle < 0.5 * std::numbers::pi)) {
    throw InputError(fmt::format("tool.cone_angle: must be in (0, 90) deg, got {:.6g} deg",
                                 half_angle * 180.0 / std::numbers::pi));
  }
}

TriangleMesh pyramid_mesh(const Pyramid& p) {
  check_height(p.height);
  if (p.faces < 3 || !(p.face_axis_angle > 0.0 && p.face_axis_angle < 0.5 * std::numbers::pi)) {
    throw std::invalid_argument("pyramid_mesh: needs 3 or more faces and a face angle in (0, 90) deg");
  }
  // Face k faces the direction 2 pi k / n; the corners lie between the faces, at the circumradius
  // of the polygon of inradius height tan(psi).
  const double step = 2.0 * std::numbers::pi / p.faces;
  const double corner_radius = p.height * std::tan(p.face_axis_angle) / std::cos(0.5 * step);
  std::vector<Vec3> ring;
  for (int k = 0; k < p.faces; ++k) {
    const double angle = (k + 0.5) * step;
    ring.push_back({corner_radius * std::cos(angle), corner_radius * std::sin(angle), p.height});
  }
  return apex_and_ring(ring, p.height);
}

TriangleMesh cone_mesh(const Cone& c) {
  check_height(c.height);
  check_cone_angle(c.half_angle);
  const double radius = c.height * std::tan(c.half_angle);
  std::vector<Vec3> ring;
  for (int k = 0; k < kConeSegments; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / kConeSegments;
    ring.push_back({radius * std::cos(angle), radius * std::sin(angle), c.height});
  }
  return apex_and_ring(ring, c.height);
}

double section_area(const TriangleMesh& mesh, double z) {
  // Each triangle that the plane cuts contributes the segment of the cut, directed so that the solid
  // lies on its left seen from +z (along ez x n for the outward normal n); the section's area is
  // then the sum of (p x q).z / 2 over the segments (Green's theorem), for any number of loops.
  double twice_area = 0.0;
  for (const auto& t : mesh.triangles) {
    std::array<Vec3, 2> cut;
    int found = 0;
    for (int e = 0; e < 3 && found < 2; ++e) {
      const Vec3& a = mesh.vertices[t[e]];
      const Vec3& b = mesh.vertices[t[(e + 1) % 3]];
      if ((a.z < z) != (b.z < z)) cut[found++] = a + ((z - a.z) / (b.z - a.z)) * (b - a);
    }
    if (found < 2) continue;
    const Vec3 n = cross(mesh.vertices[t[1]] - mesh.vertices[t[0]], mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    const Vec3 along{-n.y, n.x, 0.0};  // ez x n
    if (dot(cut[1] - cut[0], along) < 0.0) std::swap(cut[0], cut[1]);
    twice_area += cut[0].x * cut[1].y - cut[0].y * cut[1].x;
  }
  return 0.5 * twice_area;
}

void scale_and_rotate(TriangleMesh& mesh, double scale, const Vec3& rotation_deg) {
  const double to_rad = std::numbers::pi / 180.0;
  for (auto& v : mesh.vertices) {
    Vec3 p = scale * v;
    p = rotate_about(0, rotation_deg.x * to_rad, p);
    p = rotate_about(1, rotation_deg.y * to_rad, p);
    v = rotate_about(2, rotation_deg.z * to_rad, p);
  }
  if (scale < 0.0)  // a mirror turns the triangles inside out
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

Vec3 lowest_point(const TriangleMesh& mesh) {
  const Box box = bounding_box(mesh);
  const double tolerance = 1e-9 * norm(box.max - box.min);
  Vec3 sum;
  int count = 0;
  for (const Vec3& v : mesh.vertices)
    if (v.z <= box.min.z + tolerance) {
      sum += v;
      ++count;
    }
  Vec3 lowest = sum / static_cast<double>(std::max(count, 1));
  lowest.z = box.min.z;
  return lowest;
}

GrainGeometry make_grain_geometry(const GrainShapeSettings& s, int sphere_subdivisions) {
  return GrainShapes::build(s.shape, ShapePlacement{s.depth_of_cut, s.start, sphere_subdivisions});
}

Vec3 reference_point(const GrainGeometry& grain) { return grain.reference_point; }

double projected_area(const GrainGeometry& grain, double depth) {
  if (!(depth > 0.0)) return 0.0;
  if (const Sphere* sphere = std::get_if<Sphere>(&grain.analytic)) {
    const double h = std::min(depth, 2.0 * sphere->radius);
    return std::numbers::pi * h * (2.0 * sphere->radius - h);
  }
  if (const Cone* cone = std::get_if<Cone>(&grain.analytic)) {
    const double r = std::min(depth, cone->height) * std::tan(cone->half_angle);
    return std::numbers::pi * r * r;
  }
  return section_area(grain.mesh, grain.reference_point.z + depth);
}

}  // namespace scribesph::geometry
