#pragma once
/// @file The optimisers of `quadsmc tune`, behind one call: minimise a cost over the unit cube
/// [0, 1]^n with a budget of evaluations (docs/tuning.md "Algorithms").
///
/// The optimisers come from maintained libraries (pagmo for CMA-ES and PSO, NLopt for the local
/// methods); this file only adapts them. Every evaluation goes through the caller's BatchCost,
/// which is where costs are computed in parallel, recorded and replayed on resume: an optimiser
/// with a fixed seed asks for the same points in the same order, so answering its first K
/// requests from a history file reproduces the run exactly.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "quadsmc/tune/spec.hpp"

namespace quadsmc::tune {

/// Costs of a batch of points of [0, 1]^n, in the batch's order. Points of one batch are
/// independent (a CMA-ES generation, a swarm), so the callee may evaluate them in parallel.
using BatchCost = std::function<std::vector<double>(const std::vector<std::vector<double>>&)>;

struct OptimizerSetup {
  Algorithm algorithm = Algorithm::kCmaes;
  std::vector<double> start;  ///< in [0, 1]^n: evaluated first, and the local methods' x0
  std::uint64_t budget = 0;   ///< evaluations the optimiser may ask for (the start included)
  std::uint64_t seed = 0;
  std::uint64_t population = 0;  ///< PopulationOf() of the spec
};

struct OptimizerOutcome {
  std::uint64_t requested = 0;  ///< points asked for (the start included; repeats counted)
  std::string stop;             ///< why it stopped ("budget", or the library's reason)
};

/// Runs the algorithm. The first point it evaluates is `setup.start`. Throws
/// std::invalid_argument for a setup the algorithm cannot run (BOBYQA with one gain, a budget
/// below two populations); exceptions thrown by `cost` propagate.
OptimizerOutcome Minimize(const OptimizerSetup& setup, const BatchCost& cost);

/// The smallest budget `algorithm` can run with for `population` (two generations of a
/// population-based method; 2 for the local methods).
std::uint64_t MinimumBudget(Algorithm algorithm, std::uint64_t population);

/// "pagmo 2.18.0, NLopt 2.7.1": the libraries' versions, for tune.json.
std::string OptimizerLibraries();

}  // namespace quadsmc::tune
