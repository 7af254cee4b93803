// The state a substep passes between the World's components: the hull's rigid-body state, the
// loads on it, and the samples that became due (docs/simulator.md, "The World's components").
#pragma once

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "iceload/estimator/geometry.hpp"

namespace iceload::sim {

struct HullState {
  Vec3 p_n = Vec3::Zero();  // CO position, NED, m
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Vec3 v_n = Vec3::Zero();  // CO velocity, NED, m/s
  Vec3 h_n = Vec3::Zero();  // rigid-body angular momentum about CO, NED, N m s
  // Derived from the above (kept consistent by the integrator).
  Mat3 R_nb = Mat3::Identity();
  Vec3 v_b = Vec3::Zero();      // (u, v, w)
  Vec3 omega_b = Vec3::Zero();  // (p, q, r)
  Vec3 euler = Vec3::Zero();    // (φ, θ, ψ)
};

// The loads of one substep, body axes about CO, (X, Y, Z, K, M, N).
struct LoadSet {
  Vec6 ice = Vec6::Zero();         // Bullet contact impulses / substep
  Vec6 hydro = Vec6::Zero();       // MMG + Holtrop (or eq. (36)) in X, Y, N; damping in Z, K, M
  Vec6 restoring = Vec6::Zero();   // hydrostatic pressure + gravity
  Vec6 prop = Vec6::Zero();        // propellers and rudders, with roll/pitch moments of the shaft
                                   // height (eqs. (34)-(35) with the estimator truth)
  Vec6 wind = Vec6::Zero();        // Blendermann (or eqs. (37)-(38)), roll/pitch of the wind centre
  Vec6 added_mass = Vec6::Zero();  // −M_A ν̇ − C_A(ν) ν
  Vec3 rudder = Vec3::Zero();      // X, Y, N of the rudders: part of prop (independent truth)
  Vec6 wave = Vec6::Zero();        // the incident waves' Froude–Krylov load ([waves])
  Vec6 total() const { return ice + hydro + restoring + prop + wind + added_mass + wave; }
  int contacts = 0;  // hull contact points with a positive normal impulse
};

// A sample ready for a log at the end of the last substep (t = World::time()).
struct Samples {
  std::vector<std::array<double, 6>> imu;  // per IMU: fx, fy, fz, wx, wy, wz (empty: none due)
  bool imu_due = false;
  bool gnss_due = false;
  std::array<double, 3> gnss{};   // lat, lon (deg), alt (m)
  double gnss_fix_quality = 1.0;  // GGA fix quality indicator (1 GPS, 0 no fix)
  double gnss_hdop = 0.0;
  bool heading_due = false;
  double heading = 0.0;  // deg, [0, 360)
  bool wind_due = false;
  std::array<double, 2> wind{};  // m/s, deg
  bool propulsion_due = false;
  std::array<double, 6> propulsion{};  // rpm p/s, pd p/s, rudder p/s (deg)
  bool shaft_logged = false;           // the independent truth's shafts: torque and power
  std::array<double, 4> shaft{};       // torque p/s (N m), power p/s (W), with the propulsion
  bool speed_log_due = false;
  std::array<double, 2> speed_log{};  // m/s through the water, along and across
  bool truth_due = false;
  std::array<double, 18> motion{};  // truth/motion.csv after t
  std::array<double, 37> loads{};   // truth/loads.csv after t
  std::array<double, 3> rudder{};   // rudder_X, rudder_Y, rudder_N (independent truth only)
  std::array<double, 6> wave{};     // wave_X … wave_N ([waves] only)
};

}  // namespace iceload::sim
