#pragma once
/// @file Fixed-size linear-algebra types used everywhere (no heap in kernels).

#include <Eigen/Core>
#include <array>

namespace quadsmc {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat4 = Eigen::Matrix4d;

/// Index of each of the six controlled degrees of freedom (docs/model.md §5: s1..s6 belong to
/// these).
enum Axis : int { kX = 0, kY = 1, kZ = 2, kRoll = 3, kPitch = 4, kYaw = 5 };
inline constexpr int kNumAxes = 6;
inline constexpr std::array<const char*, kNumAxes> kAxisNames = {"x",    "y",     "z",
                                                                 "roll", "pitch", "yaw"};

/// Per-axis parameters (one value per s_i).
using AxisArray = std::array<double, kNumAxes>;

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace quadsmc
