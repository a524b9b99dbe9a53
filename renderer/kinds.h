// THE list of the renderer's compiled kinds, and the one dispatch over it. Everything the
// renderer does per kind (intersection, surface normals, bounds, the shadow rule, compiling a
// scene shape) lives in that kind's file under renderer/kinds/; the plan's arrays (one store
// per kind), PrimKind values, the BVH's item order and every per-kind decision in trace.cpp,
// shading.cpp and render_plan.cpp derive from this list. A scene shape with no compile
// overload in some kind file fails to compile (render_plan.cpp visits every Shape).
#pragma once

#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

#include "renderer/kinds/box.h"
#include "renderer/kinds/cone.h"
#include "renderer/kinds/cylinder.h"
#include "renderer/kinds/disc.h"
#include "renderer/kinds/plane.h"
#include "renderer/kinds/sphere.h"
#include "renderer/kinds/triangle.h"

namespace phong {

template <class... Ps>
struct KindList {
  static constexpr std::size_t size = sizeof...(Ps);
  using Stores = std::tuple<KindStore<Ps>...>;
  template <std::size_t I>
  using At = std::tuple_element_t<I, std::tuple<Ps...>>;

  template <class P>
  static constexpr std::size_t index_of() {
    std::size_t i = 0;
    const bool found = ((std::is_same_v<P, Ps> ? true : (++i, false)) || ...);
    return found ? i : size;
  }
  // f(std::type_identity<P>{}) for every kind, in list order.
  template <class F>
  static constexpr void for_each(F&& f) {
    (f(std::type_identity<Ps>{}), ...);
  }
  static constexpr std::array<ShadowRule, size> shadow_rules{Ps::kShadowRule...};
  static constexpr std::size_t bounded_count = (std::size_t{Ps::kBounded} + ...);
};

// The order is the BVH's item order (the bounded kinds, in this order, each in its array's
// order), which fixes the tree and so every image: new kinds go at the end.
using Kinds = KindList<SpherePrim, EllipsoidPrim, BoxPrim, OrientedBoxPrim, TrianglePrim, PlanePrim, CylinderPrim,
                       ConePrim, DiscPrim>;
using KindStores = Kinds::Stores;

template <class P>
inline constexpr PrimKind kind_of = [] {
  static_assert(Kinds::index_of<P>() < Kinds::size, "not a kind of the list");
  return static_cast<PrimKind>(Kinds::index_of<P>());
}();

inline constexpr std::size_t index_of(PrimKind k) { return static_cast<std::size_t>(k); }

inline ShadowRule shadow_rule(PrimKind k) { return Kinds::shadow_rules[index_of(k)]; }

namespace detail {

inline constexpr std::size_t kMaxKinds = 16;  // the cases of visit_kind's switch
static_assert(Kinds::size <= kMaxKinds, "add cases to visit_kind");

template <std::size_t I, class R, class F>
[[gnu::always_inline]] inline R visit_case(F& f) {
  if constexpr (I < Kinds::size) {
    return f(std::type_identity<Kinds::At<I>>{});
  } else {
    __builtin_unreachable();
  }
}

}  // namespace detail

// f(std::type_identity<P>{}) for the kind P that k names. One switch over the list's indices, so
// the compiler makes it a jump table with each kind's routine inlined in its case, as a
// hand-written switch would be (forced inline: GCC otherwise calls out for the bigger visitors,
// the traversal's among them); cases past the list are unreachable.
template <class F>
[[gnu::always_inline]] inline decltype(auto) visit_kind(PrimKind k, F&& f) {
  using R = decltype(f(std::type_identity<Kinds::At<0>>{}));
  using detail::visit_case;
  switch (index_of(k)) {
    case 0: return visit_case<0, R>(f);
    case 1: return visit_case<1, R>(f);
    case 2: return visit_case<2, R>(f);
    case 3: return visit_case<3, R>(f);
    case 4: return visit_case<4, R>(f);
    case 5: return visit_case<5, R>(f);
    case 6: return visit_case<6, R>(f);
    case 7: return visit_case<7, R>(f);
    case 8: return visit_case<8, R>(f);
    case 9: return visit_case<9, R>(f);
    case 10: return visit_case<10, R>(f);
    case 11: return visit_case<11, R>(f);
    case 12: return visit_case<12, R>(f);
    case 13: return visit_case<13, R>(f);
    case 14: return visit_case<14, R>(f);
    case 15: return visit_case<15, R>(f);
    default: __builtin_unreachable();
  }
}

// The bounded kinds in list order: the BVH's items are theirs, kind after kind.
inline constexpr auto kBoundedKinds = [] {
  std::array<PrimKind, Kinds::bounded_count> kinds{};
  std::size_t n = 0;
  Kinds::for_each([&]<class P>(std::type_identity<P>) {
    if constexpr (P::kBounded) kinds[n++] = kind_of<P>;
  });
  return kinds;
}();

}  // namespace phong
