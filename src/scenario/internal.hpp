#pragma once
/// @file Helpers shared by the scenario loader, writer and override code (not installed).

#include <toml++/toml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "quadsmc/scenario/scenario.hpp"

namespace quadsmc::scenario::detail {

/// A problem found by the pre-scan, at a byte offset of the text.
struct ScanProblem {
  std::size_t offset = 0;
  std::uint32_t line = 1, column = 1;
  std::string message;
};

/// First byte sequence the scenario format rejects before toml++ sees it, if any.
std::optional<ScanProblem> PreScan(std::string_view text);

/// One step of a key path: a key, or an index into an array.
using PathStep = std::variant<std::string, std::size_t>;

/// Parses "a.b[2].c" into steps; throws ScenarioError (naming `path`) when malformed.
std::vector<PathStep> ParsePath(std::string_view path);

/// The text of a path's steps: {"a", 2, "b"} -> "a[2].b".
std::string PathText(const std::vector<PathStep>& steps);

/// Finds the node a key path names (array-of-table elements selected by name, as in
/// ApplyOverride); when it does not exist, the deepest existing ancestor. Never null for a
/// valid root.
const toml::node* LocateNode(const toml::table& root, std::string_view key_path);

/// The element of an array of tables whose "name" (or, without one, "preset") is `key`.
toml::node* FindNamedElement(toml::array& array, std::string_view key);

/// A node's value as short TOML text for messages ("0.07", "\"ode3\"", "[1, 2]").
std::string ValueText(const toml::node& node);

/// How an error message shows the value and the detail: the scenario's messages and those of
/// the [sweep] table read alike except here.
enum class MessageForm {
  /// "KEY = VALUE: must be ALLOWED", or "KEY: DETAIL" when there is a detail; values in full
  /// (ValueText).
  kScenario,
  /// "KEY = VALUE: must be ALLOWED; DETAIL", each of the last two parts when given; arrays and
  /// tables shown as [...] and {...}.
  kSweep,
};

/// A node's value as message text in `form`.
std::string MessageValueText(const toml::node& node, MessageForm form);

/// "FILE:LINE:COLUMN: error: ..." for a node with a source ("(--set ...): error: ..." for a
/// value given by --set), "FILE: error: ..." without; the rest as `form` says.
ScenarioError MakeError(std::string_view source, const toml::node* where, std::string key_path,
                        std::string value, std::string allowed, std::string_view detail = {},
                        MessageForm form = MessageForm::kScenario);

}  // namespace quadsmc::scenario::detail
