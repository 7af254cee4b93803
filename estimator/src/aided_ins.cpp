#include "iceload/estimator/aided_ins.hpp"

#include <Eigen/Cholesky>
#include <limits>

namespace iceload {
namespace {

constexpr double kEarthRate = 7.2921150e-5;  // rad/s (WGS84)

// Exp of a rotation vector as a unit quaternion.
Eigen::Quaterniond quat_exp(const Vec3& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
}

}  // namespace

AidedIns::AidedIns(const AidedInsOptions& options, double gravity, double latitude_deg)
    : opt_(options), gravity_(gravity) {
  if (opt_.earth_rotation) {
    const double lat = latitude_deg * kDegToRad;
    omega_ie_n_ = kEarthRate * Vec3(std::cos(lat), 0.0, -std::sin(lat));
  }
}

void AidedIns::initialize(double t, const Mat3& R_nb, const Vec3& v_n, const Vec3& p_n) {
  t_ = t;
  q_nb_ = Eigen::Quaterniond(R_nb).normalized();
  v_n_ = v_n;
  p_n_ = p_n;
  b_a_.setZero();
  b_g_.setZero();
  P_.setZero();
  const double rp = opt_.init_sigma_roll_pitch, hd = opt_.init_sigma_heading;
  // Roll/pitch/heading uncertainty in NED, carried to the body-frame error δθ = R̂ᵀ δθ_n.
  const Mat3 P_theta_n = Vec3(rp * rp, rp * rp, hd * hd).asDiagonal();
  P_.block<3, 3>(kTheta, kTheta) = R_nb.transpose() * P_theta_n * R_nb;
  P_.block<3, 3>(kVel, kVel)
      .diagonal()
      .setConstant(opt_.init_sigma_velocity * opt_.init_sigma_velocity);
  P_.block<3, 3>(kPos, kPos)
      .diagonal()
      .setConstant(opt_.init_sigma_position * opt_.init_sigma_position);
  P_.block<3, 3>(kBa, kBa).diagonal().setConstant(opt_.init_sigma_accel_bias *
                                                  opt_.init_sigma_accel_bias);
  P_.block<3, 3>(kBg, kBg).diagonal().setConstant(opt_.init_sigma_gyro_bias *
                                                  opt_.init_sigma_gyro_bias);
  pending_dt_ = 0.0;
  initialized_ = true;
  nodes_.clear();
  node_count_ = 0;
  add_node(Cov::Identity());
}

void AidedIns::add_node(const Cov& Phi) {
  ++node_count_;
  if (!keep_history_) return;
  Node n;
  n.t = t_;
  n.Phi = Phi;
  n.P_pred = P_;
  n.P_filt = P_;
  nodes_.push_back(n);
}

void AidedIns::propagate(double dt, const Vec3& f_m, const Vec3& omega_m) {
  t_ += dt;
  const Mat3 R0 = q_nb_.toRotationMatrix();
  // Body rate relative to NED and the specific force, bias-corrected.
  omega_b_ = omega_m - b_g_ - R0.transpose() * omega_ie_n_;
  const Vec3 f_b = f_m - b_a_;
  // Attitude over the interval; specific force rotated at its midpoint.
  const Eigen::Quaterniond q_mid = q_nb_ * quat_exp(0.5 * dt * omega_b_);
  q_nb_ = (q_nb_ * quat_exp(dt * omega_b_)).normalized();
  const Vec3 g_n(0.0, 0.0, gravity_);
  const Vec3 a_n = q_mid * f_b + g_n - 2.0 * omega_ie_n_.cross(v_n_);
  p_n_ += dt * v_n_ + 0.5 * dt * dt * a_n;
  v_n_ += dt * a_n;
  a_b_ = q_nb_.conjugate() * a_n;
  // The covariance follows over longer intervals with the mean inputs.
  pending_f_ += dt * f_b;
  pending_omega_ += dt * omega_b_;
  pending_dt_ += dt;
  if (pending_dt_ >= opt_.covariance_interval) flush_covariance();
}

void AidedIns::flush_covariance() {
  if (pending_dt_ <= 0.0) return;
  const double dt = pending_dt_;
  const Vec3 f = pending_f_ / dt, w = pending_omega_ / dt;
  const Mat3 R = q_nb_.toRotationMatrix();
  Cov F = Cov::Zero();
  F.block<3, 3>(kTheta, kTheta) = -skew(w);
  F.block<3, 3>(kTheta, kBg) = -Mat3::Identity();
  F.block<3, 3>(kVel, kTheta) = -R * skew(f);
  F.block<3, 3>(kVel, kBa) = -R;
  F.block<3, 3>(kPos, kVel) = Mat3::Identity();
  const Cov Fdt = F * dt;
  const Cov Phi = Cov::Identity() + Fdt + 0.5 * Fdt * Fdt;
  // Discrete process noise (white accelerations integrate into position as dt³/3).
  Cov Q = Cov::Zero();
  const double qa = opt_.accel_noise * opt_.accel_noise, qg = opt_.gyro_noise * opt_.gyro_noise;
  Q.block<3, 3>(kTheta, kTheta).diagonal().setConstant(qg * dt);
  Q.block<3, 3>(kVel, kVel).diagonal().setConstant(qa * dt);
  Q.block<3, 3>(kPos, kPos).diagonal().setConstant(qa * dt * dt * dt / 3.0);
  Q.block<3, 3>(kPos, kVel).diagonal().setConstant(qa * dt * dt / 2.0);
  Q.block<3, 3>(kVel, kPos).diagonal().setConstant(qa * dt * dt / 2.0);
  Q.block<3, 3>(kBa, kBa).diagonal().setConstant(opt_.accel_bias_walk * opt_.accel_bias_walk * dt);
  Q.block<3, 3>(kBg, kBg).diagonal().setConstant(opt_.gyro_bias_walk * opt_.gyro_bias_walk * dt);
  // Coefficient-based products: at 15 × 15, faster than Eigen's blocked (packing) kernel.
  const Cov PhiP = Phi.lazyProduct(P_);
  P_ = PhiP.lazyProduct(Phi.transpose()) + Q;
  P_ = 0.5 * (P_ + P_.transpose());
  add_node(Phi);
  pending_dt_ = 0.0;
  pending_f_.setZero();
  pending_omega_.setZero();
}

template <int M>
double AidedIns::update(const Eigen::Matrix<double, M, 1>& residual,
                        const Eigen::Matrix<double, M, N>& H, const Eigen::Matrix<double, M, M>& R,
                        double gate) {
  flush_covariance();
  using MatMN = Eigen::Matrix<double, M, N>;
  const MatMN HP = H * P_;
  const Eigen::Matrix<double, M, M> S = HP * H.transpose() + R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  // A failed factorisation (S not positive definite, or not finite) skips the update.
  if (llt.info() != Eigen::Success || !llt.matrixLLT().allFinite()) {
    ++failures_;
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double nis = residual.dot(llt.solve(residual));
  if (!(nis <= gate)) return nis;  // gated: not applied
  const Eigen::Matrix<double, N, M> K = llt.solve(HP).transpose();
  // Joseph form keeps P symmetric and positive.
  const Cov IKH = Cov::Identity() - K * H;
  const Cov IKHP = IKH.lazyProduct(P_);
  P_ = IKHP.lazyProduct(IKH.transpose()) + K * R * K.transpose();
  const ErrorState dx = K * residual;
  inject(dx);
  if (keep_history_) {
    nodes_.back().delta += dx;
    nodes_.back().P_filt = P_;
  }
  return nis;
}

void AidedIns::inject(const Eigen::Matrix<double, N, 1>& dx) {
  const Vec3 dtheta = dx.segment<3>(kTheta);
  q_nb_ = (q_nb_ * quat_exp(dtheta)).normalized();
  v_n_ += dx.segment<3>(kVel);
  p_n_ += dx.segment<3>(kPos);
  b_a_ += dx.segment<3>(kBa);
  b_g_ += dx.segment<3>(kBg);
  // Reset of the attitude error's covariance to the new nominal attitude (Solà eq. 287):
  // P ← G P Gᵀ with G the identity but for G_θθ = I − ½[δθ]×, so only the attitude rows and
  // columns change.
  const Mat3 G = Mat3::Identity() - 0.5 * skew(dtheta);
  const Eigen::Matrix<double, 3, N> rows = G * P_.middleRows<3>(kTheta);
  P_.middleRows<3>(kTheta) = rows;
  const Eigen::Matrix<double, N, 3> cols = P_.middleCols<3>(kTheta) * G.transpose();
  P_.middleCols<3>(kTheta) = cols;
}

double AidedIns::update_gnss(const Vec3& p_ant_n, const Vec3& l_b, double dt_back, double gate,
                             double sigma_scale) {
  const Mat3 R = q_nb_.toRotationMatrix();
  const Vec3 predicted = p_n_ - dt_back * v_n_ + R * l_b;
  const Eigen::Matrix<double, 3, N> H = gnss_jacobian(R, l_b, dt_back);
  Mat3 Rm = Mat3::Zero();
  Rm.diagonal() << opt_.sigma_gnss_horizontal * opt_.sigma_gnss_horizontal,
      opt_.sigma_gnss_horizontal * opt_.sigma_gnss_horizontal,
      opt_.sigma_gnss_vertical * opt_.sigma_gnss_vertical;
  Rm *= sigma_scale * sigma_scale;
  return update<3>(p_ant_n - predicted, H, Rm, gate);
}

void AidedIns::reset_position(const Vec3& p_ant_n, const Vec3& l_b, double dt_back, double sigma,
                              double sigma_scale) {
  flush_covariance();
  P_.middleRows<3>(kPos).setZero();
  P_.middleCols<3>(kPos).setZero();
  P_.block<3, 3>(kPos, kPos) = sigma * sigma * Mat3::Identity();
  update_gnss(p_ant_n, l_b, dt_back, std::numeric_limits<double>::infinity(), sigma_scale);
}

Eigen::Matrix<double, 3, AidedIns::N> AidedIns::gnss_jacobian(const Mat3& R, const Vec3& l_b,
                                                              double dt_back) {
  // p_ant = p − dt_back v + R̂ Exp(δθ) l_b: ∂/∂δθ = −R̂ [l_b]×.
  Eigen::Matrix<double, 3, N> H = Eigen::Matrix<double, 3, N>::Zero();
  H.block<3, 3>(0, kTheta) = -R * skew(l_b);
  H.block<3, 3>(0, kPos) = Mat3::Identity();
  H.block<3, 3>(0, kVel) = -dt_back * Mat3::Identity();
  return H;
}

Eigen::Matrix<double, 1, AidedIns::N> AidedIns::heading_jacobian(const Mat3& R) {
  // ψ = atan2(R₁₀, R₀₀); with R = R̂ (I + [δθ]×), dR_{i0} = R̂_{i1} δθ_z − R̂_{i2} δθ_y.
  const double n2 = R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0);
  Eigen::Matrix<double, 1, N> H = Eigen::Matrix<double, 1, N>::Zero();
  H(0, kTheta + 1) = -(R(0, 0) * R(1, 2) - R(1, 0) * R(0, 2)) / n2;
  H(0, kTheta + 2) = (R(0, 0) * R(1, 1) - R(1, 0) * R(0, 1)) / n2;
  return H;
}

Eigen::Matrix<double, 2, AidedIns::N> AidedIns::speed_log_jacobian(const Mat3& R, const Vec3& v_n,
                                                                   const Vec3& current_n,
                                                                   const Vec3& l_b) {
  // v_w = Rᵀ (v − c) + ω × l with R = R̂ Exp(δθ), v = v̂ + δv, ω = ω̂ − δb_g:
  // Rᵀ x ≈ R̂ᵀ x + [R̂ᵀ x]× δθ, and ω × l = −[l]× ω.
  Eigen::Matrix<double, 3, N> H = Eigen::Matrix<double, 3, N>::Zero();
  H.block<3, 3>(0, kTheta) = skew(R.transpose() * (v_n - current_n));
  H.block<3, 3>(0, kVel) = R.transpose();
  H.block<3, 3>(0, kBg) = skew(l_b);
  return H.topRows<2>();
}

double AidedIns::update_speed_log(const Vec2& v_w, const Vec3& current_n, const Vec3& l_b,
                                  double sigma) {
  const Mat3 R = q_nb_.toRotationMatrix();
  const Vec3 predicted = R.transpose() * (v_n_ - current_n) + omega_b_.cross(l_b);
  const Eigen::Matrix<double, 2, N> H = speed_log_jacobian(R, v_n_, current_n, l_b);
  const Eigen::Matrix2d Rm = Eigen::Matrix2d::Identity() * sigma * sigma;
  return update<2>(v_w - predicted.head<2>(), H, Rm);
}

double AidedIns::update_heading(double heading, double dt_back, double gate) {
  const Mat3 R = q_nb_.toRotationMatrix();
  const Eigen::Matrix<double, 1, N> H = heading_jacobian(R);
  const double psi_rate = (T_euler(euler_from_R_nb(R)) * omega_b_).z();
  const double predicted = std::atan2(R(1, 0), R(0, 0)) - dt_back * psi_rate;
  Eigen::Matrix<double, 1, 1> r, Rm;
  r(0) = wrap_pi(heading - predicted);
  Rm(0) = opt_.sigma_heading * opt_.sigma_heading;
  return update<1>(r, H, Rm, gate);
}

ReversedSpool<AidedIns::SmoothedNode> AidedIns::smooth() const {
  ReversedSpool<SmoothedNode> out;
  if (nodes_.empty()) return out;
  // Backward, newest node first; `next` and `after` are node k + 1 and its smoothed value.
  Node next = nodes_[nodes_.size() - 1];
  SmoothedNode after;
  after.t = next.t;
  after.P = next.P_filt;
  out.push_front(after);
  for (size_t k = nodes_.size() - 1; k-- > 0;) {
    const Node now = nodes_[k];
    SmoothedNode s;
    s.t = now.t;
    const Eigen::LLT<Cov> llt(next.P_pred);
    if (llt.info() != Eigen::Success || !llt.matrixLLT().allFinite()) {
      // Gain zero: the node keeps its filtered value and covariance.
      s.P = now.P_filt;
      s.fallback = true;
    } else {
      // C = P_k Φᵀ P⁻¹  ⇔  Cᵀ = P⁻¹ Φ P_k (P symmetric).
      const Cov C = llt.solve(next.Phi * now.P_filt).transpose();
      s.error = C * (after.error + next.delta);
      s.P = now.P_filt + C * (after.P - next.P_pred) * C.transpose();
      s.P = (0.5 * (s.P + s.P.transpose())).eval();
    }
    out.push_front(s);
    after = s;
    next = now;
  }
  return out;
}

Eigen::Matrix<double, 3, AidedIns::N> AidedIns::a_b_jacobian(const Eigen::Quaterniond& q_nb,
                                                             double gravity) {
  Eigen::Matrix<double, 3, N> J = Eigen::Matrix<double, 3, N>::Zero();
  const Vec3 g_b = q_nb.conjugate() * Vec3(0.0, 0.0, gravity);
  J.block<3, 3>(0, kTheta) = skew(g_b);
  J.block<3, 3>(0, kBa) = -Mat3::Identity();
  return J;
}

}  // namespace iceload
