#pragma once
/// @file One logged instant of a run: a plain fixed-size record (no allocation per row).

#include <array>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quadsmc {

/// Room in a LogRow for the columns a controller or a plant defines for itself. Never zero: an
/// empty std::array is one byte, which would leave padding in the row, and logs are compared
/// bit for bit as whole rows.
inline constexpr int kMaxControllerLogColumns = 24;
inline constexpr int kMaxPlantLogColumns = 8;

/// Everything recorded at a major step t_k (docs/model.md §14 step 8). The inputs u are those
/// applied from t_k on; errors are actual - reference (yaw error wrapped to [-pi, pi)). The
/// fields up to `rotor_speeds` and `disturbance` mean the same for every plant and controller;
/// `controller` and `plant` hold the columns each declares (their names: LogLayout).
struct LogRow {
  double t = 0.0;                         ///< [s]
  std::array<double, 3> position{};       ///< x, y, z [m]
  std::array<double, 3> euler{};          ///< phi, theta, psi [rad]
  std::array<double, 3> velocity{};       ///< [m/s]
  std::array<double, 3> euler_rates{};    ///< phi', theta', psi' [rad/s]
  std::array<double, 3> ref_position{};   ///< x_d, y_d, z_d [m]
  std::array<double, 3> ref_velocity{};   ///< [m/s]
  std::array<double, 3> desired_euler{};  ///< phi_d, theta_d, psi_d [rad]
  std::array<double, 6> error{};          ///< e_x, e_y, e_z [m], e_phi, e_theta, e_psi [rad]
  std::array<double, 4> u{};              ///< u1..u3 [N], u4 [N m]
  std::array<double, 4> rotor_speeds{};   ///< w1..w4 [rad/s]
  std::array<double, kMaxControllerLogColumns> controller{};  ///< the controller's own columns
  std::array<double, 6> disturbance{};              ///< d(t) as configured (docs/model.md §10)
  std::array<double, kMaxPlantLogColumns> plant{};  ///< the plant's own columns
  std::array<double, 3> wind{};                     ///< wind velocity, world frame [m/s]
  /// What the controller saw (sensor noise and delay): x y z phi theta psi vx vy vz p q r.
  std::array<double, 12> sensed{};
};

static_assert(sizeof(LogRow) == sizeof(double) * (1 + 3 * 7 + 6 + 4 + 4 + 6 +
                                                  kMaxControllerLogColumns + kMaxPlantLogColumns +
                                                  3 + 12),
              "a LogRow is doubles only, without padding");

/// The optional blocks of a log, written only where the experiment has them.
struct LogExtras {
  bool wind = false;    ///< wind_x, wind_y, wind_z
  bool sensed = false;  ///< x_meas ... r_meas: the measurement the controller used
};

/// The columns of a run's log: the common ones, then the controller's, the disturbance's, the
/// plant's and the optional blocks (LogExtras), in the order written to CSV (docs/outputs.md).
class LogLayout {
 public:
  /// Throws std::invalid_argument when either list exceeds its room in a LogRow.
  LogLayout(std::span<const std::string_view> controller_columns,
            std::span<const std::string_view> plant_columns, LogExtras extras = {});

  const std::vector<std::string>& names() const { return names_; }
  int size() const { return static_cast<int>(names_.size()); }
  int controller_columns() const { return controller_; }
  int plant_columns() const { return plant_; }
  const LogExtras& extras() const { return extras_; }
  /// The index of a column by name, or -1.
  int IndexOf(std::string_view name) const;

  /// Writes the row's values in the order of names(); `out` has room for size() values.
  void Flatten(const LogRow& row, double* out) const;

 private:
  std::vector<std::string> names_;
  int controller_ = 0, plant_ = 0;
  LogExtras extras_;
};

}  // namespace quadsmc
