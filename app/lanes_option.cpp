#include "lanes_option.hpp"

namespace quadsmc::cli {

void AddLanesOption(CLI::App& command, std::string& text, const std::string& flights) {
  command
      .add_option("--lanes", text,
                  flights + " a batch of SIMD lanes holds: auto (the widest this CPU runs), 1 "
                            "(each flight alone), 2, 4 or 8; the outputs are the same bytes for "
                            "every value")
      ->default_str("auto");
}

std::optional<int> ParseLanesOption(const std::string& text) {
  if (text == "auto") return 0;
  for (int n : {1, 2, 4, 8})
    if (text == std::to_string(n)) return n;
  return std::nullopt;
}

std::string BadLanesMessage(const std::string& text) {
  return "--lanes " + text + ": expected auto, 1, 2, 4 or 8";
}

}  // namespace quadsmc::cli
