// Load models of §3.4 in surge, sway and yaw. A 3-DoF load is (X, Y, N) in body axes about CO,
// newtons and newton-metres. Shared by the estimator (what it believes) and the simulator (truth),
// each with its own VesselParams.
#pragma once

#include <array>

#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/propulsion_state.hpp"
#include "iceload/estimator/vessel.hpp"

namespace iceload {

// One propeller–rudder unit at an operating point (eq. (34) and the actuator-disk inflow).
struct PropellerUnit {
  double thrust = 0.0;         // T_p, N, along +x body
  double advance_speed = 0.0;  // u_a = (1 − w) u, m/s
  double slipstream = 0.0;     // u_s, m/s
  double rudder_inflow = 0.0;  // u_r, m/s
  double rudder_drag = 0.0;    // D_r, N (positive opposes forward flow)
  double rudder_lift = 0.0;    // L_r, N along +y body
};

struct PropulsionLoad {
  Vec3 tau = Vec3::Zero();  // (X, Y, N), eq. (35)
  std::array<PropellerUnit, 2> unit;
};

// T = ρ D⁴ K_T |n| n generalised to reversed rpm and reversed pitch: see BSeries::kt.
double propeller_thrust(const PropulsionParams& p, const Environment& env, const BSeries& bseries,
                        double rpm, double pd, double advance_speed);

// Eqs. (34)–(35) at surge speed u.
PropulsionLoad propulsion_load(const VesselParams& vessel, const BSeries& bseries,
                               const PropulsionState& cmd, double u);

// ITTC-57 friction line C_F = 0.075 / (log10 Rn − 2)², with Rn clamped to min_reynolds.
double ittc57_friction(double speed, double length, double viscosity, double min_reynolds);

// Eq. (36), signs chosen so that every drag and damping term opposes the motion. `psi_dot` is
// the heading rate ψ̇ of the paper's yaw damping term.
Vec3 hydrodynamic_load(const VesselParams& vessel, double u, double v, double psi_dot);

// Eqs. (37)–(38) with the relative wind of NMEA MWV: speed and angle (rad) clockwise from the
// bow of where the wind comes from. A wind from starboard pushes to port (Y < 0).
Vec3 wind_load(const VesselParams& vessel, double speed, double angle);

// The inertia term M V̇ of eq. (1) in surge, sway and yaw: (1.1 m a_x, 2.0 m a_y, I_zz α_z).
Vec3 inertia_load(const VesselParams& vessel, double a_x, double a_y, double alpha_z);

// The left-hand side of Newton's law for the hull with diagonal added mass at CO = CG, Fossen
// (6.1): M_RB ν̇ + C_RB(ν) ν + M_A ν̇ + C_A(ν) ν, written with the inertial acceleration of CO
// a_b = v̇ + ω × v (what an accelerometer senses once gravity is removed):
//   force  = m a_b + A_t (a_b − ω × v) + ω × (A_t v)
//   moment = (I + A_r) α + ω × ((I + A_r) ω) + v × (A_t v)
// (A_t = diag(A11, A22, A33), A_r = diag(A44, A55, A66)). The paper's eq. (1) keeps only
// (1.1 m a_x, 2.0 m a_y, I_zz α_z); the others are the Coriolis–centripetal and Munk terms.
struct RigidBodyModel {
  double mass = 0.0;
  Vec3 inertia = Vec3::Zero();        // I_xx, I_yy, I_zz about CO
  Vec3 added_mass = Vec3::Zero();     // A11, A22, A33
  Vec3 added_inertia = Vec3::Zero();  // A44, A55, A66
};
// From the ship's particulars: surge/sway added mass, yaw inertia and added inertia; roll and
// pitch inertia and added inertia from [seakeeping] when present (else zero, which leaves X, Y
// and N exact up to the (I_yy − I_xx) p q and (A55 − A44) p q terms of N). Heave added mass is
// not in vessel.toml (zero: it enters X only through q w).
RigidBodyModel rigid_body_model(const VesselParams& vessel);
Vec6 newton_inertia_load(const RigidBodyModel& model, const Vec3& a_b, const Vec3& alpha_b,
                         const Vec3& v_b, const Vec3& omega_b);

// The roll moments other than inertia and ice, from [seakeeping]: hydrostatic restoring
// −m g GM_T sin φ, linear and quadratic roll damping at roll rate p, and the roll moments of the
// lateral propulsion and wind forces at their heights (K = −z_shaft Y_prop + h_wind Y_wind).
struct RollMoments {
  double restoring = 0.0, damping = 0.0, prop = 0.0, wind = 0.0;
};
RollMoments roll_moments(const VesselParams& vessel, double roll, double p, double prop_y,
                         double wind_y);

// Eq. (46), Palmer & Croasdale managed-ice surge load (N).
struct ManagedIceParams {
  double ambient_pressure = 4.0e3;      // σ, Pa
  double cohesion = 2.0e3;              // c, Pa
  double friction = 0.1;                // μ, ice–ice
  double bow_angle = 15.0 * kDegToRad;  // β, rad
};
double palmer_croasdale_load(const ManagedIceParams& ice, double beam, double length,
                             double thickness);

}  // namespace iceload
