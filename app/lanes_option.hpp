#pragma once
/// @file --lanes of `quadsmc sweep` and `quadsmc tune`: how many flights a batch of SIMD lanes
/// holds (docs/sweeps.md, "Lanes"). It changes no result.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace quadsmc::cli {

/// Adds --lanes (auto, 1, 2, 4 or 8; default auto) to `command`, read into `text`; `flights`
/// names what a batch holds ("flights", "a candidate's samples").
void AddLanesOption(CLI::App& command, std::string& text, const std::string& flights);

/// The lane count of a --lanes value: 0 for auto, nullopt for a value out of the set.
std::optional<int> ParseLanesOption(const std::string& text);

/// The message for a value out of the set.
std::string BadLanesMessage(const std::string& text);

}  // namespace quadsmc::cli
