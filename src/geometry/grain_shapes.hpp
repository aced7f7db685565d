#pragma once
// The meshes and solids the grain shapes (geometry/shapes/, one file each) are built from, in the
// grain frame, and the grain's geometry from its settings:
//
// tetra: A = origin, B = A - |AB| x, C = A + L_C ac, D = A + L_D ad (SPEC section 1, the paper's
//   Fig. 1(e)). The paper gives ac and ad to three digits, so they are normalised here (|ac| of the
//   20 m/s grain is 0.9996). The edge lengths are not given; L_C and L_D put C and D at
//   `edge_height` above A (default 1.5 depth_of_cut + 5 um), so the grain stands clear above the
//   surface. A is the reference point and must be the lowest vertex (B is level with it).
// sphere: centre at the origin, radius R; reference point (0, 0, -R), the lowest point.
// stl: the file's vertices times `scale`, rotated about x, then y, then z (fixed axes, degrees);
//   reference point the lowest vertex (ties: the mean of the lowest vertices).
// berkovich, vickers: the standard indenters, regular pyramids with the apex at the origin (the
//   reference point, the lowest point), the axis along +z and a flat top at `height` above the apex
//   (default_edge_height of the depth, as the tetra's C and D). Each side face makes the angle psi
//   with the axis, so the cross-section at height h is a regular polygon of inradius h tan(psi):
//   Berkovich, 3 faces, psi = 65.27 deg, area 3 sqrt(3) tan^2(psi) h^2 = 24.49 h^2; Vickers, 4 faces,
//   psi = 68 deg (136 deg between opposite faces), area 4 tan^2(psi) h^2 = 24.50 h^2. One face of
//   each faces +x (Berkovich: the edge opposite it trails along -x; Vickers: faces normal to x, y).
// cone: apex at the origin (reference point), axis +z, half-angle `cone_angle`, flat top at `height`;
//   area pi tan^2(alpha) h^2. Meshed with kConeSegments sides (a vertex on +x), analytic in contact.
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include "core/vec3.hpp"
#include "geometry/grain_shape.hpp"
#include "geometry/settings.hpp"
#include "geometry/stl.hpp"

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

// A regular pyramid, apex at the origin, axis +z, flat top at `height` (the cone: grain_shape.hpp).
struct Pyramid {
  int faces = 3;                 // side faces
  double face_axis_angle = 0.0;  // rad, between each side face and the axis
  double height = 0.0;           // m
};

// Published indenter angles (rad). Berkovich 65.27 deg and Vickers 68 deg: A. C. Fischer-Cripps,
// Nanoindentation, 3rd ed., Springer 2011, Table 1.1 (the Berkovich angle gives the same area per
// depth^2 as the Vickers, 24.5 h^2 as used by Oliver & Pharr, J. Mater. Res. 7, 1992).
inline constexpr double kBerkovichFaceAngle = 65.27 * std::numbers::pi / 180.0;
inline constexpr double kVickersFaceAngle = 68.0 * std::numbers::pi / 180.0;
inline constexpr int kConeSegments = 128;

// The pyramid's mesh: n side faces and a triangulated top, outward.
TriangleMesh pyramid_mesh(const Pyramid& pyramid);
// InputError naming tool.cone_angle unless 0 < half_angle < pi/2 (the mesh's and the analytic
// surface's check).
void check_cone_angle(double half_angle);
// The cone's mesh: kConeSegments sides with vertices on the circle (one on +x) and a top fan.
TriangleMesh cone_mesh(const Cone& cone);

// The area of a closed, outward mesh's cross-section by the plane z = `z` (any closed mesh, convex
// or not: the boundary of the section is the triangles' cuts, each oriented by its face's normal).
double section_area(const TriangleMesh& mesh, double z);

// An indenter's height above its apex where it is not given: clear of the deepest point it reaches,
// default_edge_height of the larger of depth_of_cut and the depth of `start` (the tetra's clearance).
double indenter_height(const ShapePlacement& at);

// Builds the grain from its settings through its shape (geometry/grain_shape_list.hpp and
// geometry/shapes/): tetra from the preset or ab_length/ac/ad (edge_height or the default from the
// depth of cut, or from -start.z when start is given); sphere from radius (icosphere of
// `sphere_subdivisions`); stl from the file (load_stl_solid, then scale and rotation); berkovich,
// vickers and cone with the height indenter_height.
GrainGeometry make_grain_geometry(const GrainShapeSettings& settings, int sphere_subdivisions = 4);

// The reference point of the shape (what tool.start places): see GrainGeometry.
Vec3 reference_point(const GrainGeometry& grain);

// The projected (cross-section) area of the grain at `depth` above its lowest point: the contact
// area of an indentation to that depth with no pile-up or sink-in. Analytic for the sphere
// (pi (2 R h - h^2)) and the cone (pi tan^2(alpha) h^2), the mesh's section otherwise.
double projected_area(const GrainGeometry& grain, double depth);

}  // namespace scribesph::geometry
