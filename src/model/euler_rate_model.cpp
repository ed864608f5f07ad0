#include "quadsmc/model/euler_rate_model.hpp"

#include <cmath>

namespace quadsmc {

EulerRateModel::EulerRateModel(const VehicleParameters& p, const ModelOptions& o)
    : params_(p), options_(o), mixer_(p, o.mixer), k_(EulerRateCoefficientsOf(p, o)) {}

EulerRateModel::Input EulerRateModel::PrepareInput(const Vec4& u) const {
  Input in;
  in.u = u;
  // Mixer::RotorSpeedsFromInputs: w = sqrt(max(M^-1 u, 0)). Its optional clamp of the squares at
  // 0 (docs/model.md §3) is subsumed by the max before the root, so the speeds do not depend on
  // it.
  RotorSpeedsAndSum(mixer_.inverse(), mixer_.spin(), u, in.rotor_speeds, in.omega);
  return in;
}

EulerRateModel::State EulerRateModel::StateFrom(const InitialCondition& c) const {
  State x;
  x << c.position, c.euler, c.velocity, c.euler_rates;
  return x;
}

}  // namespace quadsmc
