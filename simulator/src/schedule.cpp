#include "schedule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "iceload/estimator/error.hpp"

namespace iceload::sim {

namespace {

int ratio_of(double physics_rate, double rate, const char* what) {
  const double r = physics_rate / rate;
  const long n = std::lround(r);
  if (n < 1 || std::abs(r - static_cast<double>(n)) > 1e-9 * r) {
    throw InputError(
        fmt::format("{} rate {} Hz must divide the physics rate {} Hz", what, rate, physics_rate));
  }
  return static_cast<int>(n);
}

}  // namespace

void check_run(const RunParams& run) {
  if (!(run.physics_rate > 0.0) || !(run.duration >= 0.0)) {
    throw InputError("run: physics_rate must be positive and duration non-negative");
  }
}

Schedule make_schedule(const SimOptions& opt) {
  const RunParams& run = opt.run;
  check_run(run);
  Schedule s;
  s.dt = 1.0 / run.physics_rate;
  s.sensors.imu = ratio_of(run.physics_rate, opt.sensors.imu_rate, "IMU");
  s.truth_every = ratio_of(run.physics_rate, run.truth_rate, "truth");
  s.sensors.gnss = ratio_of(run.physics_rate, opt.sensors.gnss_rate, "GNSS");
  s.sensors.heading = ratio_of(run.physics_rate, opt.sensors.heading_rate, "heading");
  s.sensors.wind = ratio_of(run.physics_rate, opt.sensors.wind_rate, "wind");
  s.sensors.propulsion = ratio_of(run.physics_rate, opt.sensors.propulsion_rate, "propulsion");
  if (opt.sensors.speed_log) {
    s.sensors.speed_log = ratio_of(run.physics_rate, opt.sensors.speed_log_rate, "speed log");
  }
  s.contact_every = ratio_of(run.physics_rate, opt.solver.contact_rate, "contact");
  s.control_every = std::max(1, static_cast<int>(std::lround(run.physics_rate / 10.0)));
  s.field_every = std::max(1, static_cast<int>(std::lround(run.physics_rate * 0.5)));
  return s;
}

}  // namespace iceload::sim
