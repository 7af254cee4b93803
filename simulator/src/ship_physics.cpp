#include "ship_physics.hpp"

#include "iceload/estimator/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace iceload::sim {

namespace {

constexpr double kTableTop = 15.0;  // m/s, the speed grid's end (beyond: R ∝ u²)

double table_at(const std::vector<double>& table, double du, double speed) {
  const double x = std::abs(speed) / du;
  const size_t last = table.size() - 1;
  if (x >= static_cast<double>(last)) return table[last];
  const size_t i = static_cast<size_t>(x);
  const double f = x - static_cast<double>(i);
  return table[i] + f * (table[i + 1] - table[i]);
}

// s = 1 − u_a/u_j, u_j = √(u_a² + 8T/(πρD²)): 0 for a lightly loaded propeller, 1 at bollard pull.
double jet_term(double u_a, double thrust, double rho, double diameter) {
  const double ua = std::abs(u_a);
  const double load = 8.0 * std::max(0.0, thrust) / (kPi * rho * diameter * diameter);
  const double uj = std::sqrt(ua * ua + load);
  return uj > 0.0 ? 1.0 - ua / uj : 0.0;
}

// The Yoshimura–Masumoto nonlinear terms at L/B = max(L/B, floor) (TruthHullParams), C_B and d
// kept.
MmgHullCoefficients mmg_hull(const MmgHullForm& form, const TruthHullParams& o) {
  MmgHullCoefficients c = mmg_coefficients_from_form(form, o.linear_derivatives);
  const double LB = form.length / form.beam;
  if (o.nonlinear_min_length_beam <= LB) return c;
  MmgHullForm edge = form;
  edge.beam = form.length / o.nonlinear_min_length_beam;
  const MmgHullCoefficients e = mmg_coefficients_from_form(edge, o.linear_derivatives);
  c.X_vv = e.X_vv;
  c.X_vr = c.m_y + (e.X_vr - e.m_y);  // X′_vr − m′_y is the regression's
  c.X_rr = e.X_rr;
  c.X_vvvv = e.X_vvvv;
  c.Y_vvv = e.Y_vvv, c.Y_vvr = e.Y_vvr, c.Y_vrr = e.Y_vrr, c.Y_rrr = e.Y_rrr;
  c.N_vvv = e.N_vvv, c.N_vvr = e.N_vvr, c.N_vrr = e.N_vrr, c.N_rrr = e.N_rrr;
  return c;
}

}  // namespace

ShipPhysics make_ship_physics(const SimOptions& opt, const HullMesh& mesh) {
  const VesselParams& V = opt.vessel;
  const TruthParams& T = opt.truth;
  ShipPhysics p;
  p.rho = V.env.water_density;
  p.rho_air = V.env.air_density;
  p.form = hull_form_from_mesh(mesh, V.env);
  p.length = p.form.length_waterline_m;
  p.beam = p.form.beam_m;
  p.draught = p.form.draught_m;
  p.x_midship = -0.01 * p.form.lcb_percent * p.length;
  p.hull_options = T.hull;
  p.propulsion_options = T.propulsion;
  p.wind = T.wind;

  // MMG hull: L = L_wl, B, d and C_B of the mesh (the same in every regression).
  const MmgHullForm mmg_form{p.length, p.beam, p.draught, p.form.block_coefficient};
  p.hull = mmg_hull(mmg_form, T.hull);

  // Rudders behind the shafts: area and position from the vessel's geometry, about midship.
  const PropulsionParams& pp = V.propulsion;
  p.rudders =
      mmg_rudder_params_from_form(mmg_form, pp.rudder_area, T.propulsion.rudder_span, pp.shaft_y);
  for (MmgRudder& r : p.rudders.rudders)
    r.x = pp.rudder_x - p.x_midship;
  p.shaft_y = {-pp.shaft_y, pp.shaft_y};
  p.propeller.diameter = pp.diameter;
  p.propeller.curves.astern_thrust_factor = T.propulsion.astern_thrust_factor;
  p.propeller.curves.astern_torque_factor = T.propulsion.astern_torque_factor;

  // Holtrop R_T, w, t on the speed grid; the open-water jet term at self-propulsion.
  const size_t n = static_cast<size_t>(std::lround(kTableTop / p.table_du)) + 1;
  for (size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) * p.table_du;
    const double R = i == 0 ? 0.0 : holtrop_resistance(p.form, u, kTruthHoltropVersion).total_N;
    const PropulsionFactors f =
        holtrop_twin_screw_factors(p.form, std::max(u, p.table_du), pp.diameter);
    p.resistance.push_back(T.hull.resistance_factor * R);
    p.wake.push_back(T.propulsion.wake_fraction.value_or(f.wake_fraction));
    p.deduction.push_back(T.propulsion.thrust_deduction.value_or(f.thrust_deduction));
    const double thrust_ow = p.resistance.back() / (2.0 * (1.0 - p.deduction.back()));
    p.jet_open_water.push_back(jet_term((1.0 - p.wake.back()) * u, thrust_ow, p.rho, pp.diameter));
  }
  return p;
}

Vec3 mmg_added_masses(const ShipPhysics& p) {
  const double q2 = 0.5 * p.rho * p.length * p.length * p.draught;  // ½ρL²d
  return {p.hull.m_x * q2, p.hull.m_y * q2, p.hull.J_z * q2 * p.length * p.length};
}

double ShipPhysics::resistance_at(double speed) const {
  const double top = table_du * static_cast<double>(resistance.size() - 1);
  const double u = std::abs(speed);
  if (u > top) return resistance.back() * (u / top) * (u / top);
  return table_at(resistance, table_du, u);
}

double ShipPhysics::wake_at(double speed) const {
  return table_at(wake, table_du, speed);
}

double ShipPhysics::open_water_deduction_at(double speed) const {
  return table_at(deduction, table_du, speed);
}

double ShipPhysics::thrust_deduction(double u, double thrust_per_shaft) const {
  const double t_ow = open_water_deduction_at(u);
  if (propulsion_options.thrust_deduction) return t_ow;  // told constant
  const double u_a = (1.0 - wake_at(u)) * u;
  const double s = jet_term(u_a, thrust_per_shaft, rho, propeller.diameter);
  const double t = t_ow + propulsion_options.thrust_deduction_loading *
                              (s - table_at(jet_open_water, table_du, u));
  return std::clamp(t, 0.0, 0.5);
}

Vec3 ShipPhysics::hull_force(double u, double v, double r) const {
  const double v_m = v + r * x_midship;  // sway velocity at midship
  Vec3 f = mmg_hull_force(hull, length, draught, rho, u, v_m, r, low_speed);
  f.x() -= std::copysign(resistance_at(u), u);  // Holtrop's R opposes the motion
  f.z() += x_midship * f.y();                   // about CO
  return f;
}

double ShipPhysics::shaft_thrust(double rpm, double pd, double u_a) const {
  return thrust_torque(propeller, rho, rpm, pd, u_a).thrust_n;
}

ShipPropulsion ShipPhysics::propulsion_force(const PropulsionState& act, double u, double v,
                                             double r) const {
  ShipPropulsion out;
  out.wake_fraction = wake_at(u);
  const double u_a = (1.0 - out.wake_fraction) * u;
  std::array<MmgPropellerInflow, 2> inflow;
  double thrust_sum = 0.0, yaw = 0.0;
  for (size_t i = 0; i < 2; ++i) {
    const PropellerForces& f = out.shafts[i] =
        thrust_torque(propeller, rho, act.rpm[i], act.pd[i], u_a);
    const double n = act.rpm[i] / 60.0, D = propeller.diameter;
    inflow[i] = {out.wake_fraction, n, n != 0.0 ? f.thrust_n / (rho * n * n * D * D * D * D) : 0.0,
                 D};
    thrust_sum += f.thrust_n;
    yaw -= shaft_y[i] * f.thrust_n;
  }
  out.thrust_deduction = thrust_deduction(u, 0.5 * thrust_sum);
  const double k = 1.0 - out.thrust_deduction;
  const double v_m = v + r * x_midship;
  const MmgRudderForce rf = mmg_rudder_force(rudders, rho, u, v_m, r, act.rudder, inflow);
  out.rudder = rf.force;
  out.rudder.z() += x_midship * rf.force.y();  // about CO
  out.xyn = Vec3(k * thrust_sum, 0.0, k * yaw) + out.rudder;
  return out;
}

Vec3 ShipPhysics::wind_force(const Vec3& air_b) const {
  const double speed = std::hypot(air_b.x(), air_b.y());
  const double from = std::atan2(-air_b.y(), -air_b.x());  // where it comes from, from the bow
  Vec3 f = wind_force_blendermann(wind, rho_air, speed, from);
  f.z() += x_midship * f.y();  // about CO
  return f;
}

}  // namespace iceload::sim

namespace iceload::sim {

namespace {

std::string toml_list(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i)
    s += fmt::format("{}{}", i ? ", " : "", v[i]);
  return s + "]";
}

}  // namespace

std::string ship_physics_toml(const ShipPhysics& p, const TruthParams& t) {
  const HullForm& f = p.form;
  const MmgHullCoefficients& c = p.hull;
  const MmgRudderParams& r = p.rudders;
  const Vec3 added = mmg_added_masses(p);
  std::string s = fmt::format(
      "# The independent truth's ship (docs/simulator.md, \"The truth's ship\"): what the "
      "simulated ship obeys.\n# The estimator is never told this file. SI units; angles in "
      "degrees.\nmodel = \"independent\"\nsurvey_sigma = {}\n",
      t.survey_sigma);
  s += fmt::format(
      "\n[hull_form]  # Holtrop–Mennen's inputs, from the mesh at its design draught\n"
      "length_waterline = {}\nbeam = {}\ndraught = {}\nvolume = {}\nblock_coefficient = {}\n"
      "midship_coefficient = {}\nprismatic_coefficient = {}\nwaterplane_coefficient = {}\n"
      "lcb_percent = {}\nwetted_surface = {}\ntransom_area = {}\nx_midship = {}\n",
      f.length_waterline_m, f.beam_m, f.draught_m, f.volume_m3, f.block_coefficient,
      f.midship_coefficient, f.prismatic_coefficient, f.waterplane_coefficient, f.lcb_percent,
      f.wetted_surface_m2, f.transom_area_m2, p.x_midship);
  s += fmt::format(
      "\n[mmg]  # Yasukawa & Yoshimura (2015) hull coefficients on L = L_wl, d\n"
      "linear_derivatives = \"{}\"\nnonlinear_min_length_beam = {}\n"
      "X_vv = {}\nX_vr = {}\nX_rr = {}\nX_vvvv = {}\n"
      "Y_v = {}\nY_r = {}\nY_vvv = {}\nY_vvr = {}\nY_vrr = {}\nY_rrr = {}\n"
      "N_v = {}\nN_r = {}\nN_vvv = {}\nN_vvr = {}\nN_vrr = {}\nN_rrr = {}\n"
      "m_x = {}\nm_y = {}\nJ_z = {}\nadded_mass_surge = {}\nadded_mass_sway = {}\n"
      "added_inertia_yaw = {}\n",
      t.hull.linear_derivatives == MmgLinearDerivatives::kijima_1990 ? "kijima" : "clarke",
      t.hull.nonlinear_min_length_beam, c.X_vv, c.X_vr, c.X_rr, c.X_vvvv, c.Y_v, c.Y_r, c.Y_vvv,
      c.Y_vvr, c.Y_vrr, c.Y_rrr, c.N_v, c.N_r, c.N_vvv, c.N_vvr, c.N_vrr, c.N_rrr, c.m_x, c.m_y,
      c.J_z, added.x(), added.y(), added.z());
  const MmgRudder& rd = r.rudders[1];
  s += fmt::format(
      "\n[rudders]  # MMG rudder model, each behind its propeller; x, y from midship\n"
      "area = {}\nspan = {}\naspect_ratio = {}\nlift_gradient = {}\nx = {}\ny = {}\n"
      "steering_resistance_deduction = {}\nrudder_force_increase = {}\nx_H_nondim = {}\n"
      "wake_ratio = {}\nslipstream_factor = {}\nl_R_nondim = {}\ngamma_R = {}\n",
      rd.area, rd.span, rd.aspect_ratio, rd.lift_gradient(), rd.x, rd.y,
      r.steering_resistance_deduction, r.rudder_force_increase, r.x_H_nondim, r.wake_ratio,
      r.slipstream_factor, r.l_R_nondim, r.gamma_R);
  s += fmt::format(
      "\n[propellers]  # Wageningen Ka 4-70 in nozzle 19A (Oosterveld 1970), two shafts\n"
      "diameter = {}\nshaft_y = [{}, {}]\nastern_thrust_factor = {}\nastern_torque_factor = {}\n"
      "thrust_deduction_loading = {}\nwake_fraction_constant = {}\nthrust_deduction_constant = "
      "{}\n",
      p.propeller.diameter, p.shaft_y[0], p.shaft_y[1], p.propeller.curves.astern_thrust_factor,
      p.propeller.curves.astern_torque_factor, t.propulsion.thrust_deduction_loading,
      t.propulsion.wake_fraction.has_value(), t.propulsion.thrust_deduction.has_value());
  std::vector<double> speed, R, w, tt;
  for (double u = 1.0; u <= 10.0; u += 1.0) {
    speed.push_back(u);
    R.push_back(p.resistance_at(u));
    w.push_back(p.wake_at(u));
    tt.push_back(p.open_water_deduction_at(u));
  }
  s += fmt::format(
      "\n[resistance]  # Holtrop & Mennen (1982) × resistance_factor; w, t: Holtrop twin-screw\n"
      "resistance_factor = {}\nspeed = {}\ntotal = {}\nwake_fraction = {}\n"
      "thrust_deduction_open_water = {}\n",
      t.hull.resistance_factor, toml_list(speed), toml_list(R), toml_list(w), toml_list(tt));
  const BlendermannParams& b = p.wind;
  s += fmt::format(
      "\n[wind]  # Blendermann (1994), research vessel\nfrontal_area = {}\nlateral_area = {}\n"
      "length = {}\ncentroid_forward = {}\ncd_t = {}\ncd_l_af_head = {}\ncd_l_af_stern = {}\n"
      "delta = {}\nkappa = {}\n",
      b.frontal_area_m2, b.lateral_area_m2, b.length_m, b.centroid_forward_m, b.cd_t,
      b.cd_l_af_head, b.cd_l_af_stern, b.delta, b.kappa);
  s += fmt::format(
      "\n[current]\nspeed = {}\ndirection_to = {}\nmeander_amplitude = {}\nmeander_period = {}\n",
      t.current.speed, t.current.direction_to * kRadToDeg, t.current.meander_amplitude * kRadToDeg,
      t.current.meander_period);
  return s;
}

}  // namespace iceload::sim

namespace iceload::sim {

std::vector<SelfPropulsionPoint> truth_self_propulsion(const SimOptions& o,
                                                       const std::vector<double>& speeds) {
  const ShipPhysics p = make_ship_physics(o, make_hull_mesh(o.vessel, o.hull));
  const double rpm = o.autopilot.shaft_rpm;
  std::vector<SelfPropulsionPoint> out;
  for (const double u : speeds) {
    if (!(u > 0.0)) throw InputError(fmt::format("self-propulsion: speed must be > 0, got {}", u));
    SelfPropulsionPoint q;
    q.speed = u;
    q.resistance = p.resistance_at(u);
    q.wake_fraction = p.wake_at(u);
    q.thrust_deduction = p.open_water_deduction_at(u);
    const double T = q.resistance / (2.0 * (1.0 - q.thrust_deduction));
    const double u_a = (1.0 - q.wake_fraction) * u;
    double lo = o.autopilot.pd_min, hi = o.autopilot.pd_max;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (p.shaft_thrust(rpm, mid, u_a) > T ? hi : lo) = mid;
    }
    q.pitch_ratio = 0.5 * (lo + hi);
    const PropellerForces f = thrust_torque(p.propeller, p.rho, rpm, q.pitch_ratio, u_a);
    q.shaft_thrust = f.thrust_n;
    q.shaft_torque = f.torque_nm;
    q.shaft_power = f.shaft_power_w;
    out.push_back(q);
  }
  return out;
}

}  // namespace iceload::sim
