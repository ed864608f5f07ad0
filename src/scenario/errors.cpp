// Scenario error messages and small text helpers (docs/scenarios.md "Errors").
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "internal.hpp"
#include "quadsmc/common/validation.hpp"

namespace quadsmc::scenario {

ScenarioError::ScenarioError(std::string message, std::string source, std::uint32_t line,
                             std::uint32_t column, std::string key_path, std::string value,
                             std::string allowed)
    : std::runtime_error(std::move(message)),
      source_(std::move(source)),
      line_(line),
      column_(column),
      key_path_(std::move(key_path)),
      value_(std::move(value)),
      allowed_(std::move(allowed)) {}

std::string NearestName(std::string_view word, const std::vector<std::string>& candidates) {
  // Levenshtein distance, two rows; keys are short.
  auto distance = [](std::string_view a, std::string_view b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
      }
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string Fnv1a64Hex(std::string_view text) {
  std::uint64_t h = 14695981039346656037ULL;  // FNV-1a 64 offset basis
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;  // FNV-1a 64 prime
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace detail {

namespace {

// Short TOML-like text of a value. Written here rather than with toml::toml_formatter, whose
// column estimate in toml++ 3.3 converts a negative log10 to size_t (undefined behaviour for
// floats below 1 inside arrays; found by fuzz/).
void AppendValue(const toml::node& node, std::string& out, int depth) {
  if (out.size() > 200) return;
  if (const auto* f = node.as_floating_point()) {
    out += FormatDouble(f->get());
  } else if (const auto* i = node.as_integer()) {
    out += std::to_string(i->get());
  } else if (const auto* b = node.as_boolean()) {
    out += b->get() ? "true" : "false";
  } else if (const auto* s = node.as_string()) {
    out += '"';
    for (const char c : s->get()) {
      if (c == '"' || c == '\\') out += '\\';
      if (static_cast<unsigned char>(c) < 0x20)
        out += '?';
      else
        out += c;
    }
    out += '"';
  } else if (const auto* a = node.as_array()) {
    out += '[';
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) out += ", ";
      if (depth > 4) {
        out += "...";
        break;
      }
      AppendValue(*a->get(k), out, depth + 1);
    }
    out += ']';
  } else if (const auto* t = node.as_table()) {
    out += "{ ";
    bool first = true;
    for (const auto& [k, v] : *t) {
      if (!first) out += ", ";
      first = false;
      if (depth > 4) {
        out += "...";
        break;
      }
      out += std::string(k.str()) + " = ";
      AppendValue(v, out, depth + 1);
    }
    out += " }";
  } else {
    std::ostringstream os;
    if (const auto* d = node.as_date())
      os << d->get();
    else if (const auto* tm = node.as_time())
      os << tm->get();
    else if (const auto* dt = node.as_date_time())
      os << dt->get();
    out += os.str();
  }
}

}  // namespace

std::string ValueText(const toml::node& node) {
  std::string s;
  AppendValue(node, s, 0);
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

std::string MessageValueText(const toml::node& node, MessageForm form) {
  if (form == MessageForm::kScenario) return ValueText(node);
  if (const auto* s = node.as_string()) return "\"" + s->get() + "\"";
  if (node.is_array()) return "[...]";
  if (node.is_table()) return "{...}";
  if (node.is_date() || node.is_time() || node.is_date_time()) return "(value)";
  return ValueText(node);
}

ScenarioError MakeError(std::string_view source, const toml::node* where, std::string key_path,
                        std::string value, std::string allowed, std::string_view detail,
                        MessageForm form) {
  std::string src(source);
  std::uint32_t line = 0, column = 0;
  if (where != nullptr) {
    const toml::source_region& r = where->source();
    if (r.path && !r.path->empty()) src = *r.path;
    line = r.begin.line;
    column = r.begin.column;
  }
  std::string msg;
  if (src.rfind("--set", 0) == 0) {
    msg = "(" + src + "): ";
  } else {
    msg = src.empty() ? std::string("scenario") : src;
    if (line > 0) msg += ":" + std::to_string(line) + ":" + std::to_string(column);
    msg += ": ";
  }
  msg += "error: ";
  if (form == MessageForm::kSweep) {
    msg += key_path + " = " + value;
    if (!allowed.empty()) msg += ": must be " + allowed;
    if (!detail.empty()) msg += (allowed.empty() ? ": " : "; ") + std::string(detail);
  } else if (!detail.empty()) {
    msg += key_path.empty() ? std::string(detail) : key_path + ": " + std::string(detail);
  } else {
    msg += key_path + " = " + value + ": must be " + allowed;
  }
  return ScenarioError(std::move(msg), std::move(src), line, column, std::move(key_path),
                       std::move(value), std::move(allowed));
}

}  // namespace detail
}  // namespace quadsmc::scenario
