#include "quadsmc/trajectory/reference.hpp"

#include <cmath>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/math/scalar.hpp"

namespace quadsmc {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

ReferenceSample Sample(const PaperTrajectory& r, double t) {
  // docs/model.md §11: x = A sin(w t), y = A cos(w t), z = H step(t - t_s) (impulse ignored), yaw
  // fixed.
  ReferenceSample s;
  const double w = r.angular_frequency, A = r.amplitude;
  const double sn = math::Sin(w * t), cs = math::Cos(w * t);
  s.position = Vec3(A * sn, A * cs, t >= r.step_time ? r.step_height : 0.0);
  s.velocity = Vec3(A * w * cs, -A * w * sn, 0.0);
  s.acceleration = Vec3(-A * w * w * sn, -A * w * w * cs, 0.0);
  s.yaw = r.yaw;
  return s;
}

ReferenceSample Sample(const HoverReference& r, double /*t*/) {
  ReferenceSample s;
  s.position = r.position;
  s.yaw = r.yaw;
  return s;
}

ReferenceSample Sample(const HelixReference& r, double t) {
  ReferenceSample s;
  const double w = r.angular_frequency, R = r.radius, a = w * t + r.phase;
  const double sn = math::Sin(a), cs = math::Cos(a);
  s.position = r.center + Vec3(R * cs, R * sn, r.climb_rate * t);
  s.velocity = Vec3(-R * w * sn, R * w * cs, r.climb_rate);
  s.acceleration = Vec3(-R * w * w * cs, -R * w * w * sn, 0.0);
  s.yaw = r.yaw;
  return s;
}

ReferenceSample Sample(const FigureEightReference& r, double t) {
  // Gerono lemniscate: x = a sin(w t), y = b sin(w t) cos(w t) = (b/2) sin(2 w t).
  ReferenceSample s;
  const double w = r.angular_frequency, a = r.amplitude_x, b = r.amplitude_y;
  const double s1 = math::Sin(w * t), c1 = math::Cos(w * t);
  const double s2 = math::Sin(2 * w * t), c2 = math::Cos(2 * w * t);
  s.position = r.center + Vec3(a * s1, 0.5 * b * s2, 0.0);
  s.velocity = Vec3(a * w * c1, b * w * c2, 0.0);
  s.acceleration = Vec3(-a * w * w * s1, -2.0 * b * w * w * s2, 0.0);
  s.yaw = r.yaw;
  return s;
}

void RequireFiniteVec(const std::string& field, const Vec3& v) {
  for (int i = 0; i < 3; ++i) RequireFinite(field + "[" + std::to_string(i) + "]", v[i]);
}

}  // namespace

std::vector<std::string> ReferenceKindNames() {
  return {"paper", "hover", "helix", "figure-eight"};
}

std::string ReferenceKindName(const ReferenceSpec& spec) {
  return ReferenceKindNames()[spec.index()];
}

ReferenceSample SampleReference(const ReferenceSpec& spec, double t) {
  return std::visit([t](const auto& r) { return Sample(r, t); }, spec);
}

void ValidateReference(const ReferenceSpec& spec, const std::string& prefix) {
  std::visit(Overloaded{
                 [&](const PaperTrajectory& r) {
                   RequireFinite(prefix + ".amplitude", r.amplitude);
                   RequireFinite(prefix + ".angular_frequency", r.angular_frequency);
                   RequireFinite(prefix + ".step_height", r.step_height);
                   RequireNonNegative(prefix + ".step_time", r.step_time);
                   RequireFinite(prefix + ".yaw", r.yaw);
                 },
                 [&](const HoverReference& r) {
                   RequireFiniteVec(prefix + ".position", r.position);
                   RequireFinite(prefix + ".yaw", r.yaw);
                 },
                 [&](const HelixReference& r) {
                   RequireFiniteVec(prefix + ".center", r.center);
                   RequirePositive(prefix + ".radius", r.radius);
                   RequireFinite(prefix + ".angular_frequency", r.angular_frequency);
                   RequireFinite(prefix + ".climb_rate", r.climb_rate);
                   RequireFinite(prefix + ".phase", r.phase);
                   RequireFinite(prefix + ".yaw", r.yaw);
                 },
                 [&](const FigureEightReference& r) {
                   RequireFiniteVec(prefix + ".center", r.center);
                   RequirePositive(prefix + ".amplitude_x", r.amplitude_x);
                   RequirePositive(prefix + ".amplitude_y", r.amplitude_y);
                   RequireFinite(prefix + ".angular_frequency", r.angular_frequency);
                   RequireFinite(prefix + ".yaw", r.yaw);
                 },
             },
             spec);
}

}  // namespace quadsmc
