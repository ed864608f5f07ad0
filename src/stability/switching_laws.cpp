#include "quadsmc/stability/switching_laws.hpp"
#include "quadsmc/math/scalar.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace quadsmc::stability {

bool IsSwitchingLaw(ReachingLaw law) {
  return law == ReachingLaw::kCsmc || law == ReachingLaw::kCsmcBoundaryLayer ||
         law == ReachingLaw::kNtsmc;
}

double TerminalSlidingTime(double e_r, double beta, int p, int q) {
  const double qp = static_cast<double>(q) / p;
  return p * math::Pow(std::abs(e_r), 1.0 - qp) / (math::Pow(beta, qp) * (p - q));
}

std::vector<SwitchingChannelReport> AnalyzeSwitchingLaw(
    const ControllerConfig& c, const std::array<double, kNumAxes>& s0,
    const std::array<ChannelDerivativeBound, kNumAxes>& bounds) {
  std::vector<SwitchingChannelReport> out;
  if (!IsSwitchingLaw(c.law)) return out;
  for (int i = 0; i < kNumAxes; ++i) {
    SwitchingChannelReport r;
    r.axis = static_cast<Axis>(i);
    r.gain = c.switching_gain[i];
    r.disturbance_bound = bounds[i].magnitude;
    r.reaching_condition = r.gain > r.disturbance_bound;
    const double margin = r.gain - r.disturbance_bound;
    if (c.law == ReachingLaw::kCsmc && r.reaching_condition)
      r.reaching_time_bound = std::abs(s0[i]) / margin;
    if (c.law == ReachingLaw::kCsmcBoundaryLayer) {
      r.ultimate_bound = c.boundary_layer[i] / c.surface_slope[i];
      if (r.reaching_condition)
        r.reaching_time_bound = std::max(0.0, std::abs(s0[i]) - c.boundary_layer[i]) / margin;
    }
    if (c.law == ReachingLaw::kNtsmc)
      r.sliding_time_per_unit_error =
          TerminalSlidingTime(1.0, c.terminal_beta[i], c.terminal_p, c.terminal_q);
    out.push_back(r);
  }
  return out;
}

std::string DescribeSwitchingChannel(const SwitchingChannelReport& r, ReachingLaw law) {
  std::ostringstream o;
  o.precision(4);
  o << kAxisNames[r.axis] << ": K = " << r.gain << " vs D = sup|d| = " << r.disturbance_bound
    << ": "
    << (r.reaching_condition ? "K > D, the surface is reached"
                             : "K <= D, no reaching guarantee under the disturbance");
  if (r.reaching_time_bound)
    o << (law == ReachingLaw::kCsmcBoundaryLayer ? " (|s| <= Phi" : " (s = 0") << " within "
      << *r.reaching_time_bound << " s of the start, before the disturbance "
      << "or with it)";
  if (r.ultimate_bound) o << "; then |e| <= Phi/c = " << *r.ultimate_bound << " ultimately";
  if (r.sliding_time_per_unit_error)
    o << "; on the surface e reaches 0 in " << *r.sliding_time_per_unit_error
      << " s x |e_r|^(1 - q/p)";
  return o.str();
}

}  // namespace quadsmc::stability
