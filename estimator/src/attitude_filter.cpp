#include "iceload/estimator/attitude_filter.hpp"

namespace iceload {

AttitudeFilter::AttitudeFilter(const AttitudeFilterOptions& options) : opt_(options) {}

void AttitudeFilter::initialize(const Vec3& euler, const Vec3& omega_b) {
  State x = State::Zero();
  x.head<3>() = euler;
  x.segment<3>(3) = omega_b;
  Eigen::Matrix<double, N, 1> sd;
  sd << Vec3::Constant(opt_.init_sigma_roll_pitch), Vec3::Constant(opt_.init_sigma_omega),
      Vec3::Constant(opt_.init_sigma_alpha), Vec3::Constant(opt_.init_sigma_gyro_bias),
      Vec3::Constant(opt_.init_sigma_alpha_bias);
  sd(2) = opt_.init_sigma_heading;
  ukf_.reset(x, sd.cwiseAbs2().asDiagonal());
}

void AttitudeFilter::predict(double dt) {
  Eigen::Matrix<double, N, 1> q;
  q << Vec3::Constant(opt_.q_euler), Vec3::Constant(opt_.q_omega), Vec3::Constant(opt_.q_alpha),
      Vec3::Constant(opt_.q_gyro_bias), Vec3::Constant(opt_.q_alpha_bias);
  const Cov Q = (q.cwiseAbs2() * dt).asDiagonal();
  // Eqs. (20)–(24) as f(x) = A x + E h(Θ, ω): h = Δ T(Θ) ω (eq. (20)) is the only nonlinear part;
  // A adds Δ α to ω (eq. (21)) and holds α, b_ω, b_α (eqs. (22)–(24)).
  using Vec6a = Eigen::Matrix<double, 6, 1>;
  ukf_.predict_separable<6, 3>(
      [dt](const Vec6a& a) -> Vec3 { return dt * T_euler(a.head<3>()) * a.tail<3>(); },
      [dt](State& x) { x.segment<3>(3) += dt * x.segment<3>(6); },
      [dt](Cov& P) {  // P ← A P Aᵀ: rows, then columns
        P.middleRows<3>(3) += dt * P.middleRows<3>(6);
        P.middleCols<3>(3) += dt * P.middleCols<3>(6);
      },
      Q);
}

double AttitudeFilter::update_imu(double roll_m, double pitch_m, const Vec3& omega_m,
                                  const Vec3& alpha_m) {
  using Vec8 = Eigen::Matrix<double, 8, 1>;
  Vec8 z;
  z << roll_m, pitch_m, omega_m, alpha_m;
  Vec8 sd;
  sd << opt_.sigma_roll_pitch_meas, opt_.sigma_roll_pitch_meas, Vec3::Constant(opt_.sigma_gyro),
      Vec3::Constant(opt_.sigma_alpha_meas);
  const Eigen::Matrix<double, 8, 8> R = sd.cwiseAbs2().asDiagonal();
  // h(x) = (φ, θ, ω + b_ω, α + b_α) is linear, H selects and adds states: the unscented update
  // is exact in closed form, with P Hᵀ and H P Hᵀ formed from columns of P.
  const Cov& P = ukf_.P();
  const State& x = ukf_.x();
  Eigen::Matrix<double, N, 8> PHt;
  PHt.col(0) = P.col(0);
  PHt.col(1) = P.col(1);
  PHt.middleCols<3>(2) = P.middleCols<3>(3) + P.middleCols<3>(9);
  PHt.middleCols<3>(5) = P.middleCols<3>(6) + P.middleCols<3>(12);
  Eigen::Matrix<double, 8, 8> S;  // H (P Hᵀ) + R
  S.row(0) = PHt.row(0);
  S.row(1) = PHt.row(1);
  S.middleRows<3>(2) = PHt.middleRows<3>(3) + PHt.middleRows<3>(9);
  S.middleRows<3>(5) = PHt.middleRows<3>(6) + PHt.middleRows<3>(12);
  S += R;
  Vec8 h;
  h << x(0), x(1), x.segment<3>(3) + x.segment<3>(9), x.segment<3>(6) + x.segment<3>(12);
  Vec8 innovation = z - h;
  innovation(0) = wrap_pi(innovation(0));
  return ukf_.update_linear_from<8>(PHt, S, innovation);
}

double AttitudeFilter::update_heading(double heading, double gate) {
  using Vec1 = Eigen::Matrix<double, 1, 1>;
  const Vec1 z(heading);
  const Eigen::Matrix<double, 1, 1> R(opt_.sigma_heading * opt_.sigma_heading);
  Eigen::Matrix<double, 1, N> H = Eigen::Matrix<double, 1, N>::Zero();
  H(0, 2) = 1.0;  // linear: the unscented update is exact in closed form
  return ukf_.update_linear<1>(H, Vec1(wrap_pi(z(0) - ukf_.x()(2))), R, gate);
}

}  // namespace iceload
