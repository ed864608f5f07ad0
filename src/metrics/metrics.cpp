#include "quadsmc/metrics/metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "quadsmc/common/types.hpp"
#include "quadsmc/common/validation.hpp"
#include "spectrum.hpp"

namespace quadsmc {
namespace {
// Sample times are k h computed in floating point: a window boundary is compared with a
// tolerance far below any step (1 ns) and far above rounding of t <= 1e6 s.
constexpr double kTimeTolerance = 1e-9;
}  // namespace

void MetricsConfig::Validate(double duration) const {
  RequirePositive("metrics.hf_cutoff_hz", hf_cutoff_hz);
  RequireOpenInterval("metrics.settling_band", settling_band, 0.0, 1.0);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const std::string f = "metrics.windows[" + std::to_string(i) + "].";
    if (windows[i].name.empty()) throw ValidationError(f + "name", "\"\"", "a non-empty name");
    RequireClosedInterval(f + "t_start", windows[i].t_start, 0.0, duration);
    if (std::isnan(windows[i].t_end) || !(windows[i].t_end > windows[i].t_start))
      throw ValidationError(f + "t_end", FormatDouble(windows[i].t_end),
                            "> t_start (" + FormatDouble(windows[i].t_start) + ")");
  }
}

std::vector<MetricWindow> DefaultMetricWindows(double duration, double onset) {
  std::vector<MetricWindow> w = {{"whole", 0.0, duration}};
  if (onset > 0.0 && onset < duration) {
    w.push_back({"before_disturbance", 0.0, onset});
    w.push_back({"after_disturbance", onset, duration});
  }
  return w;
}

// ---------------------------------------------------------------------------------------------
// The accumulator

MetricsAccumulator::MetricsAccumulator(std::vector<MetricWindow> windows,
                                       const MetricsConfig& config, const StepSpec& step,
                                       double sample_period, double duration,
                                       std::size_t expected_samples)
    : config_(config), step_(step), dt_(sample_period), duration_(duration) {
  windows_.reserve(windows.size());
  for (MetricWindow& w : windows) {
    WindowState s;
    s.m.window = std::move(w);
    s.lower = s.m.window.t_start - kTimeTolerance;
    s.upper = s.m.window.t_end - kTimeTolerance;
    s.to_end = s.m.window.t_end >= duration_ - kTimeTolerance;
    windows_.push_back(std::move(s));
  }
  inputs_.reserve(expected_samples);
}

void MetricsAccumulator::Add(const LogRow& row) {
  const double t = row.t;
  const std::size_t index = inputs_.size();
  inputs_.push_back(row.u);  // capacity reserved: no allocation within expected_samples
  // Each sample's terms once, as SSE2 packets (the same elementwise products as summing them
  // per window; abs, + and Eigen's max are the scalar operations lane by lane).
  using Array6 = Eigen::Array<double, 6, 1>;
  const Eigen::Map<const Array6> e(row.error.data());
  const Eigen::Map<const Eigen::Array4d> u(row.u.data());
  const Array6 ae = e.abs();
  const Array6 e2 = e * e;
  const Array6 iae = ae * dt_;
  const Array6 itae = t * ae * dt_;  // (t |e|) h
  const Eigen::Array4d effort = u * u * dt_;
  for (WindowState& w : windows_) {
    if (t < w.lower) continue;
    if (!(w.to_end || t < w.upper)) continue;
    if (w.m.samples == 0) {
      w.begin = index;
      w.first_t = t;
    }
    ++w.m.samples;
    w.m.covered_until = t;
    w.sum_sq += e2;
    w.iae += iae;
    w.itae += itae;
    w.max_abs = w.max_abs.max(ae);  // std::max(max_abs, |e|) per lane
    w.effort += effort;
    if (w.has_prev) w.variation += (u - w.prev_u).abs();  // the first sample has no predecessor
    w.prev_u = u;
    w.has_prev = true;
  }
  if (step_.enabled && t >= step_.time - kTimeTolerance && t < step_.end - kTimeTolerance) {
    step_seen_ = true;
    last_step_sample_ = t;
    const double z = row.position[2];
    if (std::abs(z - step_.height) > config_.settling_band * std::abs(step_.height))
      last_outside_band_ = t;
    max_z_ = std::max(max_z_, z);
  }
}

Metrics MetricsAccumulator::Finish() const {
  Metrics out;
  for (const WindowState& w : windows_) {
    WindowMetrics m = w.m;
    for (int a = 0; a < 6; ++a) {
      m.axes[a].iae = w.iae[a];
      m.axes[a].itae = w.itae[a];
      m.axes[a].max_abs = w.max_abs[a];
    }
    for (int i = 0; i < 4; ++i) {
      m.inputs[i].effort = w.effort[i];
      m.inputs[i].total_variation_rate = w.variation[i];
    }
    if (m.samples > 0) {
      const double span = m.covered_until - w.first_t;
      for (int a = 0; a < 6; ++a)
        m.axes[a].rmse = std::sqrt(w.sum_sq[a] / static_cast<double>(m.samples));
      for (int i = 0; i < 4; ++i)
        m.inputs[i].total_variation_rate = span > 0 ? m.inputs[i].total_variation_rate / span : 0.0;
      if (m.samples >= 4) {
        // The four means in one pass (four independent sums, each in sample order), then the
        // four spectra in one: the same values as HighFrequencyPowerShare's of each input.
        const std::array<double, 4>* u = inputs_.data() + w.begin;
        std::array<double, 4> mean{};
        for (std::size_t k = 0; k < m.samples; ++k)
          for (int i = 0; i < 4; ++i) mean[i] += u[k][i];
        for (int i = 0; i < 4; ++i) mean[i] /= static_cast<double>(m.samples);
        const std::array<double, 4> share =
            spectrum::SharesOfFour(u->data(), m.samples, mean, dt_, config_.hf_cutoff_hz);
        for (int i = 0; i < 4; ++i) m.inputs[i].hf_power_share = share[i];
      }
    }
    out.windows.push_back(m);
  }
  if (step_.enabled && step_seen_) {
    out.z_step.applicable = true;
    // Settled: the last judged sample is inside the band; the settling time is when z entered
    // the band for good (the sample after the last one outside it).
    out.z_step.settled = last_outside_band_ < last_step_sample_;
    if (out.z_step.settled)
      out.z_step.settling_time = last_outside_band_ < step_.time - kTimeTolerance
                                     ? 0.0
                                     : last_outside_band_ + dt_ - step_.time;
    out.z_step.overshoot_percent =
        step_.height != 0.0 ? std::max(0.0, 100.0 * (max_z_ - step_.height) / step_.height) : 0.0;
  }
  return out;
}

std::size_t MetricsAccumulator::PeakBytes(std::size_t expected_samples) {
  return expected_samples * sizeof(decltype(inputs_)::value_type) +
         spectrum::WorkBytes(expected_samples);
}

Metrics ComputeMetrics(const std::vector<LogRow>& log, const std::vector<MetricWindow>& windows,
                       const MetricsConfig& config, const StepSpec& step, double sample_period,
                       double duration) {
  MetricsAccumulator acc(windows, config, step, sample_period, duration, log.size());
  for (const LogRow& row : log) acc.Add(row);
  return acc.Finish();
}

}  // namespace quadsmc
