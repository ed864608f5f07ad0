#include "metrics_json.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "quadsmc/metrics/metric_names.hpp"
#include "quadsmc/scenario/names.hpp"

namespace quadsmc::cli {

using nlohmann::json;

std::string LawLabel(const AnyControllerConfig& controller) {
  if (const auto* smc = std::get_if<ControllerConfig>(&controller))
    return std::string(ReachingLawName(smc->law));
  return std::string(ControllerKindName(controller));
}

json NumberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

namespace {

double WindowEnd(const MetricWindow& w, double duration) { return std::min(w.t_end, duration); }

}  // namespace

/// A window is complete when the run covered all of it: a run that diverged after a window's
/// end measured that window in full (docs/outputs.md); the run's status stays "diverged".
bool WindowComplete(const RunRecord& run, const WindowMetrics& w) {
  return run.result.completed() || run.result.end_time >= w.window.t_end;
}

json MetricsJson(const scenario::Scenario& s, const std::vector<RunRecord>& runs) {
  const SimulationConfig& sim = s.simulation;
  json j;
  j["scenario"] = s.name;
  j["duration"] = sim.duration;
  const double onset = sim.disturbance.OnsetTime();
  j["disturbance_onset"] =
      std::isfinite(onset) && onset < sim.duration ? json(onset) : json(nullptr);
  j["step"] = sim.step;
  j["sample_period"] = sim.step * sim.log_every;
  j["runs"] = json::array();
  for (const RunRecord& run : runs) {
    const RunResult& r = run.result;
    json jr;
    jr["controller"] = r.controller;
    jr["law"] = run.law;
    jr["status"] = std::string(scenario::EnumName(r.status));
    jr["end_time"] = r.end_time;
    if (r.completed()) {
      jr["divergence"] = nullptr;
    } else {
      jr["divergence"] = {{"time", r.end_time},
                          {"reason", std::string(scenario::EnumName(r.reason))},
                          {"message", r.Describe()}};
    }
    jr["windows"] = json::array();
    for (const WindowMetrics& w : r.metrics.windows) {
      json jw;
      jw["name"] = w.window.name;
      jw["t_start"] = w.window.t_start;
      jw["t_end"] = WindowEnd(w.window, sim.duration);
      jw["complete"] = WindowComplete(run, w);
      jw["samples"] = w.samples;
      json axes = json::object();
      for (std::size_t a = 0; a < kNumAxes; ++a) {
        json& axis = axes[kAxisNames[a]] = json::object();
        for (const AxisMetricName& n : kAxisMetricNames)
          axis[std::string(n.name)] = NumberOrNull(w.axes[a].*n.member);
      }
      jw["axes"] = axes;
      json inputs = json::object();
      for (std::size_t u = 0; u < kInputNames.size(); ++u) {
        json& input = inputs[std::string(kInputNames[u])] = json::object();
        for (const InputMetricName& n : kInputMetricNames)
          input[std::string(n.name)] = NumberOrNull(w.inputs[u].*n.member);
      }
      jw["inputs"] = inputs;
      jr["windows"].push_back(jw);
    }
    const StepMetrics& st = r.metrics.z_step;
    json& step = jr[std::string(kStepMetricsName)] = json::object();
    step[std::string(kStepApplicable)] = st.applicable;
    step[std::string(kStepSettled)] = st.applicable && st.settled;
    step[std::string(kStepSettlingTime)] =
        st.applicable && st.settled ? NumberOrNull(st.settling_time) : json(nullptr);
    step[std::string(kStepOvershoot)] =
        st.applicable ? NumberOrNull(st.overshoot_percent) : json(nullptr);
    if (!r.metrics.rotor_saturation.empty()) {
      json& sat = jr[std::string(kRotorSaturationName)] = json::object();
      for (std::size_t i = 0; i < r.metrics.rotor_saturation.size(); ++i)
        sat["w" + std::to_string(i + 1)] = NumberOrNull(r.metrics.rotor_saturation[i]);
    }
    j["runs"].push_back(jr);
  }
  return j;
}

}  // namespace quadsmc::cli
