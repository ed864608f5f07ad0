#pragma once
/// @file The scenario keys of the realism sections, [rotors], [aero], [sensors] and [wind] (not
/// installed): the loader reads and the writer writes the same lists, so a key, its member and
/// its range are declared once (docs/realism.md, docs/scenarios.md).
///
/// A few members have an "unset" value that TOML cannot spell as a finite number (no speed
/// limit: inf; a Dryden parameter taken from the low-altitude rules: nan): the key is then
/// absent from the effective scenario and the member keeps that default when read back.

#include <tuple>

#include "quadsmc/environment/wind.hpp"
#include "quadsmc/model/rotor_config.hpp"
#include "quadsmc/sensors/sensor_model.hpp"
#include "strict_reader.hpp"

namespace quadsmc::scenario::detail {

/// Rotor speeds up to 1e6 rad/s and lags up to 10 s: beyond any real motor either way.
inline auto FieldsOf(const RotorConfig*) {
  using R = RotorConfig;
  constexpr NumberDomain kSpeed{NumberDomain::kClosed, 0.0, 1e6};
  return std::tuple{Field{"dynamics", &R::dynamics},
                    Field{"time_constant", &R::time_constant,
                          NumberDomain{NumberDomain::kLeftOpen, 0.0, 10.0}},
                    Field{"speed_min", &R::speed_min, kSpeed},
                    Field{"speed_max", &R::speed_max, NumberDomain{NumberDomain::kLeftOpen, 0.0, 1e6}},
                    Field{"gyroscopic", &R::gyroscopic}};
}

/// Drag coefficients of a small multirotor are O(1e-6) to O(1) in these units.
inline auto FieldsOf(const AeroConfig*) {
  using A = AeroConfig;
  constexpr NumberDomain kDrag{NumberDomain::kClosed, 0.0, 1e3};
  constexpr NumberDomain kRotorDrag{NumberDomain::kClosed, 0.0, 1.0};
  return std::tuple{Field{"body_drag", &A::body_drag, kDrag},
                    Field{"rotor_drag_xy", &A::rotor_drag_xy, kRotorDrag},
                    Field{"rotor_drag_z", &A::rotor_drag_z, kRotorDrag}};
}

/// Noise far beyond any sensor still flies finite; the delay is at most kMaxSensorDelay samples.
inline auto FieldsOf(const SensorConfig*) {
  using S = SensorConfig;
  return std::tuple{
      Field{"position_noise", &S::position_noise, NumberDomain{NumberDomain::kClosed, 0.0, 100.0}},
      Field{"velocity_noise", &S::velocity_noise, NumberDomain{NumberDomain::kClosed, 0.0, 100.0}},
      Field{"attitude_noise", &S::attitude_noise, NumberDomain{NumberDomain::kClosed, 0.0, 1.0}},
      Field{"rate_noise", &S::rate_noise, NumberDomain{NumberDomain::kClosed, 0.0, 100.0}},
      Field{"gyro_bias_walk", &S::gyro_bias_walk, NumberDomain{NumberDomain::kClosed, 0.0, 10.0}},
      Field{"delay", &S::delay,
            NumberDomain{NumberDomain::kClosed, 0.0, static_cast<double>(kMaxSensorDelay)}},
      Field{"seed", &S::seed}};
}

/// Winds up to 100 m/s (a hurricane) and scale lengths up to 100 km.
inline auto FieldsOf(const WindConfig*) {
  using W = WindConfig;
  return std::tuple{
      Field{"model", &W::model},
      Field{"mean", &W::mean, NumberDomain{NumberDomain::kClosed, -100.0, 100.0}},
      Field{"altitude", &W::altitude,
            NumberDomain{NumberDomain::kClosed, kWindMinAltitude, kWindMaxAltitude}},
      Field{"wind_at_6m", &W::wind_at_6m, NumberDomain{NumberDomain::kClosed, 0.0, 100.0}},
      Field{"sigma", &W::sigma, NumberDomain{NumberDomain::kClosed, 0.0, 100.0}},
      Field{"length_scale", &W::length_scale, NumberDomain{NumberDomain::kLeftOpen, 0.0, 1e5}},
      Field{"airspeed", &W::airspeed, NumberDomain{NumberDomain::kLeftOpen, 0.0, 100.0}},
      Field{"seed", &W::seed}};
}

}  // namespace quadsmc::scenario::detail
