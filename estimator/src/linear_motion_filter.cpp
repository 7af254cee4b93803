#include "iceload/estimator/linear_motion_filter.hpp"

namespace iceload {

using Vec3Res = Eigen::Matrix<double, 3, 1>;

LinearMotionFilter::LinearMotionFilter(const LinearMotionFilterOptions& options) : opt_(options) {}

void LinearMotionFilter::initialize(const Vec3& p_n, const Vec3& v_b) {
  State x;
  x << p_n, v_b, Vec3::Zero();
  State sd;
  sd << Vec3::Constant(opt_.init_sigma_position), Vec3::Constant(opt_.init_sigma_velocity),
      Vec3::Constant(opt_.init_sigma_accel_bias);
  ukf_.reset(x, sd.cwiseAbs2().asDiagonal());
}

void LinearMotionFilter::predict(double dt, const Mat3& R_nb, const Vec3& a_m) {
  State q;
  q << Vec3::Constant(opt_.q_position), Vec3::Constant(opt_.q_velocity),
      Vec3::Constant(opt_.q_accel_bias);
  const Cov Q = (q.cwiseAbs2() * dt).asDiagonal();
  // Eqs. (28)–(30) are linear in the state (the attitude and a^m are inputs), so the unscented
  // transform is exact in closed form: x ← F x + B a^m, P ← F P Fᵀ + Q.
  Cov F = Cov::Identity();
  F.block<3, 3>(0, 3) = dt * R_nb;               // eq. (28)
  F.block<3, 3>(3, 6) = -dt * Mat3::Identity();  // eq. (29), a = a^m − b_a
  ukf_.predict_linear(F, Q);                     // eq. (30): b_a held
  ukf_.x().segment<3>(3) += dt * a_m;
}

double LinearMotionFilter::update_position(const Vec3& p_ant_n, const Mat3& R_nb,
                                           const Vec3& l_gnss_b, double gate, double sigma_scale) {
  const Vec3 offset_n = R_nb * l_gnss_b;
  const Vec3 sd = sigma_scale * Vec3(opt_.sigma_gnss_horizontal, opt_.sigma_gnss_horizontal,
                                     opt_.sigma_gnss_vertical);
  const Mat3 R = sd.cwiseAbs2().asDiagonal();
  return ukf_.update<3>([&](const State& x) { return Vec3Res(x.head<3>() + offset_n); }, p_ant_n, R,
                        [](const Vec3Res& a, const Vec3Res& b) { return Vec3Res(a - b); }, gate);
}

double LinearMotionFilter::update_velocity(const Vec3& v_ant_n, double dt, const Mat3& R_nb,
                                           const Vec3& omega_b, const Vec3& l_gnss_b, double gate,
                                           double sigma_scale) {
  // Differencing two fixes: the noise is √2 σ_p / Δt per axis.
  const Vec3 sd =
      std::sqrt(2.0) * sigma_scale / dt *
      Vec3(opt_.sigma_gnss_horizontal, opt_.sigma_gnss_horizontal, opt_.sigma_gnss_vertical);
  const Mat3 R = sd.cwiseAbs2().asDiagonal();
  const Vec3 lever_n = R_nb * omega_b.cross(l_gnss_b);  // antenna velocity from rotation
  return ukf_.update<3>([&](const State& x) { return Vec3Res(R_nb * x.segment<3>(3) + lever_n); },
                        v_ant_n, R,
                        [](const Vec3Res& a, const Vec3Res& b) { return Vec3Res(a - b); }, gate);
}

}  // namespace iceload
