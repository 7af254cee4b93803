// GNSS-aided inertial navigation at CO (the aided pipeline, step 2): an error-state
// (multiplicative) extended Kalman filter. The nominal state — attitude q_nb, velocity v_n and
// position p_n of CO (local NED), accelerometer bias b_a and gyro bias b_g (body axes, of the
// virtual accelerometer at CO and of the mean gyro) — is integrated from every IMU epoch; the
// 15-dimensional error state δx = (δθ, δv, δp, δb_a, δb_g), with the true attitude
// R_nb = R̂_nb Exp(δθ) (body-frame perturbation, Solà 2017 §7), carries the covariance and is
// corrected by GNSS position at the antenna lever arm and by the gyrocompass, then folded back
// into the nominal state. Nothing assumes that the ship is not accelerating: the direction of
// gravity is known from the attitude, and the attitude from the gyros held by GNSS.
//
// Continuous error dynamics (ω̂ = ω_m − b̂_g, f̂ = f_m − b̂_a):
//   δθ̇ = −[ω̂]× δθ − δb_g − w_g
//   δv̇ = −R̂ [f̂]× δθ − R̂ δb_a − R̂ w_a
//   δṗ = δv
//   δḃ_a = w_ba,  δḃ_g = w_bg   (random walks)
// The covariance is propagated with Φ = I + F Δt + ½ (F Δt)² over `covariance_interval` (the
// error dynamics are slow against 100 Hz), the nominal state at every epoch.
// Numerical health (health.hpp): an update whose S = H P Hᵀ + R fails its Cholesky factorisation
// is skipped (no correction; P stays the propagated one, the last good) and counted; the RTS
// pass uses gain zero at a node whose predicted covariance fails its factorisation.
#pragma once

#include <Eigen/Geometry>

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/spool.hpp"

namespace iceload {

struct AidedInsOptions {
  // Defaults: four MEMS IMUs of the industrial class (60 µg/√Hz, 40 µg, 0.007 °/s/√Hz, 8 °/h),
  // averaged (noise / 2), the Gauss–Markov bias instabilities as random walks σ √(2/τ), τ = 100 s.
  double accel_noise = 3.0e-4;             // m/s²/√Hz, virtual accelerometer at CO (VRW)
  double gyro_noise = 6.0e-5;              // rad/s/√Hz, mean gyro (ARW)
  double accel_bias_walk = 3.0e-5;         // m/s²/√s
  double gyro_bias_walk = 3.0e-6;          // rad/s/√s
  double sigma_gnss_horizontal = 0.5;      // m
  double sigma_gnss_vertical = 1.0;        // m
  double sigma_heading = 0.2 * kDegToRad;  // gyrocompass: twice its 0.1° static accuracy
  double covariance_interval = 0.1;        // s
  bool earth_rotation = false;             // gyros see Earth's rate (real logs; the simulator's
                                           // world does not rotate)
  double init_sigma_roll_pitch = 2.0 * kDegToRad;
  double init_sigma_heading = 1.0 * kDegToRad;
  double init_sigma_velocity = 0.5;      // m/s
  double init_sigma_position = 1.0;      // m
  double init_sigma_accel_bias = 0.002;  // m/s² (0.2 mg: a MEMS turn-on bias)
  double init_sigma_gyro_bias = 2.0e-3;  // rad/s
};

class AidedIns {
 public:
  static constexpr int N = 15;
  using Cov = Eigen::Matrix<double, N, N>;
  using ErrorState = Eigen::Matrix<double, N, 1>;
  // One covariance epoch, kept for the RTS smoother: Φ from the previous node, the covariance
  // predicted to this node and filtered by every update at it, and the sum of the corrections
  // those updates folded into the nominal state.
  struct Node {
    double t = 0.0;
    Cov Phi = Cov::Identity(), P_pred = Cov::Zero(), P_filt = Cov::Zero();
    ErrorState delta = ErrorState::Zero();
  };
  // Error-state blocks.
  static constexpr int kTheta = 0, kVel = 3, kPos = 6, kBa = 9, kBg = 12;

  AidedIns(const AidedInsOptions& options, double gravity, double latitude_deg = 0.0);

  // Starts the filter at time t.
  void initialize(double t, const Mat3& R_nb, const Vec3& v_n, const Vec3& p_n);
  double time() const { return t_; }

  // Keep every node (≈ 5.5 kB each, one per covariance interval or update time; spooled to disk)
  // for smooth().
  void keep_history(bool keep) { keep_history_ = keep; }
  const Spool<Node>& nodes() const { return nodes_; }
  // Number of nodes so far (counted whether or not they are kept).
  long node_count() const { return node_count_; }
  // The RTS pass (Rauch–Tung–Striebel in error-state form): for every kept node the smoothed
  // error of the filtered nominal state, e_k = C_k (e_{k+1} + δ_{k+1}), C_k = P_k Φᵀ P⁻_{k+1}⁻¹,
  // and its covariance.
  struct SmoothedNode {
    double t = 0.0;  // the node's
    ErrorState error = ErrorState::Zero();
    Cov P = Cov::Zero();
    bool fallback = false;  // P⁻_{k+1} did not factorise: C_k = 0 (the filtered node kept)
  };
  ReversedSpool<SmoothedNode> smooth() const;
  bool initialized() const { return initialized_; }

  // One IMU interval of length dt ending now: f_b specific force at CO and ω_b (both means over
  // the interval, body axes, as measured).
  void propagate(double dt, const Vec3& f_b, const Vec3& omega_b);
  // Brings the covariance up to the nominal state's time (done before every update).
  void flush_covariance();

  // GNSS antenna position (local NED) at lever arm l_b, `dt_back` seconds before now (≥ 0; the
  // fix is compared with the nominal position extrapolated back), its σ the options' times
  // `sigma_scale` (HDOP weighting). Returns the NIS (3 dof); above `gate` the update is not
  // applied (the innovation gate).
  double update_gnss(const Vec3& p_ant_n, const Vec3& l_b, double dt_back = 0.0,
                     double gate = std::numeric_limits<double>::infinity(),
                     double sigma_scale = 1.0);
  // A true jump (a run of gated fixes): the position's covariance set to σ² per axis,
  // uncorrelated, then the fix applied ungated — the position restarts at the fixes.
  void reset_position(const Vec3& p_ant_n, const Vec3& l_b, double dt_back, double sigma,
                      double sigma_scale = 1.0);
  // Gyrocompass heading (rad). Returns the NIS (1 dof), gated alike.
  double update_heading(double heading, double dt_back = 0.0,
                        double gate = std::numeric_limits<double>::infinity());
  // A speed log at lever arm l_b: the water velocity along and across the hull,
  // z = [R̂ᵀ (v_n − c_n) + ω_b × l_b]_{x,y}, with the current c_n (NED, m/s) taken as known and
  // σ per axis. Returns the NIS (2 dof).
  double update_speed_log(const Vec2& v_w, const Vec3& current_n, const Vec3& l_b, double sigma);
  // Updates skipped so far because S did not factorise (they return NaN for the NIS).
  long factorisation_failures() const { return failures_; }

  // Measurement Jacobians ∂z/∂δx at the nominal attitude R_nb (hand-derived; tested against
  // central differences): the antenna position at l_b seen dt_back earlier, and the heading.
  static Eigen::Matrix<double, 3, N> gnss_jacobian(const Mat3& R_nb, const Vec3& l_b,
                                                   double dt_back);
  static Eigen::Matrix<double, 1, N> heading_jacobian(const Mat3& R_nb);
  // ∂z/∂δx of update_speed_log: R̂ᵀ in δv, [R̂ᵀ(v_n − c_n)]× in δθ, [l_b]× in δb_g.
  static Eigen::Matrix<double, 2, N> speed_log_jacobian(const Mat3& R_nb, const Vec3& v_n,
                                                        const Vec3& current_n, const Vec3& l_b);

  const Eigen::Quaterniond& q_nb() const { return q_nb_; }
  Mat3 R_nb() const { return q_nb_.toRotationMatrix(); }
  const Vec3& v_n() const { return v_n_; }
  const Vec3& p_n() const { return p_n_; }
  const Vec3& accel_bias() const { return b_a_; }
  const Vec3& gyro_bias() const { return b_g_; }
  const Cov& P() const { return P_; }
  // Angular rate of the body relative to NED, bias- (and Earth-rate-) corrected, last epoch.
  const Vec3& omega_b() const { return omega_b_; }
  // Inertial acceleration of CO in body axes, a_b = f̂ + R̂ᵀ g_n (minus Coriolis on a rotating
  // Earth), last epoch; and the Jacobian of its error with respect to δx (the slowly varying
  // part of its uncertainty): δa_b = [R̂ᵀ g_n]× δθ − δb_a.
  const Vec3& a_b() const { return a_b_; }
  Eigen::Matrix<double, 3, N> a_b_jacobian() const { return a_b_jacobian(q_nb_, gravity_); }
  static Eigen::Matrix<double, 3, N> a_b_jacobian(const Eigen::Quaterniond& q_nb, double gravity);

 private:
  AidedInsOptions opt_;
  double gravity_;
  Vec3 omega_ie_n_ = Vec3::Zero();
  bool initialized_ = false;
  Eigen::Quaterniond q_nb_ = Eigen::Quaterniond::Identity();
  Vec3 v_n_ = Vec3::Zero(), p_n_ = Vec3::Zero(), b_a_ = Vec3::Zero(), b_g_ = Vec3::Zero();
  Cov P_ = Cov::Zero();
  double t_ = 0.0;
  bool keep_history_ = false;
  long node_count_ = 0;
  long failures_ = 0;
  Spool<Node> nodes_;
  void add_node(const Cov& Phi);
  Vec3 omega_b_ = Vec3::Zero(), a_b_ = Vec3::Zero();
  // Averages over the pending covariance interval.
  double pending_dt_ = 0.0;
  Vec3 pending_f_ = Vec3::Zero(), pending_omega_ = Vec3::Zero();

  void inject(const Eigen::Matrix<double, N, 1>& dx);
  template <int M>
  double update(const Eigen::Matrix<double, M, 1>& residual, const Eigen::Matrix<double, M, N>& H,
                const Eigen::Matrix<double, M, M>& R,
                double gate = std::numeric_limits<double>::infinity());
};

}  // namespace iceload
