// Key paths into a scenario table and the `--set` overrides (docs/scenarios.md "Key paths").
#include <algorithm>
#include <charconv>

#include "internal.hpp"

namespace quadsmc::scenario {
namespace detail {
namespace {

bool IsKeyChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

ScenarioError PathError(std::string_view path, const std::string& what) {
  const std::string p(path);
  return ScenarioError("(--set " + p + "): error: key path '" + p + "': " + what, "--set " + p, 0,
                       0, p, "", "");
}

std::string NodeKind(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

std::string ElementNames(const toml::array& a) {
  std::string out;
  for (const toml::node& e : a) {
    const toml::table* t = e.as_table();
    if (t == nullptr) continue;
    const toml::node* n = t->get("name");
    if (n == nullptr) n = t->get("preset");
    if (n == nullptr || !n->is_string()) continue;
    if (!out.empty()) out += ", ";
    out += n->as_string()->get();
  }
  return out.empty() ? std::string("none") : out;
}

// Moves a parsed node of any concrete type into a table slot or an array slot.
void Assign(toml::table& t, const std::string& key, toml::node&& value) {
  std::move(value).visit([&](auto&& v) { t.insert_or_assign(key, std::move(v)); });
}
void Assign(toml::array& a, std::size_t i, toml::node&& value) {
  std::move(value).visit(
      [&](auto&& v) { a.replace(a.cbegin() + static_cast<std::ptrdiff_t>(i), std::move(v)); });
}

// An empty table that remembers the --set argument it comes from, so that an error about a
// table the override creates names that argument, not the scenario file.
toml::table TableFrom(const std::string& source) {
  toml::table parsed = toml::parse("t = {}", std::string_view(source));
  return std::move(*parsed.get("t")->as_table());
}

}  // namespace

std::vector<PathStep> ParsePath(std::string_view path) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  if (path.empty()) throw PathError(path, "empty key path");
  while (i < path.size()) {
    const std::size_t start = i;
    while (i < path.size() && IsKeyChar(path[i])) ++i;
    if (i == start)
      throw PathError(path, "expected a key (letters, digits, '_' or '-') at position " +
                                std::to_string(start + 1));
    steps.emplace_back(std::string(path.substr(start, i - start)));
    while (i < path.size() && path[i] == '[') {
      const std::size_t open = ++i;
      while (i < path.size() && path[i] >= '0' && path[i] <= '9') ++i;
      if (i == open || i >= path.size() || path[i] != ']' || i - open > 6)
        throw PathError(path, "expected an index [0, 1, ...] at position " + std::to_string(open));
      std::size_t index = 0;
      std::from_chars(path.data() + open, path.data() + i, index);
      steps.emplace_back(index);
      ++i;
    }
    if (i < path.size()) {
      if (path[i] != '.' || i + 1 == path.size())
        throw PathError(path, "expected '.' or '[' at position " + std::to_string(i + 1));
      ++i;
    }
  }
  return steps;
}

std::string PathText(const std::vector<PathStep>& steps) {
  std::string out;
  for (const PathStep& s : steps) {
    if (const auto* k = std::get_if<std::string>(&s)) {
      if (!out.empty()) out += '.';
      out += *k;
    } else {
      out += "[" + std::to_string(std::get<std::size_t>(s)) + "]";
    }
  }
  return out;
}

toml::node* FindNamedElement(toml::array& array, std::string_view key) {
  for (toml::node& e : array) {
    toml::table* t = e.as_table();
    if (t == nullptr) continue;
    const toml::node* n = t->get("name");
    if (n == nullptr) n = t->get("preset");
    if (n != nullptr && n->is_string() && n->as_string()->get() == key) return &e;
  }
  return nullptr;
}

const toml::node* LocateNode(const toml::table& root, std::string_view key_path) {
  std::vector<PathStep> steps;
  try {
    steps = ParsePath(key_path);
  } catch (const ScenarioError&) {
    return &root;
  }
  const toml::node* cur = &root;
  for (const PathStep& step : steps) {
    const toml::node* next = nullptr;
    if (const auto* key = std::get_if<std::string>(&step)) {
      if (const toml::table* t = cur->as_table())
        next = t->get(*key);
      else if (const toml::array* a = cur->as_array())
        next = FindNamedElement(const_cast<toml::array&>(*a), *key);
    } else {
      const std::size_t i = std::get<std::size_t>(step);
      if (const toml::array* a = cur->as_array())
        next = a->get(i);
      else if (const toml::table* t = cur->as_table())
        next = t->get(std::to_string(i));
    }
    if (next == nullptr) break;
    cur = next;
  }
  return cur;
}

}  // namespace detail

void ApplyOverride(toml::table& table, std::string_view path, std::string_view value_text) {
  using detail::PathStep;
  const std::vector<PathStep> steps = detail::ParsePath(path);
  const std::string source = "--set " + std::string(path) + "=" + std::string(value_text);

  // The value: a TOML value, or (when it is not one) a plain word taken as a string.
  toml::table parsed;
  bool ok = false;
  if (!detail::PreScan(value_text) && value_text.find('\n') == std::string_view::npos) {
    try {
      parsed = toml::parse("v = " + std::string(value_text), std::string_view(source));
      ok = parsed.size() == 1 && parsed.contains("v");
    } catch (const toml::parse_error&) {
      ok = false;
    }
  }
  if (!ok) {
    const bool word =
        !value_text.empty() && value_text.find_first_not_of(
                                   "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                   "0123456789_.+-/") == std::string_view::npos;
    if (!word)
      throw ScenarioError("(" + source + "): error: " + std::string(path) + ": cannot read '" +
                              std::string(value_text) +
                              "' as a TOML value (quote strings: key=\"text\")",
                          source, 0, 0, std::string(path), std::string(value_text), "a TOML value");
    // A plain word (checked above: no quote or backslash), parsed so it keeps the --set source.
    parsed = toml::parse("v = \"" + std::string(value_text) + "\"", std::string_view(source));
  }
  toml::node& value = *parsed.get("v");

  toml::node* cur = &table;
  std::vector<PathStep> done;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const PathStep& step = steps[s];
    const bool last = s + 1 == steps.size();
    const std::string here = detail::PathText(done);
    done.push_back(step);
    auto fail = [&](const std::string& what) {
      return ScenarioError("(" + source + "): error: " + std::string(path) + ": " + what, source, 0,
                           0, std::string(path), std::string(value_text), "");
    };
    if (const auto* key = std::get_if<std::string>(&step)) {
      if (toml::table* t = cur->as_table()) {
        if (last) {
          detail::Assign(*t, *key, std::move(value));
          return;
        }
        toml::node* next = t->get(*key);
        if (next == nullptr) {
          t->insert(*key, detail::TableFrom(source));
          next = t->get(*key);
        }
        cur = next;
      } else if (toml::array* a = cur->as_array()) {
        // A per-axis array the file (or the effective scenario) writes in full: an axis name is
        // its index, as in a partial override ("beta.z" is "beta[2]").
        const auto axis = std::find(kAxisNames.begin(), kAxisNames.end(), *key);
        if (axis != kAxisNames.end() && a->size() == static_cast<std::size_t>(kNumAxes) &&
            !a->get(0)->is_table()) {
          const auto i = static_cast<std::size_t>(axis - kAxisNames.begin());
          if (last) {
            detail::Assign(*a, i, std::move(value));
            return;
          }
          cur = a->get(i);
          continue;
        }
        toml::node* next = detail::FindNamedElement(*a, *key);
        if (next == nullptr)
          throw fail("'" + here + "' has no element named '" + *key +
                     "' (names: " + detail::ElementNames(*a) + ")");
        if (last) throw fail("cannot replace the whole element '" + *key + "'; set its keys");
        cur = next;
      } else {
        throw fail("'" + here + "' is " + detail::NodeKind(*cur) + ", it has no key '" + *key +
                   "'");
      }
    } else {
      const std::size_t i = std::get<std::size_t>(step);
      if (toml::array* a = cur->as_array()) {
        if (i >= a->size())
          throw fail("index " + std::to_string(i) + " is out of range: '" + here + "' has " +
                     std::to_string(a->size()) + " elements");
        if (last) {
          detail::Assign(*a, i, std::move(value));
          return;
        }
        cur = a->get(i);
      } else if (toml::table* t = cur->as_table()) {
        // Partial override of an array the file does not give: { "2" = value }.
        const std::string k = std::to_string(i);
        if (last) {
          detail::Assign(*t, k, std::move(value));
          return;
        }
        toml::node* next = t->get(k);
        if (next == nullptr) {
          t->insert(k, detail::TableFrom(source));
          next = t->get(k);
        }
        cur = next;
      } else {
        throw fail("'" + here + "' is " + detail::NodeKind(*cur) + ", it cannot be indexed");
      }
    }
  }
}

void ApplyOverrideAssignment(toml::table& table, std::string_view assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    const std::string a(assignment);
    throw ScenarioError("(--set " + a + "): error: expected KEY.PATH=VALUE, got '" + a + "'",
                        "--set " + a, 0, 0, "", a, "KEY.PATH=VALUE");
  }
  ApplyOverride(table, assignment.substr(0, eq), assignment.substr(eq + 1));
}

}  // namespace quadsmc::scenario
