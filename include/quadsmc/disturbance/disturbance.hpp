#pragma once
/// @file External disturbances on the six axes (docs/model.md §10).

#include <limits>
#include <string>
#include <vector>

#include "quadsmc/common/types.hpp"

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

/// DisturbanceSpec::Evaluate for the step loop: built once per run (allocates), then
/// Evaluate returns the same d(t) bit for bit with each distinct sinusoid (same frequency, phase
/// and time origin, e.g. the paper's three translational and three rotational terms) computed once
/// per instant. The start and end times cut the time axis into segments on which the set of
/// active terms is fixed and precomputed: before the first start, Evaluate is one comparison.
/// No allocation.
class DisturbanceEvaluator {
 public:
  DisturbanceEvaluator() = default;
  explicit DisturbanceEvaluator(const DisturbanceSpec& spec);

  Vec6 Evaluate(double t) const;

 private:
  static constexpr std::size_t kMaxWaves = 16;  // per segment; more: one sin per term
  struct Wave {
    double frequency = 0.0, phase = 0.0, start_time = 0.0;
    bool time_shifted = false;
  };
  struct Term {
    int axis = 0;
    int wave = -1;  // index into the segment's waves, -1 for a step
    double amplitude = 0.0;
  };
  struct Segment {
    double from = 0.0;  // the segment is [from, next segment's from)
    std::size_t first_term = 0, term_count = 0, first_wave = 0, wave_count = 0;
  };
  Vec6 EvaluateEveryTerm(double t) const;  // the spec's loop, for t = nan

  DisturbanceSpec spec_;
  std::vector<Segment> segments_;
  std::vector<Term> terms_;   // each segment's active terms, in DisturbanceSpec order
  std::vector<Wave> waves_;   // each segment's distinct sinusoids
  Vec6 zero_ = Vec6::Zero();  // Vec6::Zero() * scale: d(t) when no term is active
};

/// docs/model.md §10: 0.5 sin(0.5 t) on x, y, z and 0.25 cos(pi t) on roll, pitch, yaw, on at 30 s.
DisturbanceSpec PaperDisturbance(bool time_shifted = false, double onset = 30.0);

}  // namespace quadsmc
