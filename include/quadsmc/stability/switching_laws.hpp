#pragma once
/// @file What the first-order switching laws guarantee per channel (docs/baselines.md §3-4):
/// CSMC's and the boundary layer's reaching condition K > D and the layer's ultimate bound
/// Phi / c; NTSMC's reaching condition and its finite time on the surface.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "quadsmc/common/types.hpp"
#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/stability/robustness.hpp"

namespace quadsmc::stability {

/// Whether a law is one of the first-order switching laws (CSMC, boundary layer, NTSMC).
bool IsSwitchingLaw(ReachingLaw law);

/// One channel's guarantees, from the gains and the disturbance bound alone.
struct SwitchingChannelReport {
  Axis axis = kX;
  double gain = 0.0;               ///< K_i
  double disturbance_bound = 0.0;  ///< D_i = sup |d_i| in the channel's acceleration units
  /// K_i > D_i: outside the boundary layer (or anywhere, for CSMC) s s' <= -(K - D) |s|, and
  /// for NTSMC the same with the factor (p/q) |e'|^{p/q - 1} / beta >= 0.
  bool reaching_condition = false;
  /// CSMC and the boundary layer, when the condition holds: the time to reach |s| <= Phi (0 for
  /// CSMC) from s0, (|s0| - Phi) / (K - D) [s].
  std::optional<double> reaching_time_bound;
  /// Boundary layer: |e| <= Phi / c once |s| <= Phi (the bound is approached exponentially
  /// at rate c, docs/baselines.md §3).
  std::optional<double> ultimate_bound;
  /// NTSMC: the time on the surface from |e_r| = 1, p / (beta^{q/p} (p - q)) [s]; from any
  /// e_r it is this times |e_r|^{1 - q/p}.
  std::optional<double> sliding_time_per_unit_error;
};

/// NTSMC's time on the surface from the error e_r at which s first reaches 0 (Feng, Yu and Man
/// 2002): on s = 0, e' = -beta^{q/p} sig(e)^{q/p}, which reaches e = 0 in exactly
/// p |e_r|^{1 - q/p} / (beta^{q/p} (p - q)).
double TerminalSlidingTime(double e_r, double beta, int p, int q);

/// The report of every channel of one controller with a switching law. `s0` are the initial
/// sliding values; `bounds` the disturbance bounds of the scenario (DisturbanceDerivativeBound).
std::vector<SwitchingChannelReport> AnalyzeSwitchingLaw(
    const ControllerConfig& controller, const std::array<double, kNumAxes>& s0,
    const std::array<ChannelDerivativeBound, kNumAxes>& bounds);

/// One line per channel for the text report.
std::string DescribeSwitchingChannel(const SwitchingChannelReport& r, ReachingLaw law);

}  // namespace quadsmc::stability
