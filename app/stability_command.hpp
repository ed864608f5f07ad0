#pragma once
/// @file `quadsmc stability FILE [--json]`: the stability analysis of a scenario's controllers
/// (docs/model.md §8; docs/stability.md).

#include <ostream>
#include <vector>

#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/simulation/simulation.hpp"
#include "quadsmc/stability/stability_analysis.hpp"

namespace quadsmc::cli {

/// Runs stability::AnalyzeStability with `options` on the scenario and writes the readable tables
/// (or, with `json`, one JSON document) to `out`. Returns 0. Invalid configurations throw
/// ValidationError (the CLI's top-level handler reports it).
int RunStabilityCommand(const quadsmc::SimulationConfig& sim,
                        const std::vector<quadsmc::AnyControllerConfig>& controllers, bool json,
                        std::ostream& out, const stability::StabilityOptions& options = {});

/// The readable tables of a report (what RunStabilityCommand prints without --json).
void WriteStabilityText(const stability::StabilityReport& report, std::ostream& out);
/// The report as one JSON document (docs/stability.md lists its fields).
void WriteStabilityJson(const stability::StabilityReport& report, std::ostream& out);

}  // namespace quadsmc::cli
