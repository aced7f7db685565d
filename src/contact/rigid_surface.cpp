#include "contact/rigid_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <unordered_map>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scribesph::contact {

namespace {

using geometry::Box;

// Which part of a triangle its closest point lies on.
enum class Feature : std::uint8_t { face, edge01, edge12, edge20, vertex0, vertex1, vertex2 };

// Closest point to p on triangle (a, b, c), by the Voronoi regions of its vertices, edges and face
// (the classic barycentric region test).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Feature& feature) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    feature = Feature::vertex0;
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) {
    feature = Feature::vertex1;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    feature = Feature::edge01;
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) {
    feature = Feature::vertex2;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    feature = Feature::edge20;
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    feature = Feature::edge12;
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  feature = Feature::face;
  const double denominator = 1.0 / (va + vb + vc);
  return a + (vb * denominator) * ab + (vc * denominator) * ac;
}

double box_distance2(const Box& box, const Vec3& p) {
  double d2 = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double below = box.min[c] - p[c], above = p[c] - box.max[c];
    const double d = std::max({below, above, 0.0});
    d2 += d * d;
  }
  return d2;
}

Box triangle_box(const Vec3& a, const Vec3& b, const Vec3& c) {
  Box box;
  for (int k = 0; k < 3; ++k) {
    box.min[k] = std::min({a[k], b[k], c[k]});
    box.max[k] = std::max({a[k], b[k], c[k]});
  }
  return box;
}

Box merge(const Box& x, const Box& y) {
  Box box;
  for (int k = 0; k < 3; ++k) {
    box.min[k] = std::min(x.min[k], y.min[k]);
    box.max[k] = std::max(x.max[k], y.max[k]);
  }
  return box;
}

constexpr std::uint32_t kLeafSize = 4;

}  // namespace

MeshDistance::MeshDistance(const geometry::TriangleMesh& mesh)
    : vertices_(mesh.vertices), triangles_(mesh.triangles) {
  if (triangles_.empty()) throw InputError("tool: the grain's mesh has no triangles");
  bounds_ = geometry::bounding_box(mesh);
  length_scale_ = std::max(norm(bounds_.max - bounds_.min), std::numeric_limits<double>::min());

  // Bounding-volume hierarchy over triangle centroids, median split on the longest axis.
  std::vector<Vec3> centroids(triangles_.size());
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const auto& f = triangles_[t];
    centroids[t] = (vertices_[f[0]] + vertices_[f[1]] + vertices_[f[2]]) / 3.0;
  }
  nodes_.reserve(2 * triangles_.size() / kLeafSize + 2);
  build(0, static_cast<std::uint32_t>(triangles_.size()), centroids);

  // Pseudo-normals, on the triangles in their BVH order.
  const std::size_t n = triangles_.size();
  face_normals_.resize(n);
  edge_normals_.assign(3 * n, Vec3{});
  vertex_normals_.assign(vertices_.size(), Vec3{});
  std::unordered_map<std::uint64_t, Vec3> edge_sums;
  edge_sums.reserve(3 * n);
  auto edge_key = [](std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  };
  for (std::size_t t = 0; t < n; ++t) {
    const auto& f = triangles_[t];
    const Vec3 normal = cross(vertices_[f[1]] - vertices_[f[0]], vertices_[f[2]] - vertices_[f[0]]);
    const double length = norm(normal);
    face_normals_[t] = length > 0.0 ? normal / length : Vec3{};
    for (int e = 0; e < 3; ++e) {
      edge_sums[edge_key(f[e], f[(e + 1) % 3])] += face_normals_[t];
      // The angle of the face at vertex e weights its normal there.
      const Vec3 to_next = vertices_[f[(e + 1) % 3]] - vertices_[f[e]];
      const Vec3 to_prev = vertices_[f[(e + 2) % 3]] - vertices_[f[e]];
      const double cosine = std::clamp(dot(to_next, to_prev) / (norm(to_next) * norm(to_prev)), -1.0, 1.0);
      vertex_normals_[f[e]] += std::acos(cosine) * face_normals_[t];
    }
  }
  for (std::size_t t = 0; t < n; ++t)
    for (int e = 0; e < 3; ++e)
      edge_normals_[3 * t + e] = edge_sums[edge_key(triangles_[t][e], triangles_[t][(e + 1) % 3])];
}

std::uint32_t MeshDistance::build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Box box{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}}, centre_box = box;
  for (std::uint32_t t = begin; t < end; ++t) {
    const auto& f = triangles_[t];
    box = merge(box, triangle_box(vertices_[f[0]], vertices_[f[1]], vertices_[f[2]]));
    centre_box = merge(centre_box, Box{centroids[t], centroids[t]});
  }
  nodes_[index].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  const Vec3 extent = centre_box.max - centre_box.min;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  const std::uint32_t middle = begin + (end - begin) / 2;
  // Sort a permutation of [begin, end) by centroid, then apply it to triangles and centroids.
  std::vector<std::uint32_t> order(end - begin);
  std::iota(order.begin(), order.end(), begin);
  std::nth_element(order.begin(), order.begin() + (middle - begin), order.end(),
                   [&](std::uint32_t x, std::uint32_t y) { return centroids[x][axis] < centroids[y][axis]; });
  std::vector<std::array<std::uint32_t, 3>> triangles(order.size());
  std::vector<Vec3> centres(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    triangles[k] = triangles_[order[k]];
    centres[k] = centroids[order[k]];
  }
  std::copy(triangles.begin(), triangles.end(), triangles_.begin() + begin);
  std::copy(centres.begin(), centres.end(), centroids.begin() + begin);
  const std::uint32_t left = build(begin, middle, centroids);
  const std::uint32_t right = build(middle, end, centroids);
  nodes_[index].first = left;
  nodes_[index].count = 0;
  nodes_[index].right = right;
  return index;
}

SurfaceQuery MeshDistance::query(const Vec3& p) const {
  double best2 = std::numeric_limits<double>::infinity();
  Vec3 best_point;
  Vec3 best_pseudo_normal;
  // Depth-first, nearer child first; each stack entry carries its box distance so it is computed once.
  struct Entry {
    std::uint32_t node;
    double distance2;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, box_distance2(nodes_[0].box, p)};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.distance2 >= best2) continue;
    const Node& node = nodes_[entry.node];
    if (node.count > 0) {
      for (std::uint32_t t = node.first; t < node.first + node.count; ++t) {
        const auto& f = triangles_[t];
        Feature feature;
        const Vec3 c = closest_on_triangle(p, vertices_[f[0]], vertices_[f[1]], vertices_[f[2]], feature);
        const double d2 = norm2(p - c);
        if (d2 >= best2) continue;
        best2 = d2;
        best_point = c;
        switch (feature) {
          case Feature::face:
            best_pseudo_normal = face_normals_[t];
            break;
          case Feature::edge01:
            best_pseudo_normal = edge_normals_[3 * t];
            break;
          case Feature::edge12:
            best_pseudo_normal = edge_normals_[3 * t + 1];
            break;
          case Feature::edge20:
            best_pseudo_normal = edge_normals_[3 * t + 2];
            break;
          case Feature::vertex0:
            best_pseudo_normal = vertex_normals_[f[0]];
            break;
          case Feature::vertex1:
            best_pseudo_normal = vertex_normals_[f[1]];
            break;
          case Feature::vertex2:
            best_pseudo_normal = vertex_normals_[f[2]];
            break;
        }
      }
      continue;
    }
    // Inner node: visit the nearer child first (pushed last).
    const double left2 = box_distance2(nodes_[node.first].box, p);
    const double right2 = box_distance2(nodes_[node.right].box, p);
    const bool left_first = left2 <= right2;
    const Entry near{left_first ? node.first : node.right, std::min(left2, right2)};
    const Entry far{left_first ? node.right : node.first, std::max(left2, right2)};
    if (far.distance2 < best2) stack[top++] = far;
    if (near.distance2 < best2) stack[top++] = near;
  }
  SurfaceQuery result;
  result.closest_point = best_point;
  const double distance = std::sqrt(best2);
  const bool outside = dot(p - best_point, best_pseudo_normal) >= 0.0;
  result.signed_distance = outside ? distance : -distance;
  if (distance > 1e-12 * length_scale_) {
    result.normal = (outside ? 1.0 : -1.0) / distance * (p - best_point);
  } else {
    result.normal = normalized(best_pseudo_normal);
  }
  return result;
}

RigidSurface RigidSurface::from_mesh(const geometry::TriangleMesh& mesh) {
  RigidSurface surface;
  surface.kind_ = Kind::mesh;
  surface.mesh_ = MeshDistance(mesh);
  surface.bounds_ = surface.mesh_.bounds();
  return surface;
}

RigidSurface RigidSurface::convex(const geometry::TriangleMesh& mesh) {
  RigidSurface surface = from_mesh(mesh);
  surface.kind_ = Kind::convex;
  const double tolerance = 1e-9 * norm(surface.bounds_.max - surface.bounds_.min);
  for (const auto& f : mesh.triangles) {
    const Vec3 n =
        cross(mesh.vertices[f[1]] - mesh.vertices[f[0]], mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    if (norm(n) == 0.0) continue;
    const Plane plane{normalized(n), dot(normalized(n), mesh.vertices[f[0]])};
    for (const Vec3& v : mesh.vertices)
      if (dot(plane.normal, v) - plane.offset > tolerance) {
        throw InputError("tool: the grain's mesh is not convex (or not outward-oriented)");
      }
    surface.planes_.push_back(plane);
  }
  return surface;
}

RigidSurface RigidSurface::sphere(const Vec3& centre, double radius) {
  if (!std::isfinite(radius) || radius <= 0.0) {
    throw InputError(fmt::format("tool.radius: must be positive, got {} m", radius));
  }
  RigidSurface surface;
  surface.kind_ = Kind::sphere;
  surface.centre_ = centre;
  surface.radius_ = radius;
  const Vec3 r{radius, radius, radius};
  surface.bounds_ = {centre - r, centre + r};
  return surface;
}

RigidSurface RigidSurface::cone(double half_angle, double height) {
  geometry::check_cone_angle(half_angle);
  if (!std::isfinite(height) || height <= 0.0) {
    throw InputError(fmt::format("tool: the cone's height must be positive, got {} m", height));
  }
  RigidSurface surface;
  surface.kind_ = Kind::cone;
  surface.cos_half_angle_ = std::cos(half_angle);
  surface.sin_half_angle_ = std::sin(half_angle);
  surface.height_ = height;
  const double top_radius = height * std::tan(half_angle);
  surface.bounds_ = {{-top_radius, -top_radius, 0.0}, {top_radius, top_radius, height}};
  return surface;
}

RigidSurface RigidSurface::from_grain(const geometry::GrainGeometry& grain, bool analytic) {
  if (!analytic) return from_mesh(grain.mesh);
  if (const geometry::Sphere* s = std::get_if<geometry::Sphere>(&grain.analytic)) return sphere(s->centre, s->radius);
  if (const geometry::Cone* c = std::get_if<geometry::Cone>(&grain.analytic)) return cone(c->half_angle, c->height);
  if (std::holds_alternative<geometry::ConvexSolid>(grain.analytic)) return convex(grain.mesh);
  return from_mesh(grain.mesh);
}

SurfaceQuery RigidSurface::cone_query(const Vec3& p) const {
  // The meridian half-plane through p: q = (r, z) with the radial unit vector e_r.
  const double r = std::hypot(p.x, p.y);
  const Vec3 e_r = r > 0.0 ? Vec3{p.x / r, p.y / r, 0.0} : Vec3{1.0, 0.0, 0.0};
  const Vec3 e_z{0.0, 0.0, 1.0};
  const double top = p.z - height_;
  double inside = 0.0;
  Vec3 n;
  // Inside: the nearer of the two planes (the solid is convex).
  if (cone_inside_distance(cos_half_angle_, sin_half_angle_, height_, p, inside, n)) return {inside, n, p - inside * n};
  // Outside: the nearer of the side segment (0, 0)-(R, H) and the top segment (0, H)-(R, H).
  const double top_radius = height_ * sin_half_angle_ / cos_half_angle_;
  const double t = std::clamp((r * top_radius + p.z * height_) / (top_radius * top_radius + height_ * height_), 0.0, 1.0);
  double cr = t * top_radius, cz = t * height_;
  const double tr = std::clamp(r, 0.0, top_radius);
  if ((r - tr) * (r - tr) + top * top < (r - cr) * (r - cr) + (p.z - cz) * (p.z - cz)) {
    cr = tr;
    cz = height_;
  }
  const double dr = r - cr, dz = p.z - cz;
  const double d = std::hypot(dr, dz);
  return {d, (dr / d) * e_r + (dz / d) * e_z, cr * e_r + cz * e_z};
}

SurfaceQuery RigidSurface::query(const Vec3& p) const {
  switch (kind_) {
    case Kind::sphere: {
      Vec3 n;
      const double d = sphere_distance(centre_, radius_, p, n);
      return {d, n, centre_ + radius_ * n};
    }
    case Kind::convex: {
      int deepest = 0;
      const double largest = convex_plane_distance(planes_.data(), static_cast<int>(planes_.size()), p, deepest);
      if (largest <= 0.0) {  // inside: the nearest face plane is the nearest surface point
        const Vec3& n = planes_[deepest].normal;
        return {largest, n, p - largest * n};
      }
      return mesh_.query(p);
    }
    case Kind::cone:
      return cone_query(p);
    case Kind::mesh:
      return mesh_.query(p);
  }
  return {};
}

bool RigidSurface::may_contact(const Vec3& p, double margin) const {
  for (int c = 0; c < 3; ++c)
    if (p[c] < bounds_.min[c] - margin || p[c] > bounds_.max[c] + margin) return false;
  if (kind_ == Kind::sphere) return norm2(p - centre_) < (radius_ + margin) * (radius_ + margin);
  return true;
}

SurfaceQuery RigidSurface::query_world(const Vec3& p_world, const Vec3& translation) const {
  SurfaceQuery q = query(p_world - translation);
  q.closest_point += translation;
  return q;
}

}  // namespace scribesph::contact
