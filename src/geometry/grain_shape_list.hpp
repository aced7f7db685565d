#pragma once
// The grain shapes, one line each: the only place that names them. The case reader's choices and
// keys of [tool], the resolved-case writer, the schema page and the geometry builder are all
// generated from this list (docs/architecture.md, "Adding a grain shape").
//
// A shape S is a type with
//   static constexpr std::string_view name;          the word of tool.shape
//   static constexpr bool analytic;                  whether it has an exact solid (else surface = "mesh")
//   static constexpr std::span<const KeySpec* const> keys;   its own keys of [tool]
//   struct Parameters;                               their values (SI), equality-comparable
//   static Parameters read(const ShapeKeyReader&);   from the case file, with its checks
//   static void write(ShapeKeyWriter&, const Parameters&);   into the resolved case
//   static GrainGeometry build(const Parameters&, const ShapePlacement&);
// The order of the list is that of the schema page and the error messages' lists.
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <variant>

#include "geometry/grain_shape.hpp"
#include "geometry/shapes/cone.hpp"
#include "geometry/shapes/indenters.hpp"
#include "geometry/shapes/sphere.hpp"
#include "geometry/shapes/stl.hpp"
#include "geometry/shapes/tetra.hpp"

namespace scribesph::geometry {

template <class... Shapes>
struct ShapeList {
  // One shape's parameters; the alternative's index is the shape's place in the list.
  using Parameters = std::variant<typename Shapes::Parameters...>;
  static constexpr std::size_t size = sizeof...(Shapes);
  static constexpr std::array<std::string_view, size> names{Shapes::name...};
  template <class... More>
  using append = ShapeList<Shapes..., More...>;

  // The place of the shape called `name` in the list.
  static constexpr std::optional<std::size_t> find(std::string_view name) {
    for (std::size_t i = 0; i < size; ++i)
      if (names[i] == name) return i;
    return std::nullopt;
  }
  // The keys of the shape at `index`.
  static constexpr std::span<const schema::KeySpec* const> keys(std::size_t index) {
    constexpr std::array<std::span<const schema::KeySpec* const>, size> all{Shapes::keys...};
    return all[index];
  }
  // The keys of every shape, in list order (a name two shapes share appears twice).
  static constexpr std::size_t key_count = (Shapes::keys.size() + ... + 0);
  static constexpr std::array<const schema::KeySpec*, key_count> all_keys() {
    std::array<const schema::KeySpec*, key_count> out{};
    std::size_t n = 0;
    for (std::size_t s = 0; s < size; ++s)
      for (const schema::KeySpec* k : keys(s)) out[n++] = k;
    return out;
  }
  // The number of shapes with keys of their own (a table each on the schema page).
  static constexpr std::size_t with_keys = ((Shapes::keys.empty() ? 0 : 1) + ... + 0);

  static Parameters read(std::size_t index, const ShapeKeyReader& keys) {
    return dispatch<Parameters>(
        index, [&]<std::size_t I, class S>() { return Parameters(std::in_place_index<I>, S::read(keys)); });
  }
  static void write(const Parameters& p, ShapeKeyWriter& out) {
    dispatch<void>(p.index(), [&]<std::size_t I, class S>() { S::write(out, std::get<I>(p)); });
  }
  static GrainGeometry build(const Parameters& p, const ShapePlacement& at) {
    return dispatch<GrainGeometry>(p.index(),
                                   [&]<std::size_t I, class S>() { return S::build(std::get<I>(p), at); });
  }
  static std::string_view name(const Parameters& p) { return names[p.index()]; }
  static bool analytic(const Parameters& p) {
    constexpr std::array<bool, size> all{Shapes::analytic...};
    return all[p.index()];
  }

 private:
  // f.template operator()<I, Shape_I>() for the shape at `index`.
  template <class R, class F>
  static R dispatch(std::size_t index, F&& f) {
    return dispatch_from<R, 0, Shapes...>(index, f);
  }
  template <class R, std::size_t I, class S, class... Rest, class F>
  static R dispatch_from(std::size_t index, F& f) {
    if (index == I) return f.template operator()<I, S>();
    if constexpr (sizeof...(Rest) > 0) {
      return dispatch_from<R, I + 1, Rest...>(index, f);
    } else {
      throw std::out_of_range("ShapeList: no shape at that index");
    }
  }
};

using GrainShapes =
    ShapeList<shapes::Tetra, shapes::Stl, shapes::Sphere, shapes::Berkovich, shapes::Vickers, shapes::Cone>;

// The values of a grain's own keys: which shape, and its parameters.
using GrainShapeParameters = GrainShapes::Parameters;

}  // namespace scribesph::geometry
