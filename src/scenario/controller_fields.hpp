#pragma once
/// @file The scenario keys of the controller kinds whose [[controllers]] tables are one flat
/// list of fields (not installed): the loader reads and the writer writes the same list, so a
/// key, its member and its range are declared once (docs/architecture.md).

#include <tuple>

#include "quadsmc/control/open_loop.hpp"
#include "quadsmc/control/pid_cascade.hpp"
#include "quadsmc/control/se3_controller.hpp"
#include "strict_reader.hpp"

namespace quadsmc::scenario::detail {

/// The ranges keep every flight finite (tests/cli/numeric_ranges_test.cpp) and leave orders of
/// magnitude on either side of the published gains.
struct ControllerDomains {
  static constexpr NumberDomain kGain{NumberDomain::kClosed, 0.0, 1e4};
  static constexpr NumberDomain kPositiveGain{NumberDomain::kLeftOpen, 0.0, 1e4};
  static constexpr NumberDomain kLimit{NumberDomain::kLeftOpen, 0.0, 1e4};
  static constexpr NumberDomain kFraction{NumberDomain::kRightOpen, 0.0, 1.0};
};

/// PX4's gains are O(1) to O(10), its limits O(1) to O(100) in SI units (docs/baselines.md §1).
inline auto FieldsOf(const PidConfig*) {
  using K = PidConfig;
  using D = ControllerDomains;
  return std::tuple{
      Field{"position_gain", &K::position_gain, D::kPositiveGain},
      Field{"velocity_p", &K::velocity_p, D::kPositiveGain},
      Field{"velocity_i", &K::velocity_i, D::kGain},
      Field{"velocity_d", &K::velocity_d, D::kGain},
      Field{"velocity_integral_limit", &K::velocity_integral_limit, D::kLimit},
      Field{"max_horizontal_speed", &K::max_horizontal_speed, D::kLimit},
      Field{"max_climb_rate", &K::max_climb_rate, D::kLimit},
      Field{"max_descent_rate", &K::max_descent_rate, D::kLimit},
      Field{"tilt_limit_deg", &K::tilt_limit_deg, NumberDomain{NumberDomain::kOpen, 0.0, 90.0}},
      Field{"thrust_to_weight", &K::thrust_to_weight, NumberDomain{NumberDomain::kOpen, 1.0, 1e3}},
      Field{"min_thrust_fraction", &K::min_thrust_fraction, D::kFraction},
      Field{"horizontal_thrust_margin", &K::horizontal_thrust_margin, D::kFraction},
      Field{"attitude_gain", &K::attitude_gain, D::kPositiveGain},
      Field{"yaw_weight", &K::yaw_weight, NumberDomain{NumberDomain::kLeftOpen, 0.0, 1.0}},
      Field{"rate_limit_deg_s", &K::rate_limit_deg_s,
            NumberDomain{NumberDomain::kLeftOpen, 0.0, 1e5}},
      Field{"rate_p", &K::rate_p, D::kGain},
      Field{"rate_i", &K::rate_i, D::kGain},
      Field{"rate_d", &K::rate_d, D::kGain},
      Field{"rate_integral_limit", &K::rate_integral_limit, D::kLimit},
      Field{"torque_authority", &K::torque_authority,
            NumberDomain{NumberDomain::kLeftOpen, 0.0, 1e6}}};
}

/// RotorPy's gains are O(10) to O(1000), per unit mass and inertia (docs/baselines.md §2).
inline auto FieldsOf(const Se3Config*) {
  using K = Se3Config;
  constexpr NumberDomain kSe3Gain{NumberDomain::kLeftOpen, 0.0, 1e6};
  return std::tuple{Field{"position_gain", &K::position_gain, kSe3Gain},
                    Field{"velocity_gain", &K::velocity_gain, kSe3Gain},
                    Field{"attitude_gain", &K::attitude_gain, kSe3Gain},
                    Field{"rate_gain", &K::rate_gain, kSe3Gain}};
}

/// Up to ten times the weight: far beyond any vehicle's thrust-to-weight ratio.
inline auto FieldsOf(const OpenLoopConfig*) {
  return std::tuple{Field{"thrust_to_weight", &OpenLoopConfig::thrust_to_weight,
                          NumberDomain{NumberDomain::kClosed, 0.0, 10.0}}};
}

/// A configuration whose keys are one FieldsOf list.
template <class K>
concept FlatControllerConfig = requires(const K* k) {
  FieldsOf(k);
};

}  // namespace quadsmc::scenario::detail
