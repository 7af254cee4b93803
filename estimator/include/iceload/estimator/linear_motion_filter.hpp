// Linear-motion UKF of §3.3: state x = (p_n, v_b, b_a), process eqs. (28)–(30) by forward Euler
// driven by the gravity-compensated acceleration a^m of eq. (15), corrected by GNSS position at
// the antenna lever arm and by its time derivative, eq. (25).
#pragma once

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/ukf.hpp"

namespace iceload {

struct LinearMotionFilterOptions {
  double sigma_gnss_horizontal = 1.0;   // m
  double sigma_gnss_vertical = 2.0;     // m
  bool use_gnss_velocity = true;        // eq. (25): Ṗ_m from differenced fixes
  double q_position = 0.01;             // m/√s, model error of eq. (28)
  double q_velocity = 0.02;             // m/s/√s, accelerometer noise and model error of eq. (29)
  double q_accel_bias = 2.0e-4;         // m/s²/√s, random walk of b_a (eq. (30))
  double init_sigma_position = 3.0;     // m
  double init_sigma_velocity = 1.0;     // m/s
  double init_sigma_accel_bias = 0.05;  // m/s²
};

class LinearMotionFilter {
 public:
  static constexpr int N = 9;
  using State = Eigen::Matrix<double, N, 1>;
  using Cov = Eigen::Matrix<double, N, N>;

  explicit LinearMotionFilter(const LinearMotionFilterOptions& options = {});

  void initialize(const Vec3& p_n, const Vec3& v_b);
  // Eqs. (28)–(30) with attitude R_nb (eqs. (31)–(32)) and a^m over dt.
  void predict(double dt, const Mat3& R_nb, const Vec3& a_m);
  // GNSS antenna position p_ant_n (local NED) with lever arm l_b, σ the options' times
  // `sigma_scale` (HDOP weighting). Returns NIS (3 dof); above `gate` the update is not applied.
  double update_position(const Vec3& p_ant_n, const Mat3& R_nb, const Vec3& l_gnss_b,
                         double gate = std::numeric_limits<double>::infinity(),
                         double sigma_scale = 1.0);
  // Ṗ_m of eq. (25) from two fixes dt apart (NED, antenna), `sigma_scale` the root mean square of
  // the two fixes' factors. Returns NIS (3 dof), gated alike.
  double update_velocity(const Vec3& v_ant_n, double dt, const Mat3& R_nb, const Vec3& omega_b,
                         const Vec3& l_gnss_b,
                         double gate = std::numeric_limits<double>::infinity(),
                         double sigma_scale = 1.0);

  Vec3 p_n() const { return ukf_.x().head<3>(); }
  Vec3 v_b() const { return ukf_.x().segment<3>(3); }
  Vec3 accel_bias() const { return ukf_.x().segment<3>(6); }
  const Cov& P() const { return ukf_.P(); }
  // Steps skipped because a factorisation failed (ukf.hpp, health.hpp).
  long factorisation_failures() const { return ukf_.factorisation_failures(); }

 private:
  LinearMotionFilterOptions opt_;
  Ukf<N> ukf_;
};

}  // namespace iceload
