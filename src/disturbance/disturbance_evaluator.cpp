// DisturbanceEvaluator: DisturbanceSpec::Evaluate with shared sinusoids and the active
// terms precomputed per time segment.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "quadsmc/disturbance/disturbance.hpp"

namespace quadsmc {

namespace {
// Two sinusoids have the same sin argument bit for bit when these fields are bitwise equal.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

DisturbanceEvaluator::DisturbanceEvaluator(const DisturbanceSpec& spec)
    : spec_(spec), zero_(Vec6::Zero() * spec.scale) {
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
    for (const DisturbanceComponent& c : spec.components) {
      if (!(c.start_time <= from && c.end_time > from)) continue;
      Term term{static_cast<int>(c.axis), -1, c.amplitude};
      if (c.shape == DisturbanceShape::kSinusoid) {
        // The argument is frequency * tau + phase with tau = t or t - start_time (docs/model.md
        // §10).
        const Wave w{c.frequency, c.phase, c.time_shifted ? c.start_time : 0.0, c.time_shifted};
        std::size_t i = seg.first_wave;
        while (i < waves_.size() &&
               !(SameBits(waves_[i].frequency, w.frequency) && SameBits(waves_[i].phase, w.phase) &&
                 waves_[i].time_shifted == w.time_shifted &&
                 SameBits(waves_[i].start_time, w.start_time)))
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

Vec6 DisturbanceEvaluator::Evaluate(double t) const {
  // The segment holding t: the last one starting at or before t (there are a handful).
  const Segment* seg = nullptr;
  for (const Segment& s : segments_) {
    if (!(s.from <= t)) break;
    seg = &s;
  }
  if (seg == nullptr) return std::isnan(t) ? EvaluateEveryTerm(t) : zero_;
  if (seg->term_count == 0) return zero_;
  // The active terms in DisturbanceSpec order, each adding amplitude * sin(...) to its axis:
  // the same operations as DisturbanceSpec::Evaluate, the sine of each distinct wave once.
  if (seg->wave_count > kMaxWaves) return EvaluateEveryTerm(t);
  std::array<double, kMaxWaves> sine;
  for (std::size_t i = 0; i < seg->wave_count; ++i) {
    const Wave& w = waves_[seg->first_wave + i];
    const double tau = w.time_shifted ? t - w.start_time : t;
    sine[i] = std::sin(w.frequency * tau + w.phase);
  }
  Vec6 d = Vec6::Zero();
  for (std::size_t k = 0; k < seg->term_count; ++k) {
    const Term& c = terms_[seg->first_term + k];
    double v = c.amplitude;
    if (c.wave >= 0) v *= sine[static_cast<std::size_t>(c.wave)];
    d[c.axis] += v;
  }
  return d * spec_.scale;
}

Vec6 DisturbanceEvaluator::EvaluateEveryTerm(double t) const { return spec_.Evaluate(t); }

}  // namespace quadsmc
