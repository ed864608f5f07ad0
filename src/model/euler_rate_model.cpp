#include "quadsmc/model/euler_rate_model.hpp"

#include <cmath>

namespace quadsmc {

EulerRateModel::EulerRateModel(const VehicleParameters& p, const ModelOptions& o)
    : params_(p), options_(o), mixer_(p, o.mixer), k_(EulerRateCoefficientsOf(p, o)) {}

EulerRateModel::Input EulerRateModel::PrepareInput(const Vec4& u) const {
  Input in;
  in.u = u;
  // Mixer::RotorSpeedsFromInputs inlined: w = sqrt(max(M^-1 u, 0)). Its optional clamp of the
  // squares at 0 (docs/model.md §3) is subsumed by the max before the root, so the speeds do not
  // depend on it; same expressions, same values.
  const Vec4 w2 = mixer_.inverse() * u;
  in.rotor_speeds = w2.cwiseMax(0.0).cwiseSqrt();
  in.omega = mixer_.spin().dot(in.rotor_speeds);
  return in;
}

EulerRateModel::State EulerRateModel::StateFrom(const InitialCondition& c) const {
  State x;
  x << c.position, c.euler, c.velocity, c.euler_rates;
  return x;
}

}  // namespace quadsmc
