#pragma once
// The diamond grain's shape in its own frame (the tool frame), as a triangle mesh and, where one
// exists, as an analytic shape.
//
// tetra: A = origin, B = A - |AB| x, C = A + L_C ac, D = A + L_D ad (SPEC section 1, the paper's
//   Fig. 1(e)). The paper gives ac and ad to three digits, so they are normalised here (|ac| of the
//   20 m/s grain is 0.9996). The edge lengths are not given; L_C and L_D put C and D at
//   `edge_height` above A (default 1.5 depth_of_cut + 5 um), so the grain stands clear above the
//   surface. A is the reference point and must be the lowest vertex (B is level with it).
// sphere: centre at the origin, radius R; reference point (0, 0, -R), the lowest point.
// stl: the file's vertices times `scale`, rotated about x, then y, then z (fixed axes, degrees);
//   reference point the lowest vertex (ties: the mean of the lowest vertices).
#include <optional>
#include <string>
#include <string_view>

#include "core/vec3.hpp"
#include "geometry/stl.hpp"
#include "setup/case.hpp"

namespace scribesph::geometry {

struct TetraGrain {
  Vec3 a, b, c, d;
};

struct TetraEdges {
  double ab_length = 0.0;  // m
  Vec3 ac, ad;             // directions of the cutting edges (normalised by make_tetra)
};

// The preset edges of the SPEC's table: "paper_20ms", "paper_40ms" (vectors as printed, not yet
// normalised). Throws InputError naming tool.preset for another name.
TetraEdges tetra_preset(std::string_view name);

// The height of C and D above A when tool.edge_height is not set.
double default_edge_height(double depth_of_cut);

// A, B, C, D from the edges. Throws InputError naming tool.ab_length, tool.ac, tool.ad or
// tool.edge_height when a length is not positive, a direction is zero or not finite, an edge does
// not rise (its z component must be positive to reach edge_height), or the points are coplanar.
TetraGrain make_tetra(const TetraEdges& edges, double edge_height);

// The four faces, outward (counter-clockwise seen from outside). Vertices in order A, B, C, D.
TriangleMesh tetra_mesh(const TetraGrain& grain);

// A sphere of `radius` about `centre`, by `subdivisions` times splitting an icosahedron (20 * 4^n
// faces), vertices on the sphere. The chord error (deepest point of a face below the sphere) is
// at most radius * (1 - cos(theta/2)) with theta the longest edge's angle; see icosphere_chord_error.
TriangleMesh icosphere(double radius, int subdivisions, const Vec3& centre = {});
double icosphere_chord_error(const TriangleMesh& sphere, double radius, const Vec3& centre = {});

// Scales, then rotates about x, then y, then z (degrees), in place.
void scale_and_rotate(TriangleMesh& mesh, double scale, const Vec3& rotation_deg);

// The lowest point of a mesh: the lowest vertex, or the mean of the vertices within 1e-9 of the
// mesh size of the lowest.
Vec3 lowest_point(const TriangleMesh& mesh);

struct Sphere {
  Vec3 centre;
  double radius = 0.0;
};

// The grain of a [tool] section.
struct ToolGeometry {
  setup::ToolShape shape = setup::ToolShape::tetra;
  TriangleMesh mesh;                // every shape (the sphere's for drawing and mesh contact)
  std::optional<TetraGrain> tetra;  // shape tetra
  std::optional<Sphere> sphere;     // shape sphere
  Vec3 reference_point;             // tool frame: tetra A, sphere and stl the lowest point
};

// Builds the grain from its settings: tetra from the preset or ab_length/ac/ad (edge_height or the
// default from the depth of cut, or from -start.z when start is given); sphere from radius (icosphere
// of `sphere_subdivisions`); stl from the file (load_stl_solid, then scale and rotation).
ToolGeometry make_tool_geometry(const setup::ToolSettings& settings, int sphere_subdivisions = 4);

// The reference point of the shape (what tool.start places): see ToolGeometry.
Vec3 reference_point(const ToolGeometry& tool);

}  // namespace scribesph::geometry
