#pragma once
// Signed distance from a point to the rigid grain's surface, and the outward normal there.
//
// The grain only translates, so every query is in the grain frame: p_grain = p_world - translation.
// Three kinds of surface:
//   mesh   - any closed, outward-oriented triangle mesh (an STL grain). Closest point over the
//            triangles through a bounding-volume hierarchy; the sign from the pseudo-normal of the
//            closest feature: the face normal inside a face, the sum of the two face normals on an
//            edge, the angle-weighted sum of the face normals at a vertex. That these pseudo-normals
//            give the right inside/outside sign everywhere is the result of J. A. Baerentzen and
//            H. Aanaes, "Signed distance computation using the angle weighted pseudonormal", IEEE TVCG
//            11(3), 2005. The code here is our own.
//   convex - a convex mesh (the tetra, Berkovich and Vickers grains). Inside, the exact signed distance is the largest of the
//            face-plane distances (negative) and the normal that face's; outside, the mesh closest
//            point as above (positive). Exact everywhere, and cheaper than the general mesh inside.
//   sphere - analytic: |p - c| - R, normal (p - c)/|p - c|.
//   cone   - analytic: a cone of half-angle alpha, apex at the origin, axis +z, flat top at height H.
//            A solid of revolution, so the distance is that in the meridian half-plane (r, z),
//            r = |(x, y)|, to the triangle (0, 0), (H tan(alpha), H), (0, H). Inside, the larger of
//            the distances to the side line, r cos(alpha) - z sin(alpha), and to the top, z - H (it is
//            convex); outside, the distance to the nearer of the side and top segments.
// `normal` is the outward unit normal of the surface at the closest point, the gradient of the signed
// distance: for a point inside (signed_distance < 0) it points from p towards the closest point and
// out, the direction a penetrating particle must be pushed.
#include <cstdint>
#include <vector>

#include "contact/surface_functions.hpp"
#include "core/vec3.hpp"
#include "geometry/stl.hpp"
#include "geometry/grain_shapes.hpp"

namespace scribesph::contact {

struct SurfaceQuery {
  double signed_distance = 0.0;  // m, negative inside the grain
  Vec3 normal;                   // outward unit normal
  Vec3 closest_point;            // on the surface, grain frame
};

// Closest point and pseudo-normal sign on a closed triangle mesh (the `mesh` kind above).
class MeshDistance {
 public:
  MeshDistance() = default;
  // The mesh must be closed and outward-oriented (geometry::check_closed, orient_outward).
  explicit MeshDistance(const geometry::TriangleMesh& mesh);
  SurfaceQuery query(const Vec3& p) const;
  const geometry::Box& bounds() const { return bounds_; }

 private:
  struct Node {
    geometry::Box box;
    std::uint32_t first = 0;  // leaf: first triangle; inner: the left child
    std::uint32_t count = 0;  // leaf: number of triangles; inner: 0
    std::uint32_t right = 0;  // inner: the right child
  };
  std::uint32_t build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3>& centroids);

  std::vector<Vec3> vertices_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;  // in BVH order
  std::vector<Vec3> face_normals_;                       // per triangle
  std::vector<Vec3> edge_normals_;                       // per triangle, edges (0,1), (1,2), (2,0)
  std::vector<Vec3> vertex_normals_;                     // angle-weighted, per vertex
  std::vector<Node> nodes_;
  geometry::Box bounds_{};
  double length_scale_ = 1.0;  // bounding-box diagonal
};

class RigidSurface {
 public:
  enum class Kind { mesh, convex, sphere, cone };

  static RigidSurface from_mesh(const geometry::TriangleMesh& mesh);
  // Throws InputError when the mesh is not convex (a vertex outside a face plane).
  static RigidSurface convex(const geometry::TriangleMesh& mesh);
  static RigidSurface sphere(const Vec3& centre, double radius);
  // Apex at the origin, axis +z; throws InputError unless 0 < half_angle < 90 deg and height > 0.
  static RigidSurface cone(double half_angle, double height);
  // The grain's surface: analytic where the shape has one (tetra, berkovich, vickers -> convex,
  // sphere -> sphere, cone -> cone), the mesh otherwise or when `analytic` is false.
  static RigidSurface from_grain(const geometry::GrainGeometry& grain, bool analytic = true);

  Kind kind() const { return kind_; }
  // Exact signed distance and outward normal at p (grain frame). Thread-safe.
  SurfaceQuery query(const Vec3& p) const;
  // Cheap rejection: false when p is certainly more than `margin` outside the surface.
  bool may_contact(const Vec3& p, double margin) const;
  // The same in world coordinates for a grain translated by `translation` (the normal is the same
  // in both frames; the closest point is returned in world coordinates).
  SurfaceQuery query_world(const Vec3& p_world, const Vec3& translation) const;
  const geometry::Box& bounds() const { return bounds_; }
  // The analytic parameters (contact/surface_functions.hpp), for the CUDA backend: the convex
  // kind's face planes, the sphere's centre and radius, the cone's half-angle cosine and sine and
  // its height.
  const std::vector<SurfacePlane>& planes() const { return planes_; }
  const Vec3& centre() const { return centre_; }
  double radius() const { return radius_; }
  double cone_cos() const { return cos_half_angle_; }
  double cone_sin() const { return sin_half_angle_; }
  double cone_height() const { return height_; }

 private:
  using Plane = SurfacePlane;
  Kind kind_ = Kind::mesh;
  MeshDistance mesh_;
  std::vector<Plane> planes_;  // convex
  Vec3 centre_;                // sphere
  double radius_ = 0.0;
  double cos_half_angle_ = 0.0, sin_half_angle_ = 0.0, height_ = 0.0;  // cone
  SurfaceQuery cone_query(const Vec3& p) const;
  geometry::Box bounds_{};
};

}  // namespace scribesph::contact
