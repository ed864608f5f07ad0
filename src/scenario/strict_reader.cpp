#include "strict_reader.hpp"

#include <cmath>

namespace quadsmc::scenario::detail {
namespace {

const toml::table& EmptyTable() {
  static const toml::table empty;
  return empty;
}

}  // namespace

std::string StrictReader::Key(std::string_view k) const {
  return path_.empty() ? std::string(k) : path_ + "." + std::string(k);
}

const toml::node* StrictReader::Get(std::string_view k) {
  known_.emplace_back(k);
  return t_.get(k);
}

void StrictReader::Fail(const toml::node* where, const std::string& key, std::string value,
                        std::string allowed, std::string_view detail) const {
  throw MakeError(source_, where != nullptr ? where : &t_, key, std::move(value),
                  std::move(allowed), detail, form_);
}

void StrictReader::FailAt(const toml::node* n, std::string_view k, const std::string& allowed,
                          std::string_view detail) const {
  Fail(n, Key(k), n != nullptr ? Text(*n) : "(missing)", allowed, detail);
}

void StrictReader::RejectIndexed(const toml::node& n, const std::string& key,
                                 const std::string& allowed) const {
  const toml::table* t = n.as_table();
  if (t == nullptr || t->empty()) return;
  const auto first = t->begin();
  const std::string k(first->first.str());
  const toml::node& value = first->second;
  const bool index = std::all_of(k.begin(), k.end(), [](char c) { return c >= '0' && c <= '9'; });
  Fail(&value, key + (index ? "[" + k + "]" : "." + k), Text(value), "",
       key + " takes a single value (" + allowed + "), not " + (index ? "an array" : "a table") +
           " (did you mean '" + key + "'?)");
}

double StrictReader::NumberOf(const toml::node& n, const std::string& key, NumberDomain d) const {
  double v = 0.0;
  if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    RejectIndexed(n, key, "a number, " + d.Describe());
    Fail(&n, key, Text(n), "a number (" + d.Describe() + ")");
  }
  if (!d.Contains(v)) Fail(&n, key, Text(n), d.Describe());
  return v;
}

double StrictReader::Number(std::string_view k, double def, NumberDomain d) {
  const toml::node* n = Get(k);
  return n == nullptr ? def : NumberOf(*n, Key(k), d);
}

std::optional<double> StrictReader::OptionalNumber(std::string_view k, NumberDomain d) {
  const toml::node* n = Get(k);
  if (n == nullptr) return std::nullopt;
  return NumberOf(*n, Key(k), d);
}

double StrictReader::RequiredNumber(std::string_view k, const std::string& allowed,
                                    std::string_view missing) {
  const toml::node* n = Get(k);
  if (n == nullptr) FailAt(n, k, allowed, missing);
  double v = 0.0;
  if (const auto* f = n->as_floating_point())
    v = f->get();
  else if (const auto* i = n->as_integer())
    v = static_cast<double>(i->get());
  else
    FailAt(n, k, allowed);
  if (!std::isfinite(v)) FailAt(n, k, allowed);
  return v;
}

std::int64_t StrictReader::Integer(std::string_view k, std::int64_t def, std::int64_t lo,
                                   std::int64_t hi, const std::string& note) {
  const toml::node* n = Get(k);
  if (n == nullptr) return def;
  const std::string allowed =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]" + note;
  RejectIndexed(*n, Key(k), allowed);
  const auto* i = n->as_integer();
  if (i == nullptr || i->get() < lo || i->get() > hi) FailAt(n, k, allowed);
  return i->get();
}

bool StrictReader::Bool(std::string_view k, bool def) {
  const toml::node* n = Get(k);
  if (n == nullptr) return def;
  RejectIndexed(*n, Key(k), "true or false");
  if (!n->is_boolean()) FailAt(n, k, "true or false");
  return n->as_boolean()->get();
}

std::string StrictReader::String(std::string_view k, std::string def) {
  const toml::node* n = Get(k);
  if (n == nullptr) return def;
  RejectIndexed(*n, Key(k), "a string");
  if (!n->is_string()) FailAt(n, k, "a string");
  return n->as_string()->get();
}

std::string StrictReader::RequiredString(std::string_view k) {
  const toml::node* n = Get(k);
  if (n == nullptr || !n->is_string()) FailAt(n, k, "a string");
  return n->as_string()->get();
}

std::string StrictReader::Choice(std::string_view k, std::string def,
                                 const std::vector<std::string>& allowed) {
  const toml::node* n = Get(k);
  if (n == nullptr) return def;
  std::string list;
  for (std::size_t i = 0; i < allowed.size(); ++i)
    list += (i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ") + ("\"" + allowed[i] + "\"");
  RejectIndexed(*n, Key(k), list);
  if (!n->is_string()) FailAt(n, k, list);
  const std::string v = n->as_string()->get();
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    const std::string near = NearestName(v, allowed);
    FailAt(n, k, list + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
  }
  return v;
}

AxisArray StrictReader::Axes(std::string_view k, const AxisArray& def, NumberDomain d) {
  const toml::node* n = Get(k);
  if (n == nullptr) return def;
  if (!n->is_table()) return Numbers<kNumAxes>(k, def, d);
  AxisArray out = def;
  const std::string key = Key(k);
  for (const auto& [name, value] : *n->as_table()) {
    const std::string_view s = name.str();
    std::optional<int> axis;
    if (auto a = EnumFromName<Axis>(s))
      axis = static_cast<int>(*a);
    else if (s.size() == 1 && s[0] >= '0' && s[0] <= '5')
      axis = s[0] - '0';
    if (!axis)
      Fail(&value, key + "." + std::string(s), Text(value), "",
           "unknown axis '" + std::string(s) +
               "' in a per-axis override (use x, y, z, roll, pitch, yaw or 0..5)");
    out[static_cast<std::size_t>(*axis)] =
        NumberOf(value, key + "[" + std::to_string(*axis) + "]", d);
  }
  return out;
}

Vec3 StrictReader::Vector3(std::string_view k, const Vec3& def, NumberDomain d) {
  const auto a = Numbers<3>(k, {def.x(), def.y(), def.z()}, d);
  return {a[0], a[1], a[2]};
}

StrictReader StrictReader::Sub(std::string_view k) {
  const toml::node* n = Get(k);
  if (n == nullptr) return StrictReader(EmptyTable(), Key(k), source_, form_);
  if (!n->is_table()) FailAt(n, k, "a table");
  return StrictReader(*n->as_table(), Key(k), source_, form_);
}

const toml::array* StrictReader::TableArray(std::string_view k) {
  const toml::node* n = Get(k);
  if (n == nullptr) return nullptr;
  const auto* a = n->as_array();
  if (a == nullptr || (!a->empty() && !a->is_array_of_tables()))
    FailAt(n, k, "an array of tables ([[" + Key(k) + "]])");
  return a;
}

void StrictReader::Finish() const {
  for (const auto& [name, value] : t_) {
    const std::string k(name.str());
    if (std::find(known_.begin(), known_.end(), k) != known_.end()) continue;
    const std::string near = NearestName(k, known_);
    std::string detail = "unknown key";
    if (!near.empty()) detail += " (did you mean '" + Key(near) + "'?)";
    std::vector<std::string> sorted = known_;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    std::string list;
    for (const std::string& s : sorted) list += (list.empty() ? "" : ", ") + s;
    detail += "; allowed here: " + list;
    Fail(&value, Key(k), Text(value), "", detail);
  }
}

}  // namespace quadsmc::scenario::detail
