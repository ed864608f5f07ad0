#include "quadsmc/simulation/log.hpp"

#include <algorithm>
#include <stdexcept>

namespace quadsmc {

LogLayout::LogLayout(std::span<const std::string_view> controller_columns,
                     std::span<const std::string_view> plant_columns, LogExtras extras)
    : controller_(static_cast<int>(controller_columns.size())),
      plant_(static_cast<int>(plant_columns.size())),
      extras_(extras) {
  if (controller_ > kMaxControllerLogColumns || plant_ > kMaxPlantLogColumns)
    throw std::invalid_argument("LogLayout: more columns than a LogRow holds");
  names_ = {"t",      "x",      "y",       "z",       "phi",       "theta",   "psi",   "vx",
            "vy",     "vz",     "p",       "q",       "r",         "x_ref",   "y_ref", "z_ref",
            "vx_ref", "vy_ref", "vz_ref",  "phi_des", "theta_des", "psi_des", "e_x",   "e_y",
            "e_z",    "e_phi",  "e_theta", "e_psi",   "u1",        "u2",      "u3",    "u4",
            "w1",     "w2",     "w3",      "w4"};
  for (std::string_view c : controller_columns) names_.emplace_back(c);
  for (const char* axis : {"d_x", "d_y", "d_z", "d_phi", "d_theta", "d_psi"})
    names_.emplace_back(axis);
  for (std::string_view c : plant_columns) names_.emplace_back(c);
  if (extras_.wind)
    for (const char* c : {"wind_x", "wind_y", "wind_z"}) names_.emplace_back(c);
  if (extras_.sensed)
    for (const char* c : {"x_meas", "y_meas", "z_meas", "phi_meas", "theta_meas", "psi_meas",
                          "vx_meas", "vy_meas", "vz_meas", "p_meas", "q_meas", "r_meas"})
      names_.emplace_back(c);
}

int LogLayout::IndexOf(std::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

void LogLayout::Flatten(const LogRow& r, double* out) const {
  *out++ = r.t;
  auto put = [&out](const auto& a) { out = std::copy(a.begin(), a.end(), out); };
  put(r.position);
  put(r.euler);
  put(r.velocity);
  put(r.euler_rates);
  put(r.ref_position);
  put(r.ref_velocity);
  put(r.desired_euler);
  put(r.error);
  put(r.u);
  put(r.rotor_speeds);
  out = std::copy_n(r.controller.begin(), controller_, out);
  put(r.disturbance);
  out = std::copy_n(r.plant.begin(), plant_, out);
  if (extras_.wind) put(r.wind);
  if (extras_.sensed) put(r.sensed);
}

}  // namespace quadsmc
