// Samples as they arrive from the ship's sensors (SI, radians), and the estimate a pipeline
// returns for each IMU epoch.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/load_models.hpp"

namespace iceload {

inline constexpr int kMaxImus = 8;

struct ImuSample {
  Vec3 f_s = Vec3::Zero();      // specific force, m/s², the IMU's own axes
  Vec3 omega_s = Vec3::Zero();  // angular rate, rad/s, the IMU's own axes
};

// One reading of every IMU at the same time (the IMUs share a clock).
// An IMU whose stream has a gap at t, or reads NaN, is marked not valid (pipelines that tolerate
// faults drop it; the others never receive such an epoch).
struct ImuEpoch {
  double t = 0.0;
  int count = 0;
  std::array<ImuSample, kMaxImus> imu;
  std::array<bool, kMaxImus> valid = filled_true();

 private:
  static constexpr std::array<bool, kMaxImus> filled_true() {
    std::array<bool, kMaxImus> a{};
    a.fill(true);
    return a;
  }
};

struct GnssFix {
  double t = 0.0;
  double lat_deg = 0.0, lon_deg = 0.0, alt = 0.0;  // antenna, WGS84
  // Where the log has them (gnss.csv's optional columns): the fix quality indicator of NMEA GGA
  // (0 no fix, 1 GPS, 2 DGPS, 3 PPS, 4 RTK fixed, 5 RTK float, 6 estimated, 7 manual,
  // 8 simulation; −1 not logged) and the horizontal dilution of precision (NaN not logged).
  int fix_quality = -1;
  double hdop = std::numeric_limits<double>::quiet_NaN();
};

// A fix as the pipelines keep it: the antenna in local NED and the factor on its σ (HDOP).
struct NedFix {
  double t = 0.0;
  Vec3 p_ant_n = Vec3::Zero();
  double sigma_scale = 1.0;
};

// Whether a GGA fix quality is a measured position (1–5; −1, not logged, counts as measured).
inline bool gnss_fix_measured(int fix_quality) {
  return fix_quality == -1 || (fix_quality >= 1 && fix_quality <= 5);
}

struct HeadingSample {
  double t = 0.0;
  double heading = 0.0;  // rad, true
};

struct WindSample {
  double t = 0.0;
  double speed = 0.0;  // m/s, relative
  double angle = 0.0;  // rad, MWV relative: clockwise from the bow, where the wind comes from
};

// A speed log: the water-relative velocity of its transducer along (+ forward) and across
// (+ starboard) the hull, m/s.
struct SpeedLogSample {
  double t = 0.0;
  Vec2 v_w = Vec2::Zero();
};

struct PropulsionSample {
  double t = 0.0;
  PropulsionState state;
};

// 6-DoF load (X, Y, Z, K, M, N); DoFs a pipeline does not estimate are NaN.
inline Vec6 unestimated_load() {
  return Vec6::Constant(std::numeric_limits<double>::quiet_NaN());
}

struct Estimate {
  double t = 0.0;
  // Motion, named as truth/motion.csv.
  Vec3 p_n = Vec3::Zero();      // NED position of CO, m
  Vec3 euler = Vec3::Zero();    // roll, pitch, yaw (yaw in (−π, π]), rad
  Vec3 v_b = Vec3::Zero();      // body velocity, m/s
  Vec3 omega_b = Vec3::Zero();  // body angular rate, rad/s
  Vec3 a_b = Vec3::Zero();      // inertial acceleration of CO in body axes, m/s²
  Vec3 alpha_b = Vec3::Zero();  // angular acceleration, rad/s²
  // Intermediate "measurements" (for plots like the paper's Figs. 12–17).
  Vec2 roll_pitch_meas = Vec2::Zero();  // eqs. (16)–(17)
  Vec3 a_uncompensated = Vec3::Zero();  // a′ of eq. (14)
  Vec3 a_meas = Vec3::Zero();           // a^m of eq. (15)
  // Load components of eq. (1).
  Vec6 inertia = unestimated_load();
  Vec6 prop = unestimated_load();
  Vec6 hydro = unestimated_load();
  Vec6 wind = unestimated_load();
  Vec6 ice = unestimated_load();
  // Uncertainty and consistency (pipelines that report them; NaN otherwise).
  Vec6 ice_sigma = unestimated_load();  // standard deviation of `ice`
  // The part of ice_sigma that a 100 s mean does not average down: the load models' parameters
  // (vessel.toml [model_uncertainty], or the told-model prior) and the INS errors, both held
  // fully correlated in time (README, "estimate.csv").
  Vec6 ice_sigma_slow = unestimated_load();
  double nis_gnss = std::numeric_limits<double>::quiet_NaN();     // last GNSS update (3 dof)
  double nis_heading = std::numeric_limits<double>::quiet_NaN();  // last heading update (1 dof)
  double nis_load = std::numeric_limits<double>::quiet_NaN();     // load residual (1 dof per DoF)
  int imus_used = 0;                                              // IMUs in this epoch's solution
  Vec2 current_n = Vec2::Zero();  // the water's velocity over ground, north and east, m/s (aided)
  std::uint32_t quality = 0;      // Quality bits (quality.hpp); 0 = a healthy row
};

}  // namespace iceload
