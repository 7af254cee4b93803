#include "hull_forces.hpp"

#include <algorithm>
#include <cmath>

#include "shared_model.hpp"

namespace iceload::sim {

namespace {

HullForceModel make_model(const SimOptions& opt) {
  const VesselParams& V = opt.vessel;
  HullForceModel m;
  m.vessel = V;
  m.wind_centre_height = opt.hull.wind_centre_height;
  m.mesh = make_hull_mesh(V, opt.hull);
  m.mass = mass_properties(V, opt.hull);
  m.hydrostatics = hydrostatics(m.mesh);
  if (opt.truth.model == TruthModel::independent) {
    // The truth's own ship, with its own added masses in surge, sway and yaw (MMG).
    m.ship = make_ship_physics(opt, m.mesh);
    const Vec3 a = mmg_added_masses(*m.ship);
    m.mass.added_mass.x() = a.x();
    m.mass.added_mass.y() = a.y();
    m.mass.added_inertia.z() = a.z();
  }
  // L_BWL from the mesh's waterline: where the triangles cross z = 0, from the foremost point
  // aft to the first reaching 95 % of the largest half-breadth.
  {
    std::vector<Vec2> wl;
    for (const auto& t : m.mesh.triangles)
      for (int e = 0; e < 3; ++e) {
        const Vec3& a = m.mesh.vertices[static_cast<size_t>(t[static_cast<size_t>(e)])];
        const Vec3& b = m.mesh.vertices[static_cast<size_t>(t[static_cast<size_t>((e + 1) % 3)])];
        if ((a.z() < 0.0) == (b.z() < 0.0)) continue;
        const Vec3 q = a + (b - a) * (a.z() / (a.z() - b.z()));
        wl.emplace_back(q.x(), std::abs(q.y()));
      }
    std::sort(wl.begin(), wl.end(), [](const Vec2& p, const Vec2& q) { return p.x() > q.x(); });
    double half = 0.0;
    for (const Vec2& p : wl)
      half = std::max(half, p.y());
    for (const Vec2& p : wl)
      if (p.y() >= 0.95 * half) {
        m.bow_length_95 = wl.front().x() - p.x();
        break;
      }
  }
  const MassProperties& mp = m.mass;
  const Hydrostatics& hs = m.hydrostatics;
  Vec6 M_diag;  // M_RB + M_A
  M_diag << Vec3::Constant(mp.mass) + mp.added_mass, mp.inertia + mp.added_inertia;

  // Heave/roll/pitch damping: linear at the given fraction of critical, quadratic drag.
  const double rho = V.env.water_density, g = V.env.gravity;
  const double k33 = rho * g * hs.waterplane_area;
  const double k44 = rho * g * hs.volume * hs.gm_transverse;
  const double k55 = rho * g * hs.volume * hs.gm_longitudinal;
  m.c_heave = 2.0 * opt.hull.heave_damping_ratio * std::sqrt(k33 * M_diag[2]);
  m.c_roll = 2.0 * opt.hull.roll_damping_ratio * std::sqrt(std::max(0.0, k44) * M_diag[3]);
  m.c_pitch = 2.0 * opt.hull.pitch_damping_ratio * std::sqrt(std::max(0.0, k55) * M_diag[4]);
  m.c_heave_quad = 0.5 * rho * opt.hull.heave_drag_coefficient * hs.waterplane_area;
  const double B = V.ship.beam;
  m.k_roll_quad =
      0.5 * rho * opt.hull.roll_drag_coefficient * V.ship.length_waterline * std::pow(B, 4) / 32.0;
  return m;
}

}  // namespace

HullForces::HullForces(const SimOptions& opt) : model_(make_model(opt)) {}

Vec6 HullForces::restoring(const HullState& s) const {
  const Environment& env = model_.vessel.env;
  Vec6 tau = pressure_load(model_.mesh, s.p_n, s.R_nb, env.water_density, env.gravity);
  tau.head<3>() += s.R_nb.transpose() * Vec3(0.0, 0.0, model_.mass.mass * env.gravity);  // CO = CG
  return tau;
}

HullForces::WaveKinematics HullForces::wave_kinematics(const HullState& s,
                                                       const SeaSnapshot& sea) const {
  const Vec3 cb_n = s.p_n + s.R_nb * model_.hydrostatics.centre_of_buoyancy;
  const WaterAt w = sea.water_at(cb_n);
  return {s.R_nb.transpose() * w.velocity_n, s.R_nb.transpose() * w.acceleration_n};
}

Vec6 HullForces::waves(const HullState& s, const SeaSnapshot& sea) const {
  const Environment& env = model_.vessel.env;
  const HullMesh& mesh = model_.mesh;
  thread_local std::vector<double> still, head;
  still.resize(mesh.vertices.size());
  head.resize(mesh.vertices.size());
  // The waves cannot reach a vertex more than the highest crest above the mean surface.
  const double crest = sea.crest();
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3 p = s.p_n + s.R_nb * mesh.vertices[i];
    still[i] = p.z();
    head[i] = p.z() > -crest ? p.z() + sea.dynamic_head(p) : p.z();
  }
  Vec6 tau = pressure_load_heads(mesh, head, env.water_density, env.gravity) -
             pressure_load_heads(mesh, still, env.water_density, env.gravity);
  tau(0) -= mean_added_resistance(s, sea.params());
  return tau;
}

double HullForces::mean_added_resistance(const HullState& s, const SeawayParams& sea) const {
  // Off the bow: the waves' direction (from) against the heading, wrapped to ±π.
  const double beta = std::remainder(sea.direction - s.euler.z(), 2.0 * kPi);
  if (std::abs(beta) > 0.25 * kPi || !(model_.bow_length_95 > 0.0)) return 0.0;
  const Environment& env = model_.vessel.env;
  const double B = model_.vessel.ship.beam, hs = sea.hs;
  return env.water_density * env.gravity * hs * hs * B * std::sqrt(B / model_.bow_length_95) / 16.0;
}

namespace {

// Fossen's C_A(ν) ν for a diagonal M_A (6.43)-(6.45), as the integrator applies it.
Vec6 added_mass_coriolis(const MassProperties& mp, const Vec3& v, const Vec3& w) {
  const Vec3 Av = mp.added_mass.cwiseProduct(v);
  const Vec3 Aw = mp.added_inertia.cwiseProduct(w);
  Vec6 c;
  c << w.cross(Av), v.cross(Av) + w.cross(Aw);
  return c;
}

}  // namespace

Vec6 HullForces::hydro(const HullState& s, const Vec3& current_b,
                       const WaveKinematics* wave) const {
  const HullForceModel& m = model_;
  const Vec3 v = s.v_b - current_b;  // through the water
  const Vec3& w = s.omega_b;
  Vec3 xyn;
  if (m.ship) {
    // MMG + Holtrop on the water-relative velocity; MMG's N_v holds the Munk moment, which the
    // integrator's C_A(ν) ν also applies: it is given back here, (A22 − A11) u v.
    xyn = m.ship->hull_force(v.x(), v.y(), w.z());
    xyn.z() += (m.mass.added_mass.y() - m.mass.added_mass.x()) * v.x() * v.y();
  } else {
    const double psi_dot = T_euler(s.euler).row(2).dot(w);
    xyn = shared_hull_force(m.vessel, v.x(), v.y(), psi_dot);  // eq. (36)
  }
  Vec6 tau;
  tau << xyn.x(), xyn.y(), -m.c_heave * v.z() - m.c_heave_quad * std::abs(v.z()) * v.z(),
      -m.c_roll * w.x() - m.k_roll_quad * std::abs(w.x()) * w.x(), -m.c_pitch * w.y(), xyn.z();
  if (current_b.squaredNorm() > 0.0) {
    // The integrator applies M_A ν̇ + C_A(ν) ν; in a current the radiation load is
    // M_A ν̇_r + C_A(ν_r) ν_r with ν̇_r = ν̇ + ω × ν_c (a current constant in NED).
    tau -= added_mass_coriolis(m.mass, v, w) - added_mass_coriolis(m.mass, s.v_b, w);
    tau.head<3>() -= m.mass.added_mass.cwiseProduct(w.cross(current_b));
  }
  if (wave) {
    // Relative to the orbital motion as well (after the current's correction above): C_A on
    // ν_r − ν_w instead of ν_r, the heave damping on the relative heave velocity, and
    // M_A a_w, the added mass carried along by the water's acceleration.
    const Vec3 vw = v - wave->velocity_b;
    tau -= added_mass_coriolis(m.mass, vw, w) - added_mass_coriolis(m.mass, v, w);
    tau(2) += m.c_heave * wave->velocity_b.z() +
              m.c_heave_quad * (std::abs(v.z()) * v.z() - std::abs(vw.z()) * vw.z());
    tau.head<3>() += m.mass.added_mass.cwiseProduct(wave->acceleration_b);
  }
  return tau;
}

Vec6 HullForces::wind(const Vec3& air_b) const {
  Vec3 xyn;
  if (model_.ship) {
    xyn = model_.ship->wind_force(air_b);  // Blendermann (1994)
  } else {
    const double speed = std::hypot(air_b.x(), air_b.y());
    const double angle = std::atan2(-air_b.y(), -air_b.x());  // where it comes from, from the bow
    xyn = shared_wind_force(model_.vessel, speed, angle);     // eqs. (37)-(38)
  }
  const double h = model_.wind_centre_height;
  Vec6 tau;
  tau << xyn.x(), xyn.y(), 0.0, h * xyn.y(), -h * xyn.x(), xyn.z();
  return tau;
}

}  // namespace iceload::sim
