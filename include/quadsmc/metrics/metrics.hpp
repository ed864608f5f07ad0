#pragma once
/// @file Tracking, effort and chattering metrics, per axis and per time window.
///
/// One accumulator computes them both from a kept log and online during a run (when no log is
/// kept), so the two give identical numbers. Integrals use the rectangle rule on the samples
/// t_k = k h: integral f dt ~= sum f(t_k) h.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "quadsmc/simulation/log.hpp"

namespace quadsmc {

/// Samples with t_start <= t < t_end are in the window; a window ending at the run's end
/// includes the last sample.
struct MetricWindow {
  std::string name;
  double t_start = 0.0;
  double t_end = std::numeric_limits<double>::infinity();
  bool operator==(const MetricWindow&) const = default;
};

/// z-step characteristics: the step of height `height` at `time`, judged on [time, end).
struct StepSpec {
  bool enabled = false;
  double time = 1.0;    ///< [s]
  double height = 1.5;  ///< [m], reference level after the step
  double end = 30.0;    ///< [s], end of the judged interval (the disturbance onset)
  bool operator==(const StepSpec&) const = default;
};

struct MetricsConfig {
  /// Empty: the defaults of DefaultMetricWindows (whole run, before and after the onset).
  std::vector<MetricWindow> windows;
  double hf_cutoff_hz = 10.0;   ///< chattering power share above this frequency [Hz]
  double settling_band = 0.02;  ///< settling band, fraction of the step height

  void Validate(double duration) const;
  bool operator==(const MetricsConfig&) const = default;
};

/// "whole" [0, T]; with a disturbance onset inside (0, T): "before_disturbance" [0, onset) and
/// "after_disturbance" [onset, T].
std::vector<MetricWindow> DefaultMetricWindows(double duration, double disturbance_onset);

struct AxisMetrics {
  double rmse = 0.0;     ///< sqrt(mean e^2)
  double iae = 0.0;      ///< integral |e| dt
  double itae = 0.0;     ///< integral t |e| dt
  double max_abs = 0.0;  ///< max |e|
};

struct InputMetrics {
  double effort = 0.0;                ///< integral u^2 dt [N^2 s] or [N^2 m^2 s]
  double total_variation_rate = 0.0;  ///< sum |u_k - u_{k-1}| / window length [unit/s]
  double hf_power_share = 0.0;        ///< share of u's AC power (mean removed) above the cutoff
};

struct WindowMetrics {
  MetricWindow window;
  std::size_t samples = 0;
  double covered_until = 0.0;  ///< last sample time in the window (< t_end if the run stopped)
  std::array<AxisMetrics, 6> axes{};
  std::array<InputMetrics, 4> inputs{};
};

struct StepMetrics {
  bool applicable = false;
  double settling_time = std::numeric_limits<double>::quiet_NaN();  ///< [s] after the step
  bool settled = false;  ///< false: never stayed inside the band before `end`
  double overshoot_percent = std::numeric_limits<double>::quiet_NaN();  ///< 100 max(z - H)/H
};

struct Metrics {
  std::vector<WindowMetrics> windows;
  StepMetrics z_step;
  /// Per rotor, the fraction of the recorded major steps whose command was clipped at a speed
  /// limit; empty for a plant without rotor limits (the paper's model).
  std::vector<double> rotor_saturation;
};

/// Accumulates metrics sample by sample. Construct (allocates), Add (no allocation), Finish.
class MetricsAccumulator {
 public:
  MetricsAccumulator(std::vector<MetricWindow> windows, const MetricsConfig& config,
                     const StepSpec& step, double sample_period, double duration,
                     std::size_t expected_samples);
  void Add(const LogRow& row);
  Metrics Finish() const;

  /// Heap bytes an accumulator of `expected_samples` holds at its peak (in Finish): the input
  /// history the spectral share is computed from and the FFT work arrays of a window that long.
  /// A run's memory check counts them (they grow with the run's length, log or no log).
  static std::size_t PeakBytes(std::size_t expected_samples);

 private:
  // Per-window sums as arrays over the axes and inputs (each sample's |e|, |e| h,
  // t |e| h, e^2 and u^2 h are computed once and added to every window that contains it).
  struct WindowState {
    WindowMetrics m;
    double lower = 0.0, upper = 0.0;  // t_start - tolerance, t_end - tolerance
    bool to_end = false;              // the window ends at the run's end: keeps the last sample
    Eigen::Array<double, 6, 1> sum_sq = Eigen::Array<double, 6, 1>::Zero(),
                               iae = Eigen::Array<double, 6, 1>::Zero(),
                               itae = Eigen::Array<double, 6, 1>::Zero(),
                               max_abs = Eigen::Array<double, 6, 1>::Zero();
    Eigen::Array4d effort = Eigen::Array4d::Zero(), variation = Eigen::Array4d::Zero(),
                   prev_u = Eigen::Array4d::Zero();
    bool has_prev = false;
    std::size_t begin = 0;  // first sample index in the input buffer
    double first_t = 0.0;   // first sample time in the window
  };
  std::vector<WindowState> windows_;
  MetricsConfig config_;
  StepSpec step_;
  double dt_;
  double duration_;
  std::vector<std::array<double, 4>> inputs_;  // u samples, for the spectral share
  double last_outside_band_ = -1.0;
  bool step_seen_ = false;
  double last_step_sample_ = 0.0;
  double max_z_ = -std::numeric_limits<double>::infinity();
};

/// Metrics of a kept log (same numbers as the online accumulator).
/// `duration` is the run's planned end: a window ending there includes its last sample.
Metrics ComputeMetrics(const std::vector<LogRow>& log, const std::vector<MetricWindow>& windows,
                       const MetricsConfig& config, const StepSpec& step, double sample_period,
                       double duration);

/// Share of the AC power of x (mean removed) at frequencies above cutoff_hz, from its DFT.
/// The n samples (stride apart) are zero-padded to the next power of two N; the power of bin k is
/// |X_k|^2 for k = 1..N/2 (one-sided, the mean's bin 0 left out) and bin k is above the cutoff when
/// k / (N h) > cutoff_hz. The DFT is the library's own real-input FFT (radix 2, the same bits on
/// every CPU and however many signals it transforms at once); it agrees with FFTW, a direct
/// long-double DFT and the kissfft of the first version to ~1e-14 (docs/performance.md).
double HighFrequencyPowerShare(const double* x, std::size_t n, std::size_t stride,
                               double sample_period, double cutoff_hz);

}  // namespace quadsmc
