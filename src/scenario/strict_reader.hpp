#pragma once
/// @file The one strict reader of TOML tables (not installed): the scenario loader and the
/// `[sweep]` spec (src/sweep) read every table through it, so typed getters, number domains,
/// the rejection of unknown keys and the form of the messages are written once.

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "internal.hpp"
#include "quadsmc/common/types.hpp"
#include "quadsmc/scenario/names.hpp"
#include "quadsmc/scenario/number_domain.hpp"

namespace quadsmc::scenario::detail {

/// One key of a table, declared once: its name, the member of T it sets (which keeps its value
/// when the key is absent) and, for numbers, the domain every number must lie in. What a
/// member's type accepts follows from the type: StrictReader::Read.
template <class T, class M>
struct Field {
  std::string_view key;
  M T::*member;
  NumberDomain domain = {NumberDomain::kFinite};
};
// Deduction guides: clang before 17 does not deduce an aggregate's template arguments (P1816).
template <class T, class M>
Field(std::string_view, M T::*) -> Field<T, M>;
template <class T, class M>
Field(std::string_view, M T::*, NumberDomain) -> Field<T, M>;

/// Reads one table; remembers every key it was asked for, so Finish() can reject the keys
/// nobody asked for (with the nearest known key as a suggestion). Every failure throws a
/// ScenarioError in the reader's MessageForm.
class StrictReader {
 public:
  StrictReader(const toml::table& table, std::string path, std::string_view source,
               MessageForm form = MessageForm::kScenario)
      : t_(table), path_(std::move(path)), source_(source), form_(form) {}

  const toml::table& table() const { return t_; }
  std::string_view source() const { return source_; }
  MessageForm form() const { return form_; }
  const std::string& path() const { return path_; }
  void set_path(std::string path) { path_ = std::move(path); }
  /// The key path of key `k` of this table ("vehicle.mass"; "name" at the root).
  std::string Key(std::string_view k) const;

  /// The node of key `k` (nullptr when absent); `k` becomes a known key.
  const toml::node* Get(std::string_view k);
  bool Has(std::string_view k) const { return t_.contains(k); }

  /// A node's value as message text, in the reader's form.
  std::string Text(const toml::node& n) const { return MessageValueText(n, form_); }

  [[noreturn]] void Fail(const toml::node* where, const std::string& key, std::string value,
                         std::string allowed, std::string_view detail = {}) const;
  /// Fails at key `k` of this table with node `n`'s value, or "(missing)" when `n` is null.
  [[noreturn]] void FailAt(const toml::node* n, std::string_view k, const std::string& allowed,
                           std::string_view detail = {}) const;

  /// Fails when `n`, the value of a key that takes one value (`allowed`), is a non-empty table:
  /// what `--set key[0]=v` or `--set key.x=v` makes of such a key. Returns otherwise.
  void RejectIndexed(const toml::node& n, const std::string& key, const std::string& allowed) const;

  double NumberOf(const toml::node& n, const std::string& key, NumberDomain d) const;
  double Number(std::string_view k, double def, NumberDomain d);
  std::optional<double> OptionalNumber(std::string_view k, NumberDomain d);
  /// A finite number that must be given; `allowed` says what it must be (also for a value of
  /// the wrong type), `missing` is the detail when the key is absent.
  double RequiredNumber(std::string_view k, const std::string& allowed, std::string_view missing);
  /// An integer in [lo, hi]; `note` follows the range in the message.
  std::int64_t Integer(std::string_view k, std::int64_t def, std::int64_t lo, std::int64_t hi,
                       const std::string& note = {});
  bool Bool(std::string_view k, bool def);
  std::string String(std::string_view k, std::string def);
  /// A string that must be given.
  std::string RequiredString(std::string_view k);
  /// A string from a fixed list (preset names).
  std::string Choice(std::string_view k, std::string def, const std::vector<std::string>& allowed);

  template <class E>
  E Enum(std::string_view k, E def) {
    const toml::node* n = Get(k);
    if (n == nullptr) return def;
    const std::string allowed = EnumAllowed<E>();
    RejectIndexed(*n, Key(k), allowed);
    if (!n->is_string()) Fail(n, Key(k), Text(*n), allowed);
    const std::string v = n->as_string()->get();
    if (auto e = EnumFromName<E>(v)) return *e;
    std::vector<std::string> names;
    for (const auto& e : EnumTable<E>()) names.emplace_back(e.name);
    const std::string near = NearestName(v, names);
    Fail(n, Key(k), Text(*n), allowed + (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
  }

  /// A fixed-length array of numbers.
  template <std::size_t N>
  std::array<double, N> Numbers(std::string_view k, const std::array<double, N>& def,
                                NumberDomain d) {
    const toml::node* n = Get(k);
    if (n == nullptr) return def;
    const std::string key = Key(k);
    const auto* a = n->as_array();
    const std::string allowed =
        "an array of " + std::to_string(N) + " numbers, each " + d.Describe();
    if (a == nullptr || a->size() != N) Fail(n, key, Text(*n), allowed);
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i)
      out[i] = NumberOf(*a->get(i), key + "[" + std::to_string(i) + "]", d);
    return out;
  }

  /// A per-axis array: in full ([6 numbers]) or partial over `def` ({ z = 12.0 } or { 2 = 12.0 }).
  AxisArray Axes(std::string_view k, const AxisArray& def, NumberDomain d);
  Vec3 Vector3(std::string_view k, const Vec3& def, NumberDomain d);

  /// The value of key `k` into `v` (kept when absent), as `v`'s type reads: a number in `d`, a
  /// per-axis array or a 3-vector of numbers in `d`, a boolean, a string, an enum's name.
  void Read(std::string_view k, double& v, NumberDomain d) { v = Number(k, v, d); }
  void Read(std::string_view k, AxisArray& v, NumberDomain d) { v = Axes(k, v, d); }
  void Read(std::string_view k, Vec3& v, NumberDomain d) { v = Vector3(k, v, d); }
  void Read(std::string_view k, bool& v, NumberDomain) { v = Bool(k, v); }
  /// An integer in the domain's [lo, hi] (a closed domain).
  void Read(std::string_view k, int& v, NumberDomain d) {
    v = static_cast<int>(Integer(k, v, static_cast<std::int64_t>(d.lo),
                                 static_cast<std::int64_t>(d.hi)));
  }
  /// A seed: any integer TOML holds from 0 up (a TOML integer is a signed 64-bit one).
  void Read(std::string_view k, std::uint64_t& v, NumberDomain) {
    v = static_cast<std::uint64_t>(
        Integer(k, static_cast<std::int64_t>(v), 0, std::numeric_limits<std::int64_t>::max()));
  }
  void Read(std::string_view k, std::string& v, NumberDomain) { v = String(k, v); }
  template <class E>
  requires std::is_enum_v<E>
  void Read(std::string_view k, E& v, NumberDomain) { v = Enum(k, v); }

  /// Reads each field into `object`, in the order given (the order errors are found in).
  template <class T, class... M>
  void Fields(T& object, const Field<T, M>&... fields) {
    (Read(fields.key, object.*fields.member, fields.domain), ...);
  }

  /// A sub-table (an empty one when absent), read in the same form.
  StrictReader Sub(std::string_view k);
  /// An array of tables; nullptr when absent.
  const toml::array* TableArray(std::string_view k);

  /// Rejects every key of the table that no getter asked for.
  void Finish() const;

 private:
  const toml::table& t_;
  std::string path_;
  std::string_view source_;
  MessageForm form_;
  std::vector<std::string> known_;
};

}  // namespace quadsmc::scenario::detail
