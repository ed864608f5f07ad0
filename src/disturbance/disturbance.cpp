#include "quadsmc/disturbance/disturbance.hpp"

#include <cmath>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/math/scalar.hpp"

namespace quadsmc {

Vec6 DisturbanceSpec::Evaluate(double t) const {
  Vec6 d = Vec6::Zero();
  for (const DisturbanceComponent& c : components) {
    if (t < c.start_time || t >= c.end_time) continue;  // gate H(t - t0) (docs/model.md §10)
    if (c.shape == DisturbanceShape::kSinusoid) {
      const double tau = c.time_shifted ? t - c.start_time : t;
      double sin_wt, cos_wt, sin_phase, cos_phase;
      math::SinCos(c.frequency * tau, sin_wt, cos_wt);
      math::SinCos(c.phase, sin_phase, cos_phase);
      d[c.axis] += SinusoidTerm(c.amplitude, sin_wt, cos_wt, sin_phase, cos_phase);
    } else {
      d[c.axis] += c.amplitude;
    }
  }
  return d * scale;
}

double DisturbanceSpec::OnsetTime() const {
  double onset = std::numeric_limits<double>::infinity();
  if (scale == 0.0) return onset;
  for (const DisturbanceComponent& c : components)
    if (c.amplitude != 0.0 && c.end_time > c.start_time) onset = std::min(onset, c.start_time);
  return onset;
}

void DisturbanceSpec::Validate() const {
  RequireFinite("disturbance.scale", scale);
  for (std::size_t i = 0; i < components.size(); ++i) {
    const DisturbanceComponent& c = components[i];
    const std::string f = "disturbance.components[" + std::to_string(i) + "].";
    if (c.axis < 0 || c.axis >= kNumAxes)
      throw ValidationError(f + "axis", std::to_string(static_cast<int>(c.axis)),
                            "one of x, y, z, roll, pitch, yaw");
    RequireFinite(f + "amplitude", c.amplitude);
    RequireFinite(f + "frequency", c.frequency);
    RequireFinite(f + "phase", c.phase);
    RequireNonNegative(f + "start_time", c.start_time);
    if (std::isnan(c.end_time) || !(c.end_time > c.start_time))
      throw ValidationError(f + "end_time", FormatDouble(c.end_time),
                            "> start_time (" + FormatDouble(c.start_time) + ") or inf");
  }
}

DisturbanceSpec PaperDisturbance(bool time_shifted, double onset) {
  // docs/model.md §10: d_x = d_y = d_z = 0.5 sin(0.5 t); d_phi = d_theta = d_psi = 0.25 cos(pi t).
  DisturbanceSpec spec;
  for (Axis a : {kX, kY, kZ})
    spec.components.push_back({a, DisturbanceShape::kSinusoid, 0.5, 0.5, 0.0, onset,
                               std::numeric_limits<double>::infinity(), time_shifted});
  for (Axis a : {kRoll, kPitch, kYaw})
    spec.components.push_back({a, DisturbanceShape::kSinusoid, 0.25, kPi, 0.5 * kPi, onset,
                               std::numeric_limits<double>::infinity(), time_shifted});
  return spec;
}

}  // namespace quadsmc
