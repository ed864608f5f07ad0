#pragma once
/// @file Per-channel stability analysis of a scenario's super-twisting-type controllers
/// (docs/model.md §8, §13 item 28): frozen-gain Lyapunov certificates at the scenario's initial
/// sliding value, at |s| -> 0 and at |s| -> infinity, the STA robustness conditions for the
/// scenario's disturbance, and the bound checked against simulation (reduced system and the full
/// closed loop).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "quadsmc/common/types.hpp"
#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/simulation/simulation.hpp"
#include "quadsmc/stability/lyapunov.hpp"
#include "quadsmc/stability/reduced_system.hpp"
#include "quadsmc/stability/robustness.hpp"
#include "quadsmc/stability/switching_laws.hpp"

namespace quadsmc::stability {

/// Where the adaptive gains are frozen.
enum class FreezePoint {
  kInitial,   ///< at the scenario's s_i(0)
  kZero,      ///< |s| -> 0 (mu kernel e^{-alpha|s|^p} = 1)
  kInfinity,  ///< |s| -> infinity (kernel = 0)
  kStep,      ///< z channel at the reference step, from rest at the pre-step reference: s = -c H
  kGiven,     ///< any s given by the caller
};
std::string_view FreezePointName(FreezePoint p);

/// mu1, mu2 and the frozen gains of one channel of one controller.
struct ChannelGains {
  bool applicable = false;  ///< false for CSMC: not a super-twisting law
  double mu1 = 1.0, mu2 = 1.0;
  FrozenGains gains;
};

/// docs/model.md §13 item 28: which reduced system the ASOSMC certificate is for.
enum class ReducedSystemForm {
  kSpec,  ///< b = k3 mu2 (docs/model.md §8: the k3 missing from the printed Eq. 12 is a typo)
  kPaperLiteral,  ///< b = mu2, Eq. 12 as printed (the integral gain gamma dropped)
};
/// "spec" or "paper-literal": the spelling of the report and of `quadsmc stability --reduced-form`.
std::string_view ReducedSystemFormName(ReducedSystemForm f);

/// SOSMC: a = alpha (K21), b = gamma (K22), mu1 = mu2 = 1. ASOSMC: a = alpha + beta mu1,
/// b = gamma mu2 (or mu2 with kPaperLiteral) with the controller's mu forms, shape and epsilon
/// (docs/model.md §8 Eq. 15, §13 item 28). `s` is used for kInitial, kStep and kGiven; the limits
/// use the kernel values 1 and 0.
ChannelGains FrozenChannelGains(const ControllerConfig& controller, Axis axis, FreezePoint point,
                                double s = 0.0, ReducedSystemForm form = ReducedSystemForm::kSpec);

/// The analysis at one frozen point.
struct FrozenPointReport {
  FreezePoint point = FreezePoint::kInitial;
  double s = 0.0;  ///< where mu is evaluated (+-inf or 0 for the limits)
  ChannelGains gains;
  FrozenGainAnalysis lyapunov;         ///< docs/model.md §8 at x0
  SuperTwistingRobustness robustness;  ///< Moreno-Osorio with the channel's L
  /// Reduced system, no perturbation, from x0; run for at most T(x0) (1 + dwell_factor) +
  /// min_dwell when certified (enough to see an entry at T dwell), else the horizon.
  ConvergenceMeasurement reduced;
  /// With rho = d' of the channel's disturbance (when L > 0), over the full horizon.
  std::optional<ConvergenceMeasurement> reduced_perturbed;
  /// ASOSMC only, at the points whose x0 differs (kInitial, kStep, kGiven): the reaching law
  /// Eq. 11 itself, with state-dependent mu1(s), mu2(s), from the same x0 (docs/model.md §8 item
  /// 1).
  std::optional<ConvergenceMeasurement> reaching_law;
  std::optional<ConvergenceMeasurement> reaching_law_perturbed;
};

/// Full closed-loop reaching time of one sliding variable (from a Simulate run with a log).
struct ReachingMeasurement {
  double start_time = 0.0;  ///< t = 0, or the z step time for the paper trajectory's z
  double window_end = 0.0;  ///< disturbance onset (if earlier than the run's end), else the end
  double s_start = 0.0;     ///< logged s_i at start_time
  double z_start = 0.0;     ///< logged integral state z_i at start_time
  double tolerance = 0.0;   ///< the |s_i| band
  /// max |s_i| over the last kResidualSpan seconds of the window: the chattering a sampled
  /// controller leaves (a band the controller cannot go below), to read beside the tolerance.
  double residual = 0.0;
  std::optional<double> first_reached_at;  ///< first logged t >= start_time with |s_i| <= tol
  /// First logged t >= start_time after which |s_i| <= tolerance up to window_end; absent when
  /// |s_i| is outside the band at the end of the window.
  std::optional<double> reached_at;
  std::optional<double> elapsed;  ///< reached_at - start_time [s]
  /// docs/model.md §8 at gains frozen at s_start, x0 = (s_start, z_start): the bound beside the
  /// measurement.
  FrozenGainAnalysis bound;
};

struct ChannelReport {
  Axis axis = kX;
  double s0 = 0.0;  ///< s_i(0) seen by the controller (InitialSlidingValues)
  ChannelDerivativeBound disturbance;
  /// s0, |s|->0, |s|->inf, all from x0 = (s0, 0) (docs/model.md §11: integral states start at 0),
  /// and for z of the paper trajectory the step point from x0 = (-c H, 0).
  std::vector<FrozenPointReport> points;
  std::optional<ReachingMeasurement> closed_loop;
};

struct ControllerReport {
  std::string name;
  ReachingLaw law = ReachingLaw::kAsosmc;  ///< of the sliding-mode kind
  std::string label;  ///< the law's name, or the kind's for a controller of another kind
  bool applicable = false;
  std::string not_applicable_reason;    ///< CSMC: "not a super-twisting law ..."
  std::vector<ChannelReport> channels;  ///< six, in Axis order, when applicable
  /// CSMC, boundary layer and NTSMC: the switching law's own guarantees (docs/baselines.md).
  std::vector<SwitchingChannelReport> switching;
  std::optional<std::string> run_status;  ///< RunResult::Describe() of the closed-loop run
  std::vector<std::string>
      statements;  ///< where the analysis does not apply (docs/model.md §8 items 1-3)
};

struct StabilityOptions {
  ReducedSimulationOptions reduced = {};
  bool run_closed_loop = true;       ///< Simulate each controller and measure reaching times
  /// Simulate the reduced systems at each frozen point. Without it only the algebraic results
  /// (the Lyapunov certificate, T(x0), the robustness conditions) are computed: what a tuner's
  /// constraint needs, in microseconds rather than seconds.
  bool simulate_reduced = true;
  double reaching_tolerance = 1e-2;  ///< |s_i| band of the closed-loop reaching time [s-units]
  double delta1 = 0.0;               ///< Moreno-Osorio |rho1| <= delta1 |x1|^{1/2} (0: none)
  ReducedSystemForm reduced_form = ReducedSystemForm::kSpec;  ///< docs/model.md §13 item 28

  /// Throws ValidationError naming "stability.<field>".
  void Validate() const;
};

struct StabilityReport {
  StabilityOptions options;  ///< the settings the analysis ran with (reported with its results)
  std::vector<ControllerReport> controllers;
  std::vector<std::string> notes;  ///< caveats that hold for the whole analysis
};

/// s_1..s_6 at t = 0 exactly as the controller computes them: CascadeController::Evaluate at
/// t = 0 with zero integral states and fresh differentiator memories. Position channels:
/// s = c e(0) + e'(0) from the initial condition and SampleReference(t = 0). Attitude channels:
/// the desired roll and pitch come from Eq. 4 with the position controller's u_x, u_y, u_z at
/// t = 0 (not 0 in general), psi_d from the reference; their derivatives are 0 at t = 0 by the
/// backward-difference convention (initial output 0, docs/model.md §6 item 8).
std::array<double, kNumAxes> InitialSlidingValues(const SimulationConfig& sim,
                                                  const ControllerConfig& controller);

/// The frozen-point analysis of one channel at a given s (mu frozen there) from x0, with the
/// channel's perturbation terms (may be empty) and Lipschitz bound. The building block of
/// AnalyzeStability, public so that any s0 (e.g. docs/model.md §8 item 7's z after the step) can be
/// used.
FrozenPointReport AnalyzeFrozenPoint(const ControllerConfig& controller, Axis axis,
                                     FreezePoint point, double s, const Vec2& x0,
                                     const ChannelDerivativeBound& disturbance,
                                     const StabilityOptions& options);

/// Span of the window's end over which ReachingMeasurement::residual is taken [s].
inline constexpr double kResidualSpan = 5.0;

/// The closed-loop reaching time of each channel from a run's log (docs/model.md §8 beside
/// simulation). Uses options.reaching_tolerance and options.reduced_form.
std::array<ReachingMeasurement, kNumAxes> MeasureReachingTimes(const RunResult& run,
                                                               const SimulationConfig& sim,
                                                               const ControllerConfig& controller,
                                                               const StabilityOptions& options);

/// The whole analysis for every controller of a scenario. Validates the configurations.
/// Controllers of a kind other than the sliding-mode cascade are reported as not applicable.
StabilityReport AnalyzeStability(const SimulationConfig& sim,
                                 const std::vector<AnyControllerConfig>& controllers,
                                 const StabilityOptions& options = {});

}  // namespace quadsmc::stability
