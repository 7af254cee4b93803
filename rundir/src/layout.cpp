#include "iceload/rundir/layout.hpp"

#include <fmt/format.h>

namespace iceload::rundir {

std::string imu_file(int k) {
  return fmt::format("sensors/imu{}.csv", k);
}

std::string load_column(const char* component, int dof) {
  return fmt::format("{}_{}", component, kDofNames[static_cast<size_t>(dof)]);
}

const std::vector<std::string>& imu_columns() {
  static const std::vector<std::string> c = {"t", "fx", "fy", "fz", "wx", "wy", "wz"};
  return c;
}

const std::vector<std::string>& gnss_columns() {
  static const std::vector<std::string> c = {"t", "lat", "lon", "alt"};
  return c;
}

const std::vector<std::string>& gnss_quality_columns() {
  static const std::vector<std::string> c = {"fix_quality", "hdop"};
  return c;
}

const std::vector<std::string>& heading_columns() {
  static const std::vector<std::string> c = {"t", "heading"};
  return c;
}

const std::vector<std::string>& wind_columns() {
  static const std::vector<std::string> c = {"t", "speed", "angle"};
  return c;
}

const std::vector<std::string>& propulsion_columns() {
  static const std::vector<std::string> c = {"t",       "rpm_port",    "rpm_stbd",   "pd_port",
                                             "pd_stbd", "rudder_port", "rudder_stbd"};
  return c;
}

const std::vector<std::string>& propulsion_shaft_columns() {
  static const std::vector<std::string> c = {"torque_port", "torque_stbd", "power_port",
                                             "power_stbd"};
  return c;
}

const std::vector<std::string>& speed_log_columns() {
  static const std::vector<std::string> c = {"t", "speed_along", "speed_across"};
  return c;
}

const std::vector<std::string>& truth_motion_columns() {
  static const std::vector<std::string> c = {
      "t", "n", "e", "d",  "roll", "pitch", "yaw",    "u",      "v",     "w",
      "p", "q", "r", "ax", "ay",   "az",    "alphax", "alphay", "alphaz"};
  return c;
}

const std::vector<std::string>& truth_rudder_columns() {
  static const std::vector<std::string> c = {"rudder_X", "rudder_Y", "rudder_N"};
  return c;
}

const std::vector<std::string>& truth_wave_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> v;
    for (int d = 0; d < 6; ++d)
      v.push_back(load_column("wave", d));
    return v;
  }();
  return c;
}

const std::vector<std::string>& truth_load_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> v{"t"};
    for (const char* component : kTruthLoadComponents) {
      for (int d = 0; d < 6; ++d)
        v.push_back(load_column(component, d));
    }
    v.push_back("contacts");
    return v;
  }();
  return c;
}

const std::vector<std::string>& estimate_motion_columns() {
  static const std::vector<std::string> c = {
      "t",         "n",         "e",         "d",       "roll",    "pitch",     "yaw",
      "u",         "v",         "w",         "p",       "q",       "r",         "ax",
      "ay",        "az",        "alphax",    "alphay",  "alphaz",  "roll_meas", "pitch_meas",
      "ax_uncomp", "ay_uncomp", "az_uncomp", "ax_meas", "ay_meas", "az_meas"};
  return c;
}

std::vector<std::string> estimate_columns(const std::array<bool, 6>& dofs, bool uncertainty,
                                          bool utc) {
  std::vector<std::string> c = estimate_motion_columns();
  if (utc) c.insert(c.begin() + 1, "utc");
  for (const char* component : kEstimateLoadComponents) {
    for (int i = 0; i < 6; ++i) {
      if (dofs[static_cast<size_t>(i)]) c.push_back(load_column(component, i));
    }
  }
  if (uncertainty) {
    for (int i = 0; i < 6; ++i) {
      if (dofs[static_cast<size_t>(i)]) c.push_back(load_column("ice_sigma", i));
    }
    for (int i = 0; i < 6; ++i) {
      if (dofs[static_cast<size_t>(i)]) c.push_back(load_column("ice_sigma_slow", i));
    }
    for (const char* name :
         {"nis_gnss", "nis_heading", "nis_load", "imus", "current_n", "current_e"})
      c.push_back(name);
  }
  c.push_back("quality");  // Quality bits (estimator/quality.hpp); always last
  return c;
}

}  // namespace iceload::rundir
