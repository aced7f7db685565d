#include "geometry/shapes/tetra.hpp"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "geometry/grain_shapes.hpp"

namespace scribesph::geometry::shapes {

Tetra::Parameters Tetra::read(const ShapeKeyReader& t) {
  namespace key = tetra_keys;
  Parameters p;
  if (auto preset = t.text(key::preset)) {
    p.preset = *preset;
    if (!p.preset.empty() &&
        std::find(key::presets.begin(), key::presets.end(), p.preset) == key::presets.end()) {
      t.fail_choice(key::preset, p.preset);
    }
  }
  p.ab_length = t.quantity(key::ab_length);
  for (auto [k, field] : {std::pair{&key::ac, &p.ac}, std::pair{&key::ad, &p.ad}}) {
    if (auto v = t.vec3(*k)) {
      if (norm2(*v) == 0.0) t.fail(*k, "the edge direction is zero");
      if (!(v->z > 0.0)) {
        t.fail(*k, fmt::format("the edge {} must rise from A (z component > 0), got {}", k->name,
                               t.vector_text(*v, schema::Dimension::dimensionless)));
      }
      *field = t.unit_vector(*v);
    }
  }
  if (p.ac && p.ad && norm(cross(*p.ac, *p.ad)) < 1e-6) {
    t.fail(key::ad, "the edges AC and AD are parallel; the grain would have no cutting face");
  }
  if (p.preset.empty()) {
    for (const schema::KeySpec* k : {&key::ab_length, &key::ac, &key::ad}) {
      if (!t.has(*k)) {
        t.fail(*k,
               "missing; a tetra grain needs preset = \"paper_20ms\" or \"paper_40ms\", or ab_length, ac and "
               "ad");
      }
    }
  }
  p.edge_height = t.quantity(key::edge_height);
  return p;
}

void Tetra::write(ShapeKeyWriter& out, const Parameters& p) {
  namespace key = tetra_keys;
  if (!p.preset.empty()) out.text(key::preset, p.preset);
  if (p.ab_length) out.number(key::ab_length, *p.ab_length);
  if (p.ac) out.vec(key::ac, *p.ac);
  if (p.ad) out.vec(key::ad, *p.ad);
  if (p.edge_height) out.number(key::edge_height, *p.edge_height);
}

GrainGeometry Tetra::build(const Parameters& p, const ShapePlacement& at) {
  TetraEdges edges;
  if (!p.preset.empty()) {
    edges = tetra_preset(p.preset);
  } else {
    if (!p.ab_length || !p.ac || !p.ad)
      throw InputError("tool: a tetra needs a preset or all of ab_length, ac and ad");
    edges = {*p.ab_length, *p.ac, *p.ad};
  }
  // Without start, A is at depth_of_cut below z = 0; with start, at -start.z.
  const double depth = at.start ? std::max(0.0, -at.start->z) : at.depth_of_cut;
  const TetraGrain tetra = make_tetra(edges, p.edge_height.value_or(default_edge_height(depth)));
  return {name, tetra_mesh(tetra), ConvexSolid{}, tetra.a};
}

}  // namespace scribesph::geometry::shapes
