#pragma once
// The tuning tests' [tune] table and the Slurm job tests' small tuning: 4 s flights, cheap
// under the sanitizers.

#include <string>

#include "../sweep/test_helpers.hpp"

namespace quadsmc::tune::test {

/// SOSMC's attitude integral gains for roll and pitch, on a log scale, against the attitude
/// RMSE: a [tune] table, `extra` holding more of its keys.
inline std::string TuneTable(const std::string& extra = "") {
  return R"(
[tune]
algorithm = "cmaes"
budget = 10
population = 5
seed = 3
)" + extra + R"(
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

[[tune.objective]]
metric = "whole.pitch.rmse"
weight = 1.0
)";
}

/// tests/sweep/data/small.toml (4 s flights, a 12-sample [sweep]) with that table; with
/// `asosmc`, ASOSMC's roll integral gain too (a second tuned controller). Other [tune] keys come
/// as overrides (tune.algorithm="pso", tune.samples=4).
inline std::string SmallTuneText(bool asosmc = false) {
  return sweep::test::ReadBytes(sweep::test::DataFile("small.toml")) + TuneTable() +
         (asosmc ? R"(
[[tune.gain]]
key = "controllers.asosmc.gamma.roll"
min = 0.01
max = 10.0
)"
                 : "");
}

}  // namespace quadsmc::tune::test
