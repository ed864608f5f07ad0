#pragma once
// The small tuning of the Slurm job tests: cheap enough to fly under the sanitizers.

#include <string>

#include "../sweep/test_helpers.hpp"

namespace quadsmc::tune::test {

/// tests/sweep/data/small.toml (4 s flights, a 12-sample [sweep]) with a [tune] table freeing
/// SOSMC's roll and pitch integral gains, 10 CMA-ES evaluations against the roll RMSE; with
/// `asosmc`, ASOSMC's roll integral gain too (a second tuned controller). Other [tune] keys
/// come as overrides (tune.algorithm="pso", tune.samples=4).
inline std::string SmallTuneText(bool asosmc = false) {
  std::string t = sweep::test::ReadBytes(sweep::test::DataFile("small.toml")) + R"(
[tune]
budget = 10
population = 5
seed = 3

[[tune.gain]]
key = "controllers.sosmc.gamma.roll"
min = 0.01
max = 10.0
scale = "log"

[[tune.gain]]
key = "controllers.sosmc.gamma.pitch"
min = 0.01
max = 10.0
scale = "log"

[[tune.objective]]
metric = "whole.roll.rmse"
)";
  if (asosmc)
    t += R"(
[[tune.gain]]
key = "controllers.asosmc.gamma.roll"
min = 0.01
max = 10.0
)";
  return t;
}

}  // namespace quadsmc::tune::test
