#include "integrator.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace iceload::sim {

namespace {

IntegratorModel make_model(const MassProperties& mp, double dt) {
  IntegratorModel m;
  m.mass = mp;
  m.M_A_diag << mp.added_mass, mp.added_inertia;
  m.M_diag << Vec3::Constant(mp.mass) + mp.added_mass, mp.inertia + mp.added_inertia;
  m.dt = dt;
  return m;
}

}  // namespace

Integrator::Integrator(const MassProperties& mass, double dt) : model_(make_model(mass, dt)) {}

HullState Integrator::initial_state(const RunParams& run) const {
  HullState s;
  s.q_nb = Eigen::Quaterniond(
      R_nb_from_euler(Vec3(run.initial_roll, run.initial_pitch, run.initial_heading)));
  s.p_n = Vec3(0.0, 0.0, run.initial_depth);
  s.v_n = s.q_nb * Vec3(run.initial_speed, 0.0, 0.0);
  refresh_derived(s);
  return s;
}

void Integrator::refresh_derived(HullState& s) const {
  s.q_nb.normalize();
  s.R_nb = s.q_nb.toRotationMatrix();
  s.v_b = s.R_nb.transpose() * s.v_n;
  s.omega_b = (s.R_nb.transpose() * s.h_n).cwiseQuotient(model_.mass.inertia);
  s.euler = euler_from_R_nb(s.R_nb);
}

// Fossen (6.1) with M = M_RB + M_A diagonal at CO = CG; semi-implicit Euler on the momenta.
HullAcceleration Integrator::step(const LoadSet& L, long k, HullState& s) const {
  const MassProperties& mp = model_.mass;
  const Vec6& M_A_diag = model_.M_A_diag;
  const double dt = model_.dt;
  const Vec3& v = s.v_b;
  const Vec3& w = s.omega_b;
  const Vec3 Av = M_A_diag.head<3>().cwiseProduct(v);
  const Vec3 Aw = M_A_diag.tail<3>().cwiseProduct(w);
  const Vec3 Iw = mp.inertia.cwiseProduct(w);
  Vec6 C_RB, C_A;  // Fossen (6.43)-(6.45) applied to ν
  C_RB << mp.mass * w.cross(v), w.cross(Iw);
  C_A << w.cross(Av), v.cross(Av) + w.cross(Aw);
  Vec6 tau_ext = L.ice + L.hydro + L.restoring + L.prop + L.wind + L.wave;
  const Vec6 nu_dot = (tau_ext - C_RB - C_A).cwiseQuotient(model_.M_diag);
  HullAcceleration out;
  out.added_mass = -M_A_diag.cwiseProduct(nu_dot) - C_A;  // the radiation load on the hull
  const Vec6 F_RB = tau_ext + out.added_mass;             // = M_RB ν̇ + C_RB ν
  out.a_b = F_RB.head<3>() / mp.mass;  // inertial acceleration of CO: v̇ + ω × v
  out.alpha_b = nu_dot.tail<3>();
  s.v_n += dt * (s.R_nb * F_RB.head<3>()) / mp.mass;
  s.h_n += dt * (s.R_nb * F_RB.tail<3>());
  s.p_n += dt * s.v_n;
  const Vec3 w_new = (s.R_nb.transpose() * s.h_n).cwiseQuotient(mp.inertia);
  const double angle = w_new.norm() * dt;
  if (angle > 0.0)
    s.q_nb = s.q_nb * Eigen::Quaterniond(Eigen::AngleAxisd(angle, w_new.normalized()));
  refresh_derived(s);
  if (!s.p_n.allFinite() || !s.v_n.allFinite() || !s.h_n.allFinite()) {
    throw std::runtime_error(
        fmt::format("simulation diverged at t = {} s", static_cast<double>(k + 1) * dt));
  }
  return out;
}

}  // namespace iceload::sim
