#pragma once
/// @file External disturbances on the six axes (docs/model.md §10).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "quadsmc/common/types.hpp"
#include "quadsmc/math/scalar.hpp"

namespace quadsmc {

enum class DisturbanceShape {
  kSinusoid,  ///< amplitude sin(frequency * t' + phase), t' = t or t - start_time
  kStep,      ///< amplitude
};

/// One additive term on one axis, active for start_time <= t < end_time.
/// Units: m/s^2 (x, y, z) and rad/s^2 (attitude) in acceleration mode; N and N m in
/// generalized-force mode (ModelOptions::disturbance_mode, docs/model.md §13 item 15).
struct DisturbanceComponent {
  Axis axis = kX;
  DisturbanceShape shape = DisturbanceShape::kSinusoid;
  double amplitude = 0.0;
  double frequency = 1.0;                                     ///< [rad/s], sinusoid only
  double phase = 0.0;                                         ///< [rad], sinusoid only
  double start_time = 0.0;                                    ///< [s]
  double end_time = std::numeric_limits<double>::infinity();  ///< [s]
  /// false: gated, sin(w t + phase) H(t - t0) (default, docs/model.md §10); true: sin(w (t - t0) +
  /// phase).
  bool time_shifted = false;
};

struct DisturbanceSpec {
  std::vector<DisturbanceComponent> components;
  double scale =
      1.0;  ///< multiplies every component (docs/model.md §13 item 17: user sign or scale)

  /// d(t) on the six axes. Pure, no allocation.
  Vec6 Evaluate(double t) const;
  /// Earliest start time of a non-zero component; +inf when there is none.
  double OnsetTime() const;
  /// Throws ValidationError naming "disturbance.components[i].field".
  void Validate() const;
};

namespace detail {
/// Two doubles are the same bit for bit (a sinusoid's argument is then the same too).
inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace detail

/// amplitude sin(w tau + phase) from sin(w tau), cos(w tau) and the phase's sine and cosine:
/// the angle-addition form that DisturbanceSpec::Evaluate and every evaluator use, so the sine
/// of w tau is shared by every term (and every lane) with that frequency and time origin.
template <class T>
inline T SinusoidTerm(const T& amplitude, double sin_wt, double cos_wt, const T& sin_phase,
                      const T& cos_phase) {
  return amplitude * (sin_wt * cos_phase + cos_wt * sin_phase);
}

/// DisturbanceSpec::Evaluate for the step loop, for scalar T (double, or a SIMD batch with one
/// spec per lane): built once per run (allocates), then Evaluate returns the same d(t) bit for
/// bit with the sine and cosine of each distinct w tau (same frequency and time origin, e.g. the
/// paper's translational and rotational terms) computed once per instant. The start and end
/// times cut the time axis into segments on which the set of active terms is fixed and
/// precomputed: before the first start, Evaluate is one comparison. No allocation.
///
/// The lanes' specs must share their structure (Compatible): the same components with the same
/// axes, shapes, frequencies, start and end times and time origins; amplitudes, phases and the
/// scale are per lane.
template <class T>
class DisturbanceEvaluatorT {
 public:
  using Value = std::conditional_t<std::is_same_v<T, double>, Vec6, std::array<T, kNumAxes>>;

  DisturbanceEvaluatorT() {
    zero_ = Value{};
    for (int i = 0; i < kNumAxes; ++i) zero_[i] = T(0.0);
  }
  /// One spec per lane (math::kLanes<T> of them), Compatible with the first.
  explicit DisturbanceEvaluatorT(const DisturbanceSpec* specs);
  explicit DisturbanceEvaluatorT(const DisturbanceSpec& spec) requires std::is_same_v<T, double>
      : DisturbanceEvaluatorT(&spec) {}

  /// Whether two specs may fly in lanes of one evaluator.
  static bool Compatible(const DisturbanceSpec& a, const DisturbanceSpec& b);

  Value Evaluate(double t) const;

 private:
  static constexpr std::size_t kMaxWaves = 16;  // per segment; more: the spec's own loop
  struct Wave {
    double frequency = 0.0, start_time = 0.0;
    bool time_shifted = false;
  };
  struct Term {
    int axis = 0;
    int wave = -1;  // index into the segment's waves, -1 for a step
    T amplitude = T(0.0), sin_phase = T(0.0), cos_phase = T(1.0);
  };
  struct Segment {
    double from = 0.0;  // the segment is [from, next segment's from)
    std::size_t first_term = 0, term_count = 0, first_wave = 0, wave_count = 0;
  };
  Value EvaluateEveryTerm(double t) const;  // the specs' loop, for t = nan

  std::vector<DisturbanceSpec> specs_;  // one per lane
  std::vector<Segment> segments_;
  std::vector<Term> terms_;  // each segment's active terms, in DisturbanceSpec order
  std::vector<Wave> waves_;  // each segment's distinct (frequency, time origin)
  T scale_ = T(1.0);
  Value zero_;  // 0 * scale: d(t) when no term is active
};
using DisturbanceEvaluator = DisturbanceEvaluatorT<double>;

/// docs/model.md §10: 0.5 sin(0.5 t) on x, y, z and 0.25 cos(pi t) on roll, pitch, yaw, on at 30 s.
DisturbanceSpec PaperDisturbance(bool time_shifted = false, double onset = 30.0);

// DisturbanceEvaluatorT: DisturbanceSpec::Evaluate with shared sinusoids and the active terms
// precomputed per time segment.

template <class T>
bool DisturbanceEvaluatorT<T>::Compatible(const DisturbanceSpec& a, const DisturbanceSpec& b) {
  if (a.components.size() != b.components.size()) return false;
  for (std::size_t i = 0; i < a.components.size(); ++i) {
    const DisturbanceComponent &x = a.components[i], &y = b.components[i];
    if (x.axis != y.axis || x.shape != y.shape || x.time_shifted != y.time_shifted ||
        !detail::SameBits(x.frequency, y.frequency) ||
        !detail::SameBits(x.start_time, y.start_time) || !detail::SameBits(x.end_time, y.end_time))
      return false;
  }
  return true;
}

template <class T>
DisturbanceEvaluatorT<T>::DisturbanceEvaluatorT(const DisturbanceSpec* specs)
    : specs_(specs, specs + math::kLanes<T>) {
  const DisturbanceSpec& spec = specs_[0];
  for (int l = 0; l < math::kLanes<T>; ++l) math::SetLane(scale_, l, specs_[l].scale);
  for (int i = 0; i < kNumAxes; ++i) zero_[i] = T(0.0) * scale_;
  // Every start and end time is a breakpoint; on [b_i, b_{i+1}) a component is active exactly
  // when start <= b_i and end > b_i (docs/model.md §10 gate start <= t < end).
  std::vector<double> breakpoints;
  for (const DisturbanceComponent& c : spec.components) {
    breakpoints.push_back(c.start_time);
    breakpoints.push_back(c.end_time);
  }
  std::sort(breakpoints.begin(), breakpoints.end());
  breakpoints.erase(std::unique(breakpoints.begin(), breakpoints.end()), breakpoints.end());
  for (double from : breakpoints) {
    Segment seg;
    seg.from = from;
    seg.first_term = terms_.size();
    seg.first_wave = waves_.size();
    for (std::size_t k = 0; k < spec.components.size(); ++k) {
      const DisturbanceComponent& c = spec.components[k];
      if (!(c.start_time <= from && c.end_time > from)) continue;
      Term term;
      term.axis = static_cast<int>(c.axis);
      for (int l = 0; l < math::kLanes<T>; ++l) {
        const DisturbanceComponent& cl = specs_[l].components[k];
        double s = 0.0, co = 1.0;
        math::SinCos(cl.phase, s, co);
        math::SetLane(term.amplitude, l, cl.amplitude);
        math::SetLane(term.sin_phase, l, s);
        math::SetLane(term.cos_phase, l, co);
      }
      if (c.shape == DisturbanceShape::kSinusoid) {
        // The argument is frequency * tau + phase with tau = t or t - start_time (docs/model.md
        // §10); the phase enters through its sine and cosine (SinusoidTerm).
        const Wave w{c.frequency, c.time_shifted ? c.start_time : 0.0, c.time_shifted};
        std::size_t i = seg.first_wave;
        while (i < waves_.size() && !(detail::SameBits(waves_[i].frequency, w.frequency) &&
                                      waves_[i].time_shifted == w.time_shifted &&
                                      detail::SameBits(waves_[i].start_time, w.start_time)))
          ++i;
        if (i == waves_.size()) waves_.push_back(w);
        term.wave = static_cast<int>(i - seg.first_wave);
      }
      terms_.push_back(term);
    }
    seg.term_count = terms_.size() - seg.first_term;
    seg.wave_count = waves_.size() - seg.first_wave;
    segments_.push_back(seg);
  }
}

template <class T>
typename DisturbanceEvaluatorT<T>::Value DisturbanceEvaluatorT<T>::Evaluate(double t) const {
  // The segment holding t: the last one starting at or before t (there are a handful).
  const Segment* seg = nullptr;
  for (const Segment& s : segments_) {
    if (!(s.from <= t)) break;
    seg = &s;
  }
  if (seg == nullptr) return std::isnan(t) ? EvaluateEveryTerm(t) : zero_;
  if (seg->term_count == 0) return zero_;
  // The active terms in DisturbanceSpec order, each adding its value to its axis: the same
  // operations as DisturbanceSpec::Evaluate, the sine and cosine of each distinct w tau once.
  if (seg->wave_count > kMaxWaves) return EvaluateEveryTerm(t);
  std::array<double, kMaxWaves> sine, cosine;
  for (std::size_t i = 0; i < seg->wave_count; ++i) {
    const Wave& w = waves_[seg->first_wave + i];
    const double tau = w.time_shifted ? t - w.start_time : t;
    math::SinCos(w.frequency * tau, sine[i], cosine[i]);
  }
  std::array<T, kNumAxes> d;
  for (int i = 0; i < kNumAxes; ++i) d[i] = T(0.0);
  for (std::size_t k = 0; k < seg->term_count; ++k) {
    const Term& c = terms_[seg->first_term + k];
    if (c.wave >= 0) {
      const auto w = static_cast<std::size_t>(c.wave);
      d[c.axis] += SinusoidTerm(c.amplitude, sine[w], cosine[w], c.sin_phase, c.cos_phase);
    } else {
      d[c.axis] += c.amplitude;
    }
  }
  Value out;
  for (int i = 0; i < kNumAxes; ++i) out[i] = d[i] * scale_;
  return out;
}

template <class T>
typename DisturbanceEvaluatorT<T>::Value DisturbanceEvaluatorT<T>::EvaluateEveryTerm(
    double t) const {
  Value out;
  for (int l = 0; l < math::kLanes<T>; ++l) {
    const Vec6 d = specs_[l].Evaluate(t);
    for (int i = 0; i < kNumAxes; ++i) math::SetLane(out[i], l, d[i]);
  }
  return out;
}

}  // namespace quadsmc
