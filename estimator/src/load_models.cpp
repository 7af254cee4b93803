#include "iceload/estimator/load_models.hpp"

#include <cmath>

namespace iceload {

double propeller_thrust(const PropulsionParams& p, const Environment& env, const BSeries& bseries,
                        double rpm, double pd, double advance_speed) {
  const double n = rpm / 60.0;  // rev/s
  if (n == 0.0 || pd == 0.0) return 0.0;
  // The propeller pushes along `dir` for a positive K_T; J is measured along that direction.
  const double dir = sign_of(n) * sign_of(pd);
  const double J = dir * advance_speed / (std::abs(n) * p.diameter);
  const double kt = bseries.kt(J, std::abs(pd), p.area_ratio, p.blades);
  const double D2 = p.diameter * p.diameter;
  return dir * env.water_density * D2 * D2 * kt * n * n;  // eq. (34): ρ D⁴ K_T |n| n
}

PropulsionLoad propulsion_load(const VesselParams& vessel, const BSeries& bseries,
                               const PropulsionState& cmd, double u) {
  const PropulsionParams& p = vessel.propulsion;
  const double rho = vessel.env.water_density;
  PropulsionLoad load;
  for (int k = 0; k < 2; ++k) {
    PropellerUnit& unit = load.unit[k];
    unit.advance_speed = (1.0 - p.wake_fraction) * u;
    // The effective pitch (equal to the logged one with the paper's δ = 0).
    const double pd = cmd.pd[k];
    const double pd_eff =
        p.pitch_offset == 0.0 ? pd : sign_of(pd) * std::max(std::abs(pd) - p.pitch_offset, 0.0);
    unit.thrust = propeller_thrust(p, vessel.env, bseries, cmd.rpm[k], pd_eff, unit.advance_speed);
    // Actuator-disk slipstream and rudder inflow (paper-notes, erratum of eq. (34)).
    const double ua = unit.advance_speed;
    const double disk = 8.0 * std::abs(unit.thrust) / (rho * kPi * p.diameter * p.diameter);
    unit.slipstream = (unit.thrust >= 0.0 ? 1.0 : -1.0) * std::sqrt(ua * ua + disk);
    unit.rudder_inflow = ua + p.rudder_inflow_factor * (unit.slipstream - ua);
    // Rudder drag and lift, eq. (34); u_r|u_r| keeps each force with the flow when it reverses.
    const double delta = cmd.rudder[k];
    const double cl = 0.5 * p.rudder_lift_slope * std::sin(2.0 * delta);
    const double s = std::sin(delta);
    const double cd = p.rudder_drag_min + p.rudder_drag_max * s * s;
    const double q = 0.5 * rho * p.rudder_area * unit.rudder_inflow * std::abs(unit.rudder_inflow);
    unit.rudder_drag = q * cd;
    unit.rudder_lift = -q * cl;
  }
  const PropellerUnit& port = load.unit[0];
  const PropellerUnit& stbd = load.unit[1];
  // Eq. (35); the yaw arms are the rudders' x and the shafts' |y|.
  const double lift = port.rudder_lift + stbd.rudder_lift;
  load.tau.x() = (1.0 - p.thrust_deduction) * (port.thrust + stbd.thrust) - port.rudder_drag -
                 stbd.rudder_drag;
  load.tau.y() = lift;
  load.tau.z() = p.rudder_x * lift + p.shaft_y * (port.thrust - stbd.thrust);
  return load;
}

double ittc57_friction(double speed, double length, double viscosity, double min_reynolds) {
  const double rn = std::max(std::abs(speed) * length / viscosity, min_reynolds);
  const double d = std::log10(rn) - 2.0;
  return 0.075 / (d * d);
}

Vec3 hydrodynamic_load(const VesselParams& vessel, double u, double v, double psi_dot) {
  const HydroParams& h = vessel.hydro;
  const ShipParticulars& ship = vessel.ship;
  const double rho = vessel.env.water_density;
  const double U2 = u * u + v * v;
  const double gamma = -std::atan2(v, u);  // eq. (36), as printed
  const double sg = std::sin(gamma);
  const double cdy = h.crossflow_drag * sg * std::abs(sg);  // < 0 for v > 0: opposes sway
  const double cdz = h.yaw_drag * std::sin(2.0 * gamma);
  const double cf =
      ittc57_friction(u, ship.length_waterline, vessel.env.water_viscosity, h.min_reynolds);
  // Linear damping, Fossen's time-constant form: X_u = −M_11/T.
  const double Xu = -ship.surge_mass() / h.surge_time_constant;
  const double Yv = -ship.sway_mass() / h.sway_time_constant;
  const double Nr = -ship.yaw_inertia() / h.yaw_time_constant;
  // The wave-making term C_W Fn² (zero in the paper's model).
  const double fn2 = u * u / (vessel.env.gravity * ship.length_waterline);
  const double c_total = (1.0 + h.form_factor) * cf + h.wave_resistance * fn2;
  return {-0.5 * rho * h.wetted_surface * c_total * std::abs(u) * u + Xu * u,
          0.5 * rho * h.lateral_area * cdy * U2 + Yv * v,
          0.5 * ship.length_overall * rho * h.lateral_area * cdz * U2 + Nr * psi_dot};
}

Vec3 wind_load(const VesselParams& vessel, double speed, double angle) {
  const WindParams& w = vessel.wind;
  const double q = 0.5 * vessel.env.air_density * speed * speed;  // eq. (37)
  return {q * w.area_x * (-w.cx * std::cos(angle)),               // eq. (38)
          q * w.area_y * (-w.cy * std::sin(angle)),
          q * vessel.ship.length_overall * w.area_y * (-w.cn * std::sin(2.0 * angle))};
}

Vec3 inertia_load(const VesselParams& vessel, double a_x, double a_y, double alpha_z) {
  return {vessel.ship.surge_mass() * a_x, vessel.ship.sway_mass() * a_y,
          vessel.ship.yaw_inertia() * alpha_z};
}

double palmer_croasdale_load(const ManagedIceParams& ice, double beam, double length,
                             double thickness) {
  const double tb = std::tan(ice.bow_angle);
  const double h = thickness;
  return ice.ambient_pressure * beam * h * (1.0 + ice.friction / tb) +
         ice.cohesion * beam * h / tb +
         2.0 * length * h * (ice.friction * ice.ambient_pressure + ice.cohesion);
}

RigidBodyModel rigid_body_model(const VesselParams& vessel) {
  const ShipParticulars& s = vessel.ship;
  RigidBodyModel m;
  m.mass = s.mass;
  m.inertia = Vec3(0.0, 0.0, s.yaw_inertia_rigid());
  m.added_mass = Vec3(s.added_mass_surge * s.mass, s.added_mass_sway * s.mass, 0.0);
  m.added_inertia = Vec3(0.0, 0.0, s.added_inertia_yaw * s.yaw_inertia_rigid());
  const SeakeepingParams& k = vessel.seakeeping;
  if (k.present) {
    m.inertia.x() = k.roll_inertia;
    m.inertia.y() = k.pitch_inertia;
    m.added_inertia.x() = k.added_inertia_roll * k.roll_inertia;
    m.added_inertia.y() = k.added_inertia_pitch * k.pitch_inertia;
  }
  return m;
}

RollMoments roll_moments(const VesselParams& v, double roll, double p, double prop_y,
                         double wind_y) {
  const SeakeepingParams& k = v.seakeeping;
  const double g = v.env.gravity, m = v.ship.mass;
  const double k44 = m * g * k.gm_transverse;
  const double I44 = k.roll_inertia * (1.0 + k.added_inertia_roll);
  const double c_lin = 2.0 * k.roll_damping_ratio * std::sqrt(k44 * I44);
  const double B = v.ship.beam;
  const double c_quad = 0.5 * v.env.water_density * k.roll_drag_coefficient *
                        v.ship.length_waterline * B * B * B * B / 32.0;
  RollMoments r;
  r.restoring = -k44 * std::sin(roll);
  r.damping = -c_lin * p - c_quad * std::abs(p) * p;
  r.prop = -k.shaft_depth * prop_y;
  r.wind = k.wind_centre_height * wind_y;
  return r;
}

Vec6 newton_inertia_load(const RigidBodyModel& m, const Vec3& a_b, const Vec3& alpha_b,
                         const Vec3& v_b, const Vec3& omega_b) {
  const Vec3 Av = m.added_mass.cwiseProduct(v_b);
  const Vec3 I_total = m.inertia + m.added_inertia;
  const Vec3 nu_dot = a_b - omega_b.cross(v_b);
  Vec6 tau;
  tau.head<3>() = m.mass * a_b + m.added_mass.cwiseProduct(nu_dot) + omega_b.cross(Av);
  tau.tail<3>() =
      I_total.cwiseProduct(alpha_b) + omega_b.cross(I_total.cwiseProduct(omega_b)) + v_b.cross(Av);
  return tau;
}

}  // namespace iceload
