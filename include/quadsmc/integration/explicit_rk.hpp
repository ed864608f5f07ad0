#pragma once
/// @file Fixed-step explicit Runge-Kutta integrators (docs/model.md §11, §13 item 21).
///
/// One stepping routine serves every method; each method is a small `final` tableau type whose
/// comment gives its Butcher tableau and order (Drake habit). The stages are unrolled at compile
/// time over fixed-size states (Eigen vectors, or arrays of SIMD batches): no allocation, no
/// virtual call.

#include <array>
#include <cstddef>
#include <string_view>
#include <utility>

namespace quadsmc {

enum class IntegratorKind { kEuler, kRk4, kOde3 };

std::string_view IntegratorName(IntegratorKind kind);

/// Explicit Euler, order 1.
///   0 |
///   --+--
///     | 1
struct ExplicitEulerTableau final {
  static constexpr int kStages = 1;
  static constexpr int kOrder = 1;
  static constexpr std::array<double, 1> c = {0.0};
  static constexpr std::array<std::array<double, 1>, 1> a = {{{0.0}}};
  static constexpr std::array<double, 1> b = {1.0};
};

/// Bogacki-Shampine 3(2) used at a fixed step, Simulink's ode3, order 3 (docs/model.md §11).
///     0 |
///   1/2 | 1/2
///   3/4 | 0    3/4
///   ----+----------------
///       | 2/9  1/3  4/9
/// The fourth (FSAL) stage 7/24, 1/4, 1/3, 1/8 is only for variable-step ode23 and is not used.
struct BogackiShampine3Tableau final {
  static constexpr int kStages = 3;
  static constexpr int kOrder = 3;
  static constexpr std::array<double, 3> c = {0.0, 0.5, 0.75};
  static constexpr std::array<std::array<double, 3>, 3> a = {
      {{0.0, 0.0, 0.0}, {0.5, 0.0, 0.0}, {0.0, 0.75, 0.0}}};
  static constexpr std::array<double, 3> b = {2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0};
};

/// The classical Runge-Kutta method, order 4.
///     0 |
///   1/2 | 1/2
///   1/2 | 0    1/2
///     1 | 0    0    1
///   ----+--------------------
///       | 1/6  1/3  1/3  1/6
struct ClassicalRk4Tableau final {
  static constexpr int kStages = 4;
  static constexpr int kOrder = 4;
  static constexpr std::array<double, 4> c = {0.0, 0.5, 0.5, 1.0};
  static constexpr std::array<std::array<double, 4>, 4> a = {
      {{0.0, 0.0, 0.0, 0.0}, {0.5, 0.0, 0.0, 0.0}, {0.0, 0.5, 0.0, 0.0}, {0.0, 0.0, 1.0, 0.0}}};
  static constexpr std::array<double, 4> b = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
};

/// Scratch space for one method's stages, sized at compile time.
template <class Tableau, class State>
struct RkWorkspace {
  std::array<State, Tableau::kStages> k;
  State stage;
};

namespace detail {
/// dst += factor * src, element by element: an Eigen vector's expression, or the same loop over
/// any indexable fixed-size state (a state of SIMD batches). The same operations either way.
template <class State>
[[gnu::always_inline]] inline void AddScaled(State& dst, double factor, const State& src) {
  if constexpr (requires { dst.noalias(); }) {
    dst.noalias() += factor * src;
  } else {
    for (std::size_t i = 0; i < dst.size(); ++i) dst[i] += factor * src[i];
  }
}

template <class Tableau, class State, class F, std::size_t... I>
inline void RkStepImpl(F& f, double t, double h, State& x, RkWorkspace<Tableau, State>& w,
                       std::index_sequence<I...>) {
  // Stage i: k_i = f(t + c_i h, x + h sum_{j<i} a_ij k_j).
  auto stage = [&](auto ic) {
    constexpr std::size_t i = decltype(ic)::value;
    if constexpr (i == 0) {
      f(t, x, w.k[0]);
    } else {
      w.stage = x;
      for (std::size_t j = 0; j < i; ++j) {
        if (Tableau::a[i][j] != 0.0) AddScaled(w.stage, h * Tableau::a[i][j], w.k[j]);
      }
      f(t + Tableau::c[i] * h, w.stage, w.k[i]);
    }
  };
  (stage(std::integral_constant<std::size_t, I>{}), ...);
  for (std::size_t i = 0; i < sizeof...(I); ++i) AddScaled(x, h * Tableau::b[i], w.k[i]);
}
}  // namespace detail

/// Advances x from t to t + h with the given tableau. f(t, x, xdot) writes x' into xdot.
template <class Tableau, class State, class F>
inline void ExplicitRkStep(F& f, double t, double h, State& x, RkWorkspace<Tableau, State>& w) {
  detail::RkStepImpl<Tableau>(f, t, h, x, w, std::make_index_sequence<Tableau::kStages>{});
}

/// Calls fn with a default-constructed tableau object for the runtime kind (one dispatch per
/// run, outside the step loop).
template <class Fn>
inline decltype(auto) WithTableau(IntegratorKind kind, Fn&& fn) {
  switch (kind) {
    case IntegratorKind::kEuler:
      return fn(ExplicitEulerTableau{});
    case IntegratorKind::kRk4:
      return fn(ClassicalRk4Tableau{});
    case IntegratorKind::kOde3:
      break;
  }
  return fn(BogackiShampine3Tableau{});
}

}  // namespace quadsmc
