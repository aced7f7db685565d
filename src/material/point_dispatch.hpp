#pragma once
// The GPU backend's material dispatch, generated from a list of models (material/model_list.hpp):
// PointConstants<List> holds the list index of a model and its point model's constants (a union of
// the list's constants types), and point_update calls that entry's SCRIBESPH_HD update through a
// fold over the list, so there is no enum or switch to edit when a model is added. No virtual call
// and no std::variant: nvcc compiles it as device code.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/hd.hpp"
#include "material/model.hpp"
#include "material/model_description.hpp"
#include "material/model_entry.hpp"
#include "material/point_state.hpp"

namespace scribesph::material {
namespace detail {

// A union of the constants types, position k holding the k-th; built with the index of its member
// (by default the first's, as PointConstants' default index 0).
template <class... Constants>
union ConstantsUnion {};  // the end of the list: no member
template <class First, class... Rest>
union ConstantsUnion<First, Rest...> {
  First first;
  ConstantsUnion<Rest...> rest;

  constexpr ConstantsUnion() : first() {}
  constexpr ConstantsUnion(std::in_place_index_t<0>, const First& c) : first(c) {}
  template <std::size_t I, class C>
  constexpr ConstantsUnion(std::in_place_index_t<I>, const C& c) : rest(std::in_place_index<I - 1>, c) {}
};

template <std::size_t I, class U>
SCRIBESPH_HD constexpr const auto& member(const U& u) {
  if constexpr (I == 0) {
    return u.first;
  } else {
    return member<I - 1>(u.rest);
  }
}

template <class List>
struct ConstantsOf;
template <class... Entries>
struct ConstantsOf<ModelList<Entries...>> {
  using type = ConstantsUnion<typename Entries::point::Constants...>;
};

}  // namespace detail

// Which entry of List a model is, and its constants: trivially copyable, so the device gets it byte
// for byte.
template <class List>
struct PointConstants {
  std::size_t index = 0;
  typename detail::ConstantsOf<List>::type constants;

  PointConstants() = default;
  template <std::size_t I>
  PointConstants(std::in_place_index_t<I> entry, const typename entry_at<List, I>::point::Constants& c)
      : index(I), constants(entry, c) {}
};

namespace detail {

template <class List, std::size_t I>
SCRIBESPH_HD inline bool update_if_entry(const PointConstants<List>& c, PointState& state,
                                         const PointIncrement& inc, PointUpdate& out) {
  using Point = typename entry_at<List, I>::point;
  if constexpr (runs_on_device<Point>) {
    if (c.index != I) return false;
    out = Point::update(member<I>(c.constants), state, inc);
    return true;
  } else {
    return false;
  }
}

template <class List, std::size_t... I>
SCRIBESPH_HD inline PointUpdate point_update(const PointConstants<List>& c, PointState& state,
                                             const PointIncrement& inc, std::index_sequence<I...>) {
  PointUpdate out;
  (update_if_entry<List, I>(c, state, inc, out) || ...);
  return out;
}

template <class List, std::size_t I>
std::optional<PointConstants<List>> point_constants_from(const DevicePoint& p) {
  if constexpr (I == List::size) {
    return std::nullopt;  // a point model the list does not have
  } else {
    using Point = typename entry_at<List, I>::point;
    if constexpr (runs_on_device<Point>) {
      if (const auto* c = p.template constants_if<Point>())
        return PointConstants<List>(std::in_place_index<I>, *c);
    }
    return point_constants_from<List, I + 1>(p);
  }
}

template <class List, std::size_t I = 0>
void add_device_model_names(std::vector<std::string>& names) {
  if constexpr (I < List::size) {
    if constexpr (runs_on_device<typename entry_at<List, I>::point>)
      names.push_back(entry_at<List, I>::describe().name);
    add_device_model_names<List, I + 1>(names);
  }
}

}  // namespace detail

// The update of the entry c.index: the point update of that model, on the host or the device.
template <class List>
SCRIBESPH_HD inline PointUpdate point_update(const PointConstants<List>& c, PointState& state,
                                             const PointIncrement& inc) {
  return detail::point_update(c, state, inc, std::make_index_sequence<List::size>{});
}

// The constants of `model` for the dispatch over List; none when the model has no point model
// (Model::device_point) or List has no entry with it (the GPU backend cannot run it).
template <class List>
std::optional<PointConstants<List>> point_constants(const Model& model) {
  const std::optional<DevicePoint> p = model.device_point();
  if (!p) return std::nullopt;
  return detail::point_constants_from<List, 0>(*p);
}

// The names of List's models that the GPU backend runs, in list order (for the refusal's message).
template <class List>
std::vector<std::string> device_model_names() {
  std::vector<std::string> names;
  detail::add_device_model_names<List>(names);
  return names;
}

}  // namespace scribesph::material
