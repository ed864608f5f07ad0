#pragma once
/// @file The names of the metrics in the result files: metrics.json, metrics.csv and a sweep's
/// samples.csv and summary.json (docs/outputs.md, docs/sweeps.md). Every writer reads these
/// tables, so a metric is spelled once and the files cannot disagree.

#include <array>
#include <string_view>

#include "quadsmc/metrics/metrics.hpp"

namespace quadsmc {

/// A metric of one axis: its name and the member of AxisMetrics that holds it.
struct AxisMetricName {
  std::string_view name;
  double AxisMetrics::*member;
};

/// A metric of one input: its name and the member of InputMetrics that holds it.
struct InputMetricName {
  std::string_view name;
  double InputMetrics::*member;
};

/// The per-axis metrics of a window, in the order of the result files.
inline constexpr std::array<AxisMetricName, 4> kAxisMetricNames = {{
    {"rmse", &AxisMetrics::rmse},
    {"iae", &AxisMetrics::iae},
    {"itae", &AxisMetrics::itae},
    {"max_abs", &AxisMetrics::max_abs},
}};

/// The per-input metrics of a window, in the order of the result files.
inline constexpr std::array<InputMetricName, 3> kInputMetricNames = {{
    {"effort", &InputMetrics::effort},
    {"total_variation_rate", &InputMetrics::total_variation_rate},
    {"hf_power_share", &InputMetrics::hf_power_share},
}};

/// The channel names of the four inputs, WindowMetrics::inputs in order.
inline constexpr std::array<std::string_view, 4> kInputNames = {"u1", "u2", "u3", "u4"};

/// The z-step metrics (StepMetrics): the name they go under (a pseudo-window in metrics.csv and
/// samples.csv), their channel and each metric's name.
inline constexpr std::string_view kStepMetricsName = "z_step";
inline constexpr std::string_view kStepChannel = "z";
inline constexpr std::string_view kStepApplicable = "applicable";
inline constexpr std::string_view kStepSettled = "settled";
inline constexpr std::string_view kStepSettlingTime = "settling_time";
inline constexpr std::string_view kStepOvershoot = "overshoot_percent";

/// Rotor saturation (Metrics::rotor_saturation): a pseudo-window of metrics.json, metrics.csv and
/// samples.csv, with channels w1..w4.
inline constexpr std::string_view kRotorSaturationName = "rotor_saturation";
inline constexpr std::string_view kSaturatedFraction = "saturated_fraction";

}  // namespace quadsmc
