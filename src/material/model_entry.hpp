#pragma once
// What one entry of the list of material models (material/model_list.hpp) is, and the list itself
// as a type: the registry (material/registry.hpp) and the GPU backend's dispatch
// (material/point_dispatch.hpp) are generated from it at compile time, so nothing registers itself
// at static initialisation and no enum or switch names the models.
#include <cstddef>
#include <type_traits>

#include "core/hd.hpp"
#include "material/point_state.hpp"

namespace scribesph::material {

struct ModelDescription;

// The point model of an entry the GPU backend cannot run.
struct NoDevicePoint {
  struct Constants {};
};

// A point model is a type with a trivially copyable constants type and the update the GPU backend
// runs (e.g. material::ElasticPoint in material/elastic_point.hpp):
//   using Constants = ...;
//   SCRIBESPH_HD static PointUpdate update(const Constants&, PointState&, const PointIncrement&);
template <class Point>
inline constexpr bool runs_on_device = !std::is_same_v<Point, NoDevicePoint>;

// One model: its description (name, parameters, presets, create) and, if the GPU backend runs it,
// its point model.
template <ModelDescription (*Describe)(), class Point = NoDevicePoint>
struct ModelEntry {
  using point = Point;
  static ModelDescription describe() { return Describe(); }
  static_assert(std::is_trivially_copyable_v<typename Point::Constants>,
                "a point model's constants are copied to the device byte for byte");
};

// The models, in order; a list's index of an entry is what the device dispatch switches on.
// `append` makes a longer list (tests add a model of their own this way).
template <class... Entries>
struct ModelList {
  static constexpr std::size_t size = sizeof...(Entries);
  template <class... More>
  using append = ModelList<Entries..., More...>;
};

namespace detail {
template <std::size_t I, class... Entries>
struct EntryAt;
template <class First, class... Rest>
struct EntryAt<0, First, Rest...> {
  using type = First;
};
template <std::size_t I, class First, class... Rest>
struct EntryAt<I, First, Rest...> {
  using type = typename EntryAt<I - 1, Rest...>::type;
};
template <std::size_t I, class List>
struct ListEntryAt;
template <std::size_t I, class... Entries>
struct ListEntryAt<I, ModelList<Entries...>> {
  using type = typename EntryAt<I, Entries...>::type;
};
}  // namespace detail

// The I-th entry of a ModelList.
template <class List, std::size_t I>
using entry_at = typename detail::ListEntryAt<I, List>::type;

}  // namespace scribesph::material
