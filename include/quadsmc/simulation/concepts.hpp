#pragma once
/// @file The two seams of the closed loop: what a plant model and a controller must offer.
///
/// Both are checked at compile time; ClosedLoop<Plant, Controller> is a template over any pair
/// (no virtual call, no allocation in its step loop). docs/architecture.md shows how to add one.

#include <concepts>
#include <span>
#include <string_view>

#include "quadsmc/common/types.hpp"
#include "quadsmc/model/vehicle_measurement.hpp"
#include "quadsmc/simulation/divergence.hpp"
#include "quadsmc/simulation/log.hpp"
#include "quadsmc/trajectory/reference.hpp"

namespace quadsmc {

/// A plant: a const model (parameters and options fixed at construction) with a state type.
///  - `State`: a fixed-size Eigen column vector of kStateSize doubles; `Input`: what the
///    controller's u = (u1, u2, u3, u4) becomes once per control sample (PrepareInput), held
///    over the integration steps until the next sample, with a member `Vec3 wind` (world-frame
///    wind velocity) that the loop sets at every major step.
///  - `Measure(x)`: what the controller and the metrics see (VehicleMeasurement, its trig
///    consistent with its Euler angles). `Derivative(x, input, d, xdot)`: the right-hand side
///    with the disturbance d(t) (docs/model.md §10); `Derivative(x, Measure(x), input, d, xdot)`
///    the same where the loop has measured x anyway (it may reuse the measurement's work).
///  - `Check(x, limits)`: the divergence test after each step; `LogTo(x, input, row)`: the rotor
///    speeds and the plant's own columns (kLogColumns, at most kMaxPlantLogColumns).
///  - Optionally `PostStep(x)`, run after every integration step (e.g. to renormalise a
///    quaternion): see HasPostStep.
template <class P>
concept PlantModel = requires(const P& plant, const typename P::State& x, typename P::State& xdot,
                              const typename P::Input& input, const Vec4& u, const Vec6& d,
                              const VehicleMeasurement& m, const InitialCondition& initial,
                              const DivergenceLimits& limits, LogRow& row) {
  { P::kName } -> std::convertible_to<std::string_view>;
  { P::kHelp } -> std::convertible_to<std::string_view>;
  { P::kStateSize } -> std::convertible_to<int>;
  requires P::State::RowsAtCompileTime == P::kStateSize;
  {std::span<const std::string_view>(P::kLogColumns)};
  requires P::kLogColumns.size() <= kMaxPlantLogColumns;
  { plant.StateFrom(initial) } -> std::same_as<typename P::State>;
  { plant.Measure(x) } -> std::same_as<VehicleMeasurement>;
  { plant.PrepareInput(u) } -> std::same_as<typename P::Input>;
  { input.wind } -> std::convertible_to<const Vec3&>;
  plant.Derivative(x, input, d, xdot);
  plant.Derivative(x, m, input, d, xdot);
  { plant.Check(x, limits) } -> std::same_as<Divergence>;
  plant.LogTo(x, input, row);
};

/// A plant whose rotors can saturate: its Input says which rotor commands were clipped.
template <class P>
concept HasRotorSaturation = requires(const typename P::Input& input) {
  { input.saturated[0] } -> std::convertible_to<bool>;
};

/// A plant with a hook after every integration step.
template <class P>
concept HasPostStep = requires(const P& plant, typename P::State& x) {
  plant.PostStep(x);
};

/// A controller: a const configuration (`Config`) and mutable state (integrators, filters).
///  - `Reset()`: back to its state at t = 0.
///  - Sampled timing: `SampledStep(t, Ts, m, ref, out)` evaluates, then advances its own state
///    by one control period.
///  - Continuous timing: `Evaluate(t, m, ref, z, out)` is pure given the committed memories,
///    with the kIntegralStates integral states z supplied by the integrator (their rates in
///    out.integral_rate); `CommitMajorStep(t, out)` advances the memories at major steps.
///  - `out.u` is (u1, u2, u3, u4); `LogTo(out, row)` writes the desired attitude and the
///    controller's own columns (kLogColumns, at most kMaxControllerLogColumns).
template <class C>
concept ControllerModel = requires(C& controller, const C& c, double t, const VehicleMeasurement& m,
                                   const ReferenceSample& ref, typename C::Output& out,
                                   const typename C::Output& cout, const typename C::Integral& z,
                                   LogRow& row) {
  typename C::Config;
  { C::kName } -> std::convertible_to<std::string_view>;
  { C::kHelp } -> std::convertible_to<std::string_view>;
  { C::kIntegralStates } -> std::convertible_to<int>;
  requires C::Integral::RowsAtCompileTime == C::kIntegralStates;
  {std::span<const std::string_view>(C::kLogColumns)};
  requires C::kLogColumns.size() <= kMaxControllerLogColumns;
  { cout.u } -> std::convertible_to<const Vec4&>;
  { cout.integral_rate } -> std::convertible_to<const typename C::Integral&>;
  controller.Reset();
  controller.SampledStep(t, t, m, ref, out);
  c.Evaluate(t, m, ref, z, out);
  controller.CommitMajorStep(t, cout);
  C::LogTo(cout, row);
};

}  // namespace quadsmc
