// Attitude UKF of §3.2: state x = (Θ, ω, α, b_ω, b_α), process eqs. (20)–(24) by forward Euler,
// measurements φ_m, θ_m of eqs. (16)–(17), the gyros' ω_m = ω + b_ω, the virtual
// accelerometer's α^m = α + b_α (eq. (15)) and the gyrocompass heading ψ.
#pragma once

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/ukf.hpp"

namespace iceload {

// Standard deviations; process noises are densities (per √s) of random walks.
struct AttitudeFilterOptions {
  double sigma_roll_pitch_meas = 1.0 * kDegToRad;  // φ_m, θ_m: accelerometer noise and the
                                                   // ship's own accelerations (eqs. (16)–(17))
  double sigma_gyro = 0.002;                       // rad/s, white noise of the mean of the gyros
  double sigma_alpha_meas = 0.003;                 // rad/s², white noise of α^m
  double sigma_heading = 0.2 * kDegToRad;          // gyrocompass
  double q_euler = 1.0e-4;                         // rad/√s, model error of eq. (20)
  double q_omega = 2.0e-4;                         // rad/s/√s, model error of eq. (21)
  double q_alpha = 2.0e-3;                         // rad/s²/√s, random walk of α (eq. (22))
  double q_gyro_bias = 1.0e-5;                     // rad/s/√s (eq. (23))
  double q_alpha_bias = 1.0e-5;                    // rad/s²/√s (eq. (24))
  double init_sigma_roll_pitch = 2.0 * kDegToRad;
  double init_sigma_heading = 1.0 * kDegToRad;
  double init_sigma_omega = 0.01;
  double init_sigma_alpha = 0.01;
  double init_sigma_gyro_bias = 0.005;
  double init_sigma_alpha_bias = 0.005;
};

class AttitudeFilter {
 public:
  static constexpr int N = 15;
  using State = Eigen::Matrix<double, N, 1>;
  using Cov = Eigen::Matrix<double, N, N>;

  explicit AttitudeFilter(const AttitudeFilterOptions& options = {});

  void initialize(const Vec3& euler, const Vec3& omega_b);
  // Eqs. (20)–(24) over dt.
  void predict(double dt);
  // Eqs. (16)–(17) roll/pitch, ω_m and α^m at one IMU epoch. Returns NIS (8 dof).
  double update_imu(double roll_m, double pitch_m, const Vec3& omega_m, const Vec3& alpha_m);
  // Gyrocompass heading (rad). Returns NIS (1 dof).
  // Returns the NIS; above `gate` the update is not applied.
  double update_heading(double heading, double gate = std::numeric_limits<double>::infinity());

  Vec3 euler() const { return ukf_.x().head<3>(); }  // ψ unwrapped (continuous)
  Vec3 omega() const { return ukf_.x().segment<3>(3); }
  Vec3 alpha() const { return ukf_.x().segment<3>(6); }
  Vec3 gyro_bias() const { return ukf_.x().segment<3>(9); }
  Vec3 alpha_bias() const { return ukf_.x().segment<3>(12); }
  const State& x() const { return ukf_.x(); }
  const Cov& P() const { return ukf_.P(); }
  // Steps skipped because a factorisation failed (ukf.hpp, health.hpp).
  long factorisation_failures() const { return ukf_.factorisation_failures(); }

 private:
  AttitudeFilterOptions opt_;
  Ukf<N> ukf_;
};

}  // namespace iceload
