#include "propulsion.hpp"

#include <algorithm>
#include <cmath>

#include "shared_model.hpp"

namespace iceload::sim {

double command_at(const std::vector<CommandPoint>& schedule, double t) {
  double value = schedule.empty() ? 0.0 : schedule.front().value;
  for (const CommandPoint& c : schedule) {
    if (c.t <= t) value = c.value;
  }
  return value;
}

Propulsion::Propulsion(const SimOptions& opt, const std::optional<ShipPhysics>& ship, double dt,
                       int control_every)
    : model_{opt.vessel, opt.autopilot, ship, opt.hull.shaft_depth, dt, control_every} {
  // Actuators trimmed for steady speed in open water.
  const double u0 = opt.run.initial_speed;
  const double t_shaft = balancing_shaft_thrust(open_water_resistance(u0), u0);
  const double ua = advance_speed(u0);
  PropulsionState& act = state_.actuators;
  for (int i = 0; i < 2; ++i) {
    act.rpm[i] = model_.autopilot.shaft_rpm;
    act.pd[i] = state_.pd_cmd[i] = solve_pitch(t_shaft, act.rpm[i], ua);
  }
}

double Propulsion::zigzag(double t, double heading) {
  const AutopilotParams& ap = model_.autopilot;
  PropulsionControlState& c = state_;
  if (t < ap.zigzag_start) return 0.0;
  if (c.zigzag_side == 0.0) {
    c.zigzag_side = 1.0;
    c.zigzag_heading0 = heading;
  }
  // Put the rudder over when the heading change reaches the switch angle on the rudder's side.
  const double change = wrap_pi(heading - c.zigzag_heading0);
  if (c.zigzag_side * change >= ap.zigzag_heading) c.zigzag_side = -c.zigzag_side;
  return c.zigzag_side * ap.zigzag_rudder;
}

double Propulsion::open_water_resistance(double u) const {
  if (model_.ship) return model_.ship->resistance_at(u);
  return -shared_hull_force(model_.vessel, u, 0.0, 0.0).x();
}

double Propulsion::balancing_shaft_thrust(double resistance, double u) const {
  const double t = model_.ship ? model_.ship->open_water_deduction_at(u)
                               : model_.vessel.propulsion.thrust_deduction;
  return resistance / (2.0 * (1.0 - t));
}

double Propulsion::advance_speed(double u) const {
  const double w = model_.ship ? model_.ship->wake_at(u) : model_.vessel.propulsion.wake_fraction;
  return (1.0 - w) * u;
}

double Propulsion::solve_pitch(double thrust, double rpm, double u_a) const {
  const AutopilotParams& ap = model_.autopilot;
  auto f = [&](double pd) {
    const double T = model_.ship ? model_.ship->shaft_thrust(rpm, pd, u_a)
                                 : shared_shaft_thrust(model_.vessel, rpm, pd, u_a);
    return T - thrust;
  };
  double lo = ap.pd_min, hi = ap.pd_max;
  if (f(hi) <= 0.0) return hi;
  if (f(lo) >= 0.0) return lo;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

void Propulsion::control(long k, double t, const HullState& s) {
  const AutopilotParams& ap = model_.autopilot;
  const double dt = model_.dt;
  PropulsionControlState& c = state_;
  if (k % model_.control_every == 0) {
    // speed: PI on surge with resistance feed-forward, through the pitch
    const double Tc = dt * model_.control_every;
    const double u = s.v_b.x();
    const double u_cmd = command_at(ap.speed, t);
    const double e = u_cmd - u;
    const double X_ff = open_water_resistance(u_cmd);
    const double gain = model_.vessel.ship.surge_mass() / ap.speed_time_constant;
    double thrust = X_ff + gain * (e + c.speed_integral);
    const double t_shaft = balancing_shaft_thrust(thrust, u_cmd);
    const double ua = advance_speed(u);
    const double pd = solve_pitch(t_shaft, ap.shaft_rpm, ua);
    // Anti-windup: integrate only near the command (conditional integration) and while the
    // pitch is not saturated in the error's direction.
    const bool sat = (pd >= ap.pd_max && e > 0.0) || (pd <= ap.pd_min && e < 0.0);
    if (!sat && std::abs(e) < 1.5) c.speed_integral += e * Tc / ap.speed_integral_time;
    if (!ap.hold_pitch) c.pd_cmd = {pd, pd};

    // heading: PID on the heading error through both rudders (or the manual schedule)
    const double psi_cmd = command_at(ap.heading, t);
    const double e_psi = wrap_pi(psi_cmd - s.euler.z());
    const double r = s.omega_b.z();
    double delta = ap.heading_kp * e_psi - ap.heading_kd * r + ap.heading_ki * c.heading_integral;
    if (std::abs(delta) < ap.rudder_max) c.heading_integral += e_psi * Tc;
    if (!ap.rudder.empty()) delta = command_at(ap.rudder, t);
    if (ap.zigzag_rudder > 0.0) delta = zigzag(t, s.euler.z());
    c.rudder_cmd = std::clamp(delta, -ap.rudder_max, ap.rudder_max);
  }
  // Rate-limited actuators.
  auto slew = [&](double& x, double target, double rate) {
    x += std::clamp(target - x, -rate * dt, rate * dt);
  };
  for (int i = 0; i < 2; ++i) {
    slew(c.actuators.rpm[i], ap.shaft_rpm, ap.rpm_rate);
    slew(c.actuators.pd[i], c.pd_cmd[i], ap.pd_rate);
    slew(c.actuators.rudder[i], c.rudder_cmd, ap.rudder_rate);
  }
}

Vec6 Propulsion::load(const HullState& s, const Vec3& current_b) {
  const Vec3 v = s.v_b - current_b;  // through the water
  Vec3 xyn;
  if (model_.ship) {
    const ShipPropulsion p =
        model_.ship->propulsion_force(state_.actuators, v.x(), v.y(), s.omega_b.z());
    xyn = p.xyn;
    state_.shafts = p.shafts;
    state_.rudder_xyn = p.rudder;
    state_.has_shafts = true;
  } else {
    xyn = shared_propulsion_force(model_.vessel, state_.actuators, v.x());
  }
  const double z = model_.shaft_depth;
  Vec6 tau;
  tau << xyn.x(), xyn.y(), 0.0, -z * xyn.y(), z * xyn.x(), xyn.z();
  return tau;
}

}  // namespace iceload::sim
