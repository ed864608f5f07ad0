#include "quadsmc/stability/robustness.hpp"
#include "quadsmc/math/scalar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace quadsmc::stability {

namespace {
std::string Num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// docs/model.md §13 item 15: generalized forces are divided by the nominal mass or inertia.
double Divisor(Axis axis, DisturbanceMode mode, const VehicleParameters& nominal) {
  if (mode == DisturbanceMode::kAcceleration) return 1.0;
  switch (axis) {
    case kX:
    case kY:
    case kZ:
      return nominal.mass;
    case kRoll:
      return nominal.inertia_x;
    case kPitch:
      return nominal.inertia_y;
    case kYaw:
      return nominal.inertia_z;
  }
  return 1.0;
}

// d of one component at t, ignoring its activity window (the caller gates it).
double ComponentValue(const DisturbanceComponent& c, double t) {
  if (c.shape == DisturbanceShape::kStep) return c.amplitude;
  const double tt = c.time_shifted ? t - c.start_time : t;
  return c.amplitude * math::Sin(c.frequency * tt + c.phase);
}

void AddJump(std::vector<DisturbanceJump>& jumps, double t, double change) {
  for (auto& j : jumps) {
    if (j.time == t) {
      j.change += change;
      return;
    }
  }
  jumps.push_back({t, change});
}
}  // namespace

double PerturbationBound(const std::vector<PerturbationTerm>& terms) {
  double l = 0.0;
  for (const auto& t : terms) l += std::abs(t.amplitude);
  return l;
}

ChannelDerivativeBound DisturbanceDerivativeBound(const DisturbanceSpec& disturbance, Axis axis,
                                                  DisturbanceMode mode,
                                                  const VehicleParameters& nominal,
                                                  double horizon) {
  ChannelDerivativeBound out;
  out.axis = axis;
  out.divisor = Divisor(axis, mode, nominal);
  const double k = disturbance.scale / out.divisor;
  double onset = std::numeric_limits<double>::infinity();
  for (const auto& c : disturbance.components) {
    if (c.axis != axis || c.amplitude == 0.0 || k == 0.0) continue;
    if (!(c.start_time < horizon) || !(c.end_time > c.start_time)) continue;
    out.active = true;
    onset = std::min(onset, c.start_time);
  }
  if (!out.active) return out;
  out.onset = onset;
  for (const auto& c : disturbance.components) {
    if (c.axis != axis || c.amplitude == 0.0 || k == 0.0) continue;
    if (!(c.start_time < horizon) || !(c.end_time > c.start_time)) continue;
    out.magnitude += std::abs(k * c.amplitude);
    if (c.shape == DisturbanceShape::kSinusoid) {
      // d = A sin(w t' + phi) -> d' = A w cos(w t' + phi), |d'| <= |A| w.
      const double rate = k * c.amplitude * c.frequency;
      out.lipschitz += std::abs(rate);
      // In the time tau since the onset: t' = tau + onset (gated) or tau + onset - t0 (shifted).
      const double t_at_tau0 = c.time_shifted ? onset - c.start_time : onset;
      if (rate != 0.0)
        out.rate_terms.push_back({rate, c.frequency, c.frequency * t_at_tau0 + c.phase});
    }
    const double d_start = k * ComponentValue(c, c.start_time);
    if (d_start != 0.0) AddJump(out.jumps, c.start_time, d_start);
    if (c.end_time < horizon) {
      const double d_end = k * ComponentValue(c, c.end_time);
      if (d_end != 0.0) AddJump(out.jumps, c.end_time, -d_end);
    }
  }
  std::sort(out.jumps.begin(), out.jumps.end(),
            [](const DisturbanceJump& l, const DisturbanceJump& r) { return l.time < r.time; });
  return out;
}

std::string ChannelDerivativeBound::Describe() const {
  if (!active) return "no disturbance on this axis";
  const bool translational = axis == kX || axis == kY || axis == kZ;
  std::string s = "L = " + Num(lipschitz) + (translational ? " m/s^3" : " rad/s^3");
  if (jumps.empty()) return s + " (no jumps)";
  s += " between jumps; d jumps (|d'| unbounded) at";
  for (std::size_t i = 0; i < jumps.size(); ++i) {
    s += (i == 0 ? " t = " : ", t = ") + Num(jumps[i].time) + " s by " + Num(jumps[i].change);
  }
  return s;
}

SuperTwistingRobustness CheckSuperTwistingRobustness(const FrozenGains& g, double lipschitz,
                                                     double delta1) {
  SuperTwistingRobustness r;
  r.lipschitz = lipschitz;
  r.delta1 = delta1;
  const double k1 = g.a, k2 = g.b, d2 = lipschitz;
  r.necessary_met = std::isfinite(k2) && std::isfinite(d2) && k2 > d2;
  if (!(std::isfinite(k1) && k1 > 2.0 * delta1) || !std::isfinite(d2)) {
    r.k2_required = std::numeric_limits<double>::infinity();
    r.sufficient_met = false;
    return r;
  }
  const double t = delta1 + d2 / k1;
  r.k2_required = k1 * (5.0 * delta1 * k1 + 6.0 * d2 + 4.0 * t * t) / (2.0 * (k1 - 2.0 * delta1));
  r.sufficient_met = std::isfinite(k2) && k2 > r.k2_required;
  return r;
}

std::string SuperTwistingRobustness::Describe() const {
  std::string s =
      "L = " + Num(lipschitz) + ": necessary k2 > L " + (necessary_met ? "met" : "NOT met") +
      "; Moreno-Osorio k2 > " +
      (std::isfinite(k2_required) ? Num(k2_required) : std::string("(k1 <= 2 delta1)")) + " " +
      (sufficient_met ? "met" : "NOT met");
  return s;
}

}  // namespace quadsmc::stability
