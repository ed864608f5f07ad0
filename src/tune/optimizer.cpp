// The optimisers of `quadsmc tune`: pagmo's CMA-ES and PSO, NLopt's local methods, adapted to
// one call over the unit cube (docs/tuning.md "Algorithms").
#include "quadsmc/tune/optimizer.hpp"

#include <nlopt.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/config.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <exception>
#include <stdexcept>
#include <utility>

#include "quadsmc/common/random.hpp"

namespace quadsmc::tune {
namespace {

using Point = std::vector<double>;

/// The unit cube as a pagmo problem; fitness and batch_fitness call the caller's BatchCost.
struct UnitCubeProblem {
  const BatchCost* cost = nullptr;
  std::size_t dimension = 0;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {(*cost)({x})[0]}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dimension, 0.0), pagmo::vector_double(dimension, 1.0)};
  }
  /// A whole generation at once (pagmo's member_bfe): the points are independent, so the
  /// BatchCost may fly them in parallel.
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    std::vector<Point> points;
    for (std::size_t i = 0; i + dimension <= dvs.size(); i += dimension)
      points.emplace_back(dvs.begin() + static_cast<std::ptrdiff_t>(i),
                          dvs.begin() + static_cast<std::ptrdiff_t>(i + dimension));
    return (*cost)(points);
  }
  bool has_batch_fitness() const { return true; }
  std::string get_name() const { return "quadsmc tuning objective"; }
};

/// pagmo takes 32-bit seeds: one drawn from the tuning's seed, so every algorithm's stream is a
/// function of it alone.
unsigned PagmoSeed(std::uint64_t seed) {
  return static_cast<unsigned>(CounterBits(seed, StreamOfName("tune.pagmo"), 0) >> 32);
}

/// The initial population: the start, then points drawn uniformly from the cube with the
/// project's counter-based stream (not pagmo's), evaluated as one batch.
pagmo::population InitialPopulation(const pagmo::problem& problem, const OptimizerSetup& setup,
                                    const BatchCost& cost) {
  const std::size_t n = setup.start.size();
  std::vector<Point> points{setup.start};
  const std::uint64_t stream = StreamOfName("tune.initial");
  for (std::uint64_t i = 1; i < setup.population; ++i) {
    Point p(n);
    for (std::size_t j = 0; j < n; ++j) p[j] = UnitFromBits(CounterBits(setup.seed, stream, i * n + j));
    points.push_back(std::move(p));
  }
  const std::vector<double> f = cost(points);
  pagmo::population pop(problem);
  for (std::size_t i = 0; i < points.size(); ++i) pop.push_back(points[i], {f[i]});
  return pop;
}

OptimizerOutcome MinimizePagmo(const OptimizerSetup& setup, const BatchCost& cost) {
  const std::size_t n = setup.start.size();
  const unsigned generations =
      static_cast<unsigned>(setup.budget / setup.population - 1);  // the first is the initial one
  pagmo::problem problem{UnitCubeProblem{&cost, n}};
  pagmo::population pop = InitialPopulation(problem, setup, cost);
  if (setup.algorithm == Algorithm::kCmaes) {
    // ftol = xtol = 0: no early stop, so every controller spends the same budget. force_bounds
    // keeps every candidate inside the gains' bounds.
    pagmo::cmaes algo(generations, -1, -1, -1, -1, 0.3, 0.0, 0.0, false, true, PagmoSeed(setup.seed));
    pop = algo.evolve(pop);
  } else {
    pagmo::pso_gen algo(generations, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false,
                        PagmoSeed(setup.seed));
    algo.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
    pop = algo.evolve(pop);
  }
  return {setup.population * (generations + 1ULL), "budget"};
}

nlopt::algorithm NloptAlgorithm(Algorithm a) {
  switch (a) {
    case Algorithm::kCobyla: return nlopt::LN_COBYLA;
    case Algorithm::kBobyqa: return nlopt::LN_BOBYQA;
    default: return nlopt::LN_NELDERMEAD;
  }
}

std::string NloptStop(nlopt::result r) {
  switch (r) {
    case nlopt::MAXEVAL_REACHED: return "budget";
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
    case nlopt::STOPVAL_REACHED: return "converged (NLopt: the step fell to zero)";
    default: return "NLopt result " + std::to_string(static_cast<int>(r));
  }
}

OptimizerOutcome MinimizeNlopt(const OptimizerSetup& setup, const BatchCost& cost) {
  const std::size_t n = setup.start.size();
  OptimizerOutcome out;
  (void)cost({setup.start});  // the start first, as for every algorithm
  out.requested = 1;
  nlopt::opt opt(NloptAlgorithm(setup.algorithm), static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  // A tenth of each gain's range: large enough to leave the start's basin of noise, small enough
  // to stay local.
  opt.set_initial_step(std::vector<double>(n, 0.1));
  // Its own request for the start is answered by the caller's record, not flown again; the
  // budget it is given counts that request, so it never asks for more new points than budget.
  opt.set_maxeval(static_cast<int>(setup.budget));
  struct Data {
    const BatchCost* cost;
    std::uint64_t* requested;
    std::exception_ptr error;
    nlopt::opt* opt;
  } data{&cost, &out.requested, nullptr, &opt};
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* p) -> double {
        auto* d = static_cast<Data*>(p);
        try {
          ++*d->requested;
          return (*d->cost)({x})[0];
        } catch (...) {
          // NLopt's wrapper would replace the exception by forced_stop: keep it, rethrow below.
          d->error = std::current_exception();
          d->opt->force_stop();
          return 0.0;
        }
      },
      &data);
  nlopt::srand(setup.seed);
  std::vector<double> x = setup.start;
  double f = 0.0;
  nlopt::result r = nlopt::FAILURE;
  try {
    r = opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
    if (data.error) std::rethrow_exception(data.error);
    throw;
  } catch (const nlopt::roundoff_limited&) {
    out.stop = "roundoff-limited (NLopt)";
    return out;
  }
  if (data.error) std::rethrow_exception(data.error);
  out.stop = NloptStop(r);
  return out;
}

bool IsPagmo(Algorithm a) { return a == Algorithm::kCmaes || a == Algorithm::kPso; }

}  // namespace

std::uint64_t MinimumBudget(Algorithm algorithm, std::uint64_t population) {
  return IsPagmo(algorithm) ? 2 * population : 2;
}

OptimizerOutcome Minimize(const OptimizerSetup& setup, const BatchCost& cost) {
  if (setup.start.empty()) throw std::invalid_argument("tune: no gain to tune");
  if (setup.algorithm == Algorithm::kBobyqa && setup.start.size() < 2)
    throw std::invalid_argument("tune: bobyqa needs at least two gains");
  if (setup.budget < MinimumBudget(setup.algorithm, setup.population))
    throw std::invalid_argument("tune: a budget of " + std::to_string(setup.budget) +
                                " is below the algorithm's minimum of " +
                                std::to_string(MinimumBudget(setup.algorithm, setup.population)));
  return IsPagmo(setup.algorithm) ? MinimizePagmo(setup, cost) : MinimizeNlopt(setup, cost);
}

std::string OptimizerLibraries() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  return std::string("pagmo ") + PAGMO_VERSION + ", NLopt " + std::to_string(major) + "." +
         std::to_string(minor) + "." + std::to_string(bugfix);
}

}  // namespace quadsmc::tune
