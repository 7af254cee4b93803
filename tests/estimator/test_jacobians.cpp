// Hand-derived Jacobians against central differences (support/numerical_jacobian.hpp): the INS
// error-state transition Φ (from F), the GNSS-at-lever-arm and heading measurement Jacobians,
// ∂a_b/∂δx, the load residual's Jacobian that carries the INS uncertainty into ice_sigma, and
// the WLS virtual accelerometer's design matrix. Each tolerance says where it comes from; each
// test also shows that a wrong entry (one sign, one block) would fail it.
#include <gtest/gtest.h>

#include "iceload/estimator/aided_ins.hpp"
#include "iceload/estimator/aided_pipeline.hpp"
#include "iceload/estimator/load_models.hpp"
#include "iceload/estimator/wls_accelerometer.hpp"
#include "support/numerical_jacobian.hpp"

namespace iceload {
namespace {

using ErrorState = AidedIns::ErrorState;
constexpr int N = AidedIns::N;
constexpr double kG = 9.81;

Mat3 rot_exp(const Vec3& phi) {
  const double a = phi.norm();
  if (a == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(a, phi / a).toRotationMatrix();
}

// Log of a unit quaternion as a rotation vector.
Vec3 quat_log(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double n = q.vec().norm();
  if (n < 1e-15) return 2.0 * q.vec();
  return 2.0 * std::atan2(n, q.w()) * q.vec() / n;
}

// A ship heeled, trimmed, turning and accelerating: every block of F is non-zero.
struct InsPoint {
  Mat3 R = R_nb_from_euler(Vec3(5.0, -3.0, 40.0) * kDegToRad);
  Vec3 v_n = Vec3(4.6, 3.9, 0.1), p_n = Vec3(12.0, -7.0, 0.5);
  Vec3 f_m = Vec3(0.3, -0.2, -9.7), omega_m = Vec3(0.01, -0.02, 0.05);
};

// The nominal state after `steps` IMU intervals from the point perturbed by δx0 (the biases'
// error enters as the inputs' error: the truth sees f_m − δb_a, ω_m − δb_g), as an error δx
// against the unperturbed nominal state `nominal`.
ErrorState propagated_error(const InsPoint& x, const ErrorState& dx0, int steps, double dt,
                            const AidedIns& nominal) {
  AidedIns ins(AidedInsOptions{}, kG);
  ins.initialize(0.0, x.R * rot_exp(dx0.segment<3>(AidedIns::kTheta)),
                 x.v_n + dx0.segment<3>(AidedIns::kVel), x.p_n + dx0.segment<3>(AidedIns::kPos));
  for (int k = 0; k < steps; ++k)
    ins.propagate(dt, x.f_m - dx0.segment<3>(AidedIns::kBa),
                  x.omega_m - dx0.segment<3>(AidedIns::kBg));
  ErrorState dx;
  dx.segment<3>(AidedIns::kTheta) = quat_log(nominal.q_nb().conjugate() * ins.q_nb());
  dx.segment<3>(AidedIns::kVel) = ins.v_n() - nominal.v_n();
  dx.segment<3>(AidedIns::kPos) = ins.p_n() - nominal.p_n();
  dx.segment<3>(AidedIns::kBa) = dx0.segment<3>(AidedIns::kBa);  // random walks: held
  dx.segment<3>(AidedIns::kBg) = dx0.segment<3>(AidedIns::kBg);
  return dx;
}

TEST(InsJacobians, TransitionMatchesCentralDifferencesOfThePropagation) {
  const InsPoint x;
  const int steps = 10;
  const double dt = 0.01;  // one covariance interval of 0.1 s at 100 Hz
  AidedIns nominal(AidedInsOptions{}, kG);
  nominal.keep_history(true);
  nominal.initialize(0.0, x.R, x.v_n, x.p_n);
  for (int k = 0; k < steps; ++k)
    nominal.propagate(dt, x.f_m, x.omega_m);
  nominal.flush_covariance();
  ASSERT_EQ(nominal.nodes().size(), 2u);
  const AidedIns::Cov Phi = nominal.nodes().back().Phi;
  const AidedIns::Cov Phi_num = test::numerical_jacobian<N, N>(
      [&](const ErrorState& dx0) { return propagated_error(x, dx0, steps, dt, nominal); },
      ErrorState::Zero());
  // Φ = I + FΔt + ½(FΔt)² with F frozen at the end of the interval (Δt = 0.1 s) against the
  // exact transition of the same integrator, per block row:
  //  δθ rows: Exp(−[ω]Δt) to third order — |ω|³Δt³/6 ≈ 3e-8, and |ω|²Δt³/6 ≈ 5e-7 in the
  //    δb_g block; tolerance 2e-6.
  //  δv, δp rows: R̂ turns by |ω|Δt ≈ 5e-3 rad over the interval while F holds R̂ at its end:
  //    |f| |ω| Δt²/2 ≈ 2.6e-3; the third-order chain δp ← δv ← δθ ← δb_g, absent from the
  //    second-order Φ, is |f| Δt³/6 ≈ 1.6e-3; tolerance 5e-3, far below the entries it guards
  //    (|f| Δt ≈ 1 in δv/δθ, Δt = 0.1 in δp/δv).
  // The central differences (h = 1e-6) add ≈ 1e-9. Measured: 4.8e-7 (δθ/δb_g) and 1.8e-3 (δv/δθ).
  const double tol_theta = 2e-6, tol_vp = 5e-3;
  EXPECT_TRUE(test::jacobian_near(Phi.topRows<3>(), Phi_num.topRows<3>(), tol_theta));
  EXPECT_TRUE(test::jacobian_near(Phi.middleRows<6>(3), Phi_num.middleRows<6>(3), tol_vp));
  EXPECT_TRUE(test::jacobian_near(Phi.bottomRows<6>(), Phi_num.bottomRows<6>(), 1e-12));
  // A wrong sign in F would show: −[ω]× as +[ω]× (a 2|ω|Δt ≈ 1e-2 change in Φ_θθ) and the
  // specific-force block −R̂[f]× as +R̂[f]×.
  AidedIns::Cov wrong = Phi;
  wrong.block<3, 3>(0, 0) += 2.0 * skew(x.omega_m) * (steps * dt);
  EXPECT_FALSE(test::jacobian_near(wrong.topRows<3>(), Phi_num.topRows<3>(), tol_theta));
  wrong = Phi;
  wrong.block<3, 3>(AidedIns::kVel, AidedIns::kTheta) *= -1.0;
  EXPECT_FALSE(test::jacobian_near(wrong.middleRows<6>(3), Phi_num.middleRows<6>(3), tol_vp));
}

TEST(InsJacobians, GnssAtTheLeverArmMatchesCentralDifferences) {
  const InsPoint x;
  const Vec3 l_b(-20.0, 6.0, -25.0);  // an antenna aft, to starboard, high up
  const double dt_back = 0.3;
  // The measurement model of update_gnss: p_ant = p − dt_back v + R̂ Exp(δθ) l_b.
  auto h = [&](const ErrorState& dx) -> Vec3 {
    return x.p_n + dx.segment<3>(AidedIns::kPos) -
           dt_back * (x.v_n + dx.segment<3>(AidedIns::kVel)) +
           x.R * rot_exp(dx.segment<3>(AidedIns::kTheta)) * l_b;
  };
  const Eigen::Matrix<double, 3, N> H = AidedIns::gnss_jacobian(x.R, l_b, dt_back);
  const Eigen::Matrix<double, 3, N> H_num = test::numerical_jacobian<3, N>(h, ErrorState::Zero());
  // Exact Jacobian; the differences' round-off ε |p_ant| / h ≈ 1e-8 and the lever arm's
  // curvature h |l_b| / 6 ≈ 5e-6 ... times h: ≈ 1e-11. Tolerance 1e-7.
  EXPECT_TRUE(test::jacobian_near(H, H_num, 1e-7));
  Eigen::Matrix<double, 3, N> wrong = H;
  wrong.block<3, 3>(0, AidedIns::kTheta) *= -1.0;  // R̂[l]× for −R̂[l]×
  EXPECT_FALSE(test::jacobian_near(wrong, H_num, 1e-7));
  wrong = H;
  wrong(0, AidedIns::kVel) = 0.0;  // the back-extrapolation forgotten
  EXPECT_FALSE(test::jacobian_near(wrong, H_num, 1e-7));
}

TEST(InsJacobians, HeadingMatchesCentralDifferences) {
  const InsPoint x;
  auto h = [&](const ErrorState& dx) -> Eigen::Matrix<double, 1, 1> {
    const Mat3 R = x.R * rot_exp(dx.segment<3>(AidedIns::kTheta));
    return Eigen::Matrix<double, 1, 1>(std::atan2(R(1, 0), R(0, 0)));
  };
  const Eigen::Matrix<double, 1, N> H = AidedIns::heading_jacobian(x.R);
  const Eigen::Matrix<double, 1, N> H_num = test::numerical_jacobian<1, N>(h, ErrorState::Zero());
  // Exact Jacobian of an angle of order one: the differences' error ≈ 1e-10. Tolerance 1e-8.
  EXPECT_TRUE(test::jacobian_near(H, H_num, 1e-8));
  Eigen::Matrix<double, 1, N> wrong = H;
  wrong(0, AidedIns::kTheta + 1) *= -1.0;  // the pitch-axis term (heel and trim couple into ψ)
  EXPECT_FALSE(test::jacobian_near(wrong, H_num, 1e-8));
}

TEST(InsJacobians, SpeedLogMatchesCentralDifferences) {
  // The water velocity at the transducer, along and across: [Rᵀ (v − c) + ω × l]_{x,y}, with
  // R = R̂ Exp(δθ), v = v̂ + δv, ω = ω̂ − δb_g, in a current c.
  const InsPoint x;
  const Vec3 c_n(0.3, -0.2, 0.0), l_b(20.0, 1.0, 8.5), omega = x.omega_m;
  auto h = [&](const ErrorState& dx) -> Vec2 {
    const Mat3 R = x.R * rot_exp(dx.segment<3>(AidedIns::kTheta));
    const Vec3 v = x.v_n + dx.segment<3>(AidedIns::kVel);
    const Vec3 w = omega - dx.segment<3>(AidedIns::kBg);
    return (R.transpose() * (v - c_n) + w.cross(l_b)).head<2>();
  };
  const Eigen::Matrix<double, 2, N> H = AidedIns::speed_log_jacobian(x.R, x.v_n, c_n, l_b);
  const Eigen::Matrix<double, 2, N> H_num = test::numerical_jacobian<2, N>(h, ErrorState::Zero());
  // Linear in δv and δb_g, smooth in δθ at velocities of metres per second: the central
  // differences' error ≈ 1e-9. Tolerance 1e-7; a wrong sign of the [l]× block (≈ 8.5) or of the
  // attitude block (≈ 6) exceeds it by far.
  EXPECT_TRUE(test::jacobian_near(H, H_num, 1e-7));
  Eigen::Matrix<double, 2, N> wrong = H;
  wrong.block<2, 3>(0, AidedIns::kBg) *= -1.0;
  EXPECT_FALSE(test::jacobian_near(wrong, H_num, 1e-7));
  wrong = H;
  wrong.block<2, 3>(0, AidedIns::kTheta) *= -1.0;
  EXPECT_FALSE(test::jacobian_near(wrong, H_num, 1e-7));
}

TEST(InsJacobians, AccelerationMatchesCentralDifferences) {
  const InsPoint x;
  // a_b of the INS after one very short interval from the perturbed point: dt = 1e-6 s keeps
  // the terms the Jacobian leaves out (the one interval's rotation by ω − δb_g: g dt ≈ 1e-5 in
  // the δb_g block, g |ω| dt ≈ 5e-7 elsewhere) under the tolerance of 1e-4, which a wrong entry
  // of [g_b]× (≈ g sin 5° ≈ 0.9) or of −I exceeds by far.
  const double dt = 1e-6;
  AidedIns nominal(AidedInsOptions{}, kG);
  nominal.initialize(0.0, x.R, x.v_n, x.p_n);
  nominal.propagate(dt, x.f_m, x.omega_m);
  auto a_b = [&](const ErrorState& dx0) -> Vec3 {
    AidedIns ins(AidedInsOptions{}, kG);
    ins.initialize(0.0, x.R * rot_exp(dx0.segment<3>(AidedIns::kTheta)),
                   x.v_n + dx0.segment<3>(AidedIns::kVel), x.p_n + dx0.segment<3>(AidedIns::kPos));
    ins.propagate(dt, x.f_m - dx0.segment<3>(AidedIns::kBa),
                  x.omega_m - dx0.segment<3>(AidedIns::kBg));
    return ins.a_b();
  };
  const Eigen::Matrix<double, 3, N> J = nominal.a_b_jacobian();
  const Eigen::Matrix<double, 3, N> J_num = test::numerical_jacobian<3, N>(a_b, ErrorState::Zero());
  EXPECT_TRUE(test::jacobian_near(J, J_num, 1e-4));
  Eigen::Matrix<double, 3, N> wrong = J;
  wrong.block<3, 3>(0, AidedIns::kTheta).transposeInPlace();  // [g_b]× for −[g_b]×
  EXPECT_FALSE(test::jacobian_near(wrong, J_num, 1e-4));
}

TEST(LoadJacobians, ResidualMatchesCentralDifferencesInTheInsError) {
  VesselParams vessel = oden_vessel();
  vessel.seakeeping.present = true;  // the roll restoring's hand-derived term too
  vessel.seakeeping.roll_inertia = 13e6 * 11.0 * 11.0;
  vessel.seakeeping.gm_transverse = 1.5;
  vessel.seakeeping.roll_damping_ratio = 0.05;
  AidedPipeline aided(vessel, PipelineOptions{});
  aided.on_wind({0.0, 12.0, 135.0 * kDegToRad});
  PropulsionSample prop;
  prop.state = {{120.0, 110.0}, {1.0, 0.9}, {5.0 * kDegToRad, 5.0 * kDegToRad}};
  aided.on_propulsion(prop);
  const Vec3 euler = Vec3(5.0, -3.0, 40.0) * kDegToRad;
  const Mat3 R = R_nb_from_euler(euler);
  const Vec3 a_b(0.1, -0.05, 0.02), alpha_b(1e-4, -2e-4, 3e-4), v_b(6.0, 0.4, 0.05);
  const Vec3 omega_b(0.01, -0.02, 0.02), g_n(0.0, 0.0, vessel.env.gravity);
  // The motion the INS reports at the perturbed state (aided_ins.hpp): a_b = f̂ + R̂ᵀ g_n, so
  // δa_b comes from the attitude and δb_a; v_b = R̂ᵀ v_n; ω_b = ω_m − b_g; the Euler angles.
  auto residual = [&](const ErrorState& dx) -> Vec4 {
    const Mat3 Rp = R * rot_exp(dx.segment<3>(AidedIns::kTheta));
    const Vec3 a = a_b + (Rp.transpose() - R.transpose()) * g_n - dx.segment<3>(AidedIns::kBa);
    const Vec3 v = Rp.transpose() * (R * v_b + dx.segment<3>(AidedIns::kVel));
    const Vec3 w = omega_b - dx.segment<3>(AidedIns::kBg);
    return aided.motion_residual(a, alpha_b, v, w, euler_from_R_nb(Rp));
  };
  const Eigen::Matrix<double, 4, N> J = aided.residual_jacobian(a_b, alpha_b, v_b, omega_b, euler);
  const Eigen::Matrix<double, 4, N> J_num =
      test::numerical_jacobian<4, N>(residual, ErrorState::Zero());
  // The pipeline's chain leaves out one term: the yaw damping's dependence on heel and trim
  // through ψ̇ = (sin φ q + cos φ r) / cos θ (hydro N is a function of ψ̇, and the chain
  // differentiates in ω_b only). Measured here, −∂N_hydro/∂ψ̇ · ∂ψ̇/∂δθ, it is ≈ 2 % of the yaw
  // row's largest entry (≈ 6e7 N m/rad at q = −0.02 rad/s); added back, the rest must agree.
  const auto psi_dot = [&](const Vec3& dtheta) {
    return (T_euler(euler_from_R_nb(R * rot_exp(dtheta))) * omega_b).z();
  };
  const auto hydro_N = [&](double r) { return hydrodynamic_load(vessel, v_b.x(), v_b.y(), r).z(); };
  const double r0 = psi_dot(Vec3::Zero()), hr = 1e-6;
  const double dN_dr = (hydro_N(r0 + hr) - hydro_N(r0 - hr)) / (2.0 * hr);
  const Eigen::Matrix<double, 1, 3> dr_dtheta = test::numerical_jacobian<1, 3>(
      [&](const Vec3& d) { return Eigen::Matrix<double, 1, 1>(psi_dot(d)); }, Vec3::Zero());
  Eigen::Matrix<double, 4, N> J_full = J;
  J_full.block<1, 3>(3, AidedIns::kTheta) -= dN_dr * dr_dtheta;
  // Row by row relative to the row's largest entry (N, N m per unit error, up to ≈ 3e9). The
  // pipeline differentiates the load models by central differences of its own (steps 1e-4 in
  // a_b, v_b and 1e-6 in ω_b): exact for the quadratic Coriolis, Munk and drag terms; on the
  // smooth B-series and ITTC-57 terms h² |f'''| ≈ 1e-8 relative at most; the round-off of both
  // differences ≈ 1e-11 (measured). Tolerance 1e-7 of the row's largest entry.
  const double tol = 1e-7;
  auto row_near = [&](const Eigen::Matrix<double, 4, N>& A, int i) {
    const double scale = J_num.row(i).cwiseAbs().maxCoeff();
    return test::jacobian_near(A.row(i) / scale, J_num.row(i) / scale, tol);
  };
  for (int i = 0; i < 4; ++i)
    EXPECT_TRUE(row_near(J_full, i)) << "row " << i;
  // The omitted term itself is well above the tolerance (the test sees it).
  EXPECT_FALSE(row_near(J, 3));
  // A wrong sign in any of the chain's blocks (attitude, velocity, biases) shows.
  for (int block : {AidedIns::kTheta, AidedIns::kVel, AidedIns::kBa, AidedIns::kBg}) {
    Eigen::Matrix<double, 4, N> wrong = J_full;
    wrong.middleCols<3>(block) *= -1.0;
    bool any_fails = false;
    for (int i = 0; i < 4; ++i)
      any_fails = any_fails || !row_near(wrong, i);
    EXPECT_TRUE(any_fails) << "block " << block;
  }
}

TEST(WlsAccelerometer, DesignMatrixInvertsTheRigidBodyModel) {
  // The solve inverts y_i = f_i − ω × (ω × l_i) = [I −[l_i]×] (f_0, α): through the forward
  // model of every IMU, ∂ solve / ∂ (f_0, α) must be the identity. The map is linear, so a
  // larger step (1e-3) leaves only round-off, ε |y| cond / h ≈ 1e-10; tolerance 1e-8.
  std::vector<Vec3> l;
  for (const ImuMount& m : oden_vessel().imus)
    l.push_back(m.lever_arm_b);
  const WlsAccelerometer wls(l, std::vector<double>(l.size(), 0.01));
  const Vec3 omega(0.01, -0.03, 0.05);
  auto through = [&](const Vec6& z) -> Vec6 {
    std::array<Vec3, kMaxImus> f;
    for (size_t i = 0; i < l.size(); ++i)
      f[i] = z.head<3>() + z.tail<3>().cross(l[i]) + omega.cross(omega.cross(l[i]));
    return wls.solve(std::span<const Vec3>(f.data(), l.size()), omega, wls.all_mask());
  };
  Vec6 z0;
  z0 << 0.3, -0.2, -9.7, 1e-3, -2e-3, 5e-4;
  const Mat6 J = test::numerical_jacobian<6, 6>(through, z0, 1e-3);
  EXPECT_TRUE(test::jacobian_near(Mat6(Mat6::Identity()), J, 1e-8));
  Mat6 wrong = Mat6::Identity();
  wrong(3, 3) = 1.0 + 1e-6;  // a one-in-a-million error in one entry
  EXPECT_FALSE(test::jacobian_near(wrong, J, 1e-8));
}

}  // namespace
}  // namespace iceload
