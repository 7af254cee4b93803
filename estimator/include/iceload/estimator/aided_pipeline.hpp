// The aided pipeline (`--pipeline aided`): iceload's improvement on the paper's method.
//   IMU axes → body axes (installation angles after calibration)
//   → virtual accelerometer at CO by weighted least squares with the gyro rate (f_0, α), any
//     three or more working IMUs (WlsAccelerometer)
//   → GNSS-aided error-state INS (AidedIns): attitude, velocity, position, biases — gravity is
//     removed with the INS attitude, with no assumption that the ship is not accelerating
//   → Newton's law with the full rigid-body and added-mass model (Fossen (6.1): M ν̇ + C(ν) ν,
//     the Coriolis–centripetal and Munk terms the paper leaves out) minus the load models of §3.4
//     → the residual, measured by the load filter (LoadFilter) whose state is the ice load
//   → ice load and its standard deviation; NIS of every update; IMU fault handling.
// Estimated DoFs: surge, sway, yaw, and roll when vessel.toml has [seakeeping] (the hydrostatic
// restoring, roll damping and inertia); heave and pitch are not observable with these sensors
// (docs/accuracy.md).
#pragma once

#include <deque>
#include <optional>

#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/geodetic.hpp"
#include "iceload/estimator/load_filter.hpp"
#include "iceload/estimator/model_parameters.hpp"
#include "iceload/estimator/pipeline.hpp"
#include "iceload/estimator/wls_accelerometer.hpp"

namespace iceload {

// The bias of the WLS angular acceleration (IMU misalignment and accelerometer biases seen
// through the lever arms), per axis a two-state Kalman filter: ω_{k+1} = ω_k + (α_k − b) Δt,
// b a random walk, measured by the bias-corrected mean gyro. The integral of α must follow the
// gyros, so a constant b shows within seconds.
class AlphaBiasFilter {
 public:
  explicit AlphaBiasFilter(double bias_walk) : q_(bias_walk * bias_walk) {}
  void initialize(const Vec3& omega, double sigma_bias);
  // One epoch: α from the WLS (variance per axis), the gyro rate (variance per axis).
  void update(double dt, const Vec3& alpha, const Vec3& alpha_var, const Vec3& omega_gyro,
              const Vec3& gyro_var);
  const Vec3& bias() const { return b_; }

 private:
  double q_;
  Vec3 omega_ = Vec3::Zero(), b_ = Vec3::Zero();
  std::array<Eigen::Matrix2d, 3> P_{};
};

// A windowed mean of a filter's NIS against its χ² expectation (k dof). Only the side that
// matters for trusting the reported uncertainty is flagged: a mean above 2k (the filter is
// overconfident: innovations larger than it predicts). A mean well below k (conservative noise
// settings) is visible in the nis_* columns.
class NisMonitor {
 public:
  NisMonitor(std::string name, double dof, double window)
      : name_(std::move(name)), dof_(dof), window_(window) {}
  // Adds one NIS at time t; returns a message when the windowed mean rises above 2k or falls
  // back (not during the first window, while the filter settles).
  std::optional<std::string> add(double t, double nis);
  double mean() const { return mean_; }

 private:
  std::string name_;
  double dof_, window_;
  double mean_ = 0.0, t_first_ = 0.0, t_last_ = 0.0, n_eff_ = 0.0;
  bool started_ = false, outside_ = false;
};

class AidedPipeline final : public Pipeline {
 public:
  AidedPipeline(const VesselParams& vessel, const PipelineOptions& options);
  // It points into itself (model_params_ into model_vessel_): not copied.
  AidedPipeline(const AidedPipeline&) = delete;
  AidedPipeline& operator=(const AidedPipeline&) = delete;

  PipelineKind kind() const override { return PipelineKind::aided; }
  // X, Y, N; and K when the vessel has a [seakeeping] table.
  std::array<bool, 6> estimated_dofs() const override { return dofs_; }
  bool tolerates_imu_faults() const override { return true; }
  bool reports_uncertainty() const override { return true; }
  bool can_smooth() const override { return true; }
  void keep_history() override;
  void smooth(const std::function<RowReader()>& open_causal,
              const std::vector<std::string>& columns,
              const std::function<void(const std::vector<double>&)>& write) override;

  void on_gnss(const GnssFix& fix) override;
  void on_heading(const HeadingSample& sample) override;
  void on_wind(const WindSample& sample) override;
  void on_propulsion(const PropulsionSample& sample) override;
  // With a speed log: the current (water over ground) is its reading against the GNSS-aided
  // velocity, averaged over current_time; the loads' hydrodynamics use the velocity through the
  // water; in a GNSS outage the log aids the INS velocity, the current held.
  void on_speed_log(const SpeedLogSample& sample) override;
  const Vec3& current_n() const { return current_n_; }
  bool on_imu(const ImuEpoch& epoch, Estimate& out) override;

  const AidedIns& ins() const { return ins_; }
  const WlsAccelerometer& virtual_accelerometer() const { return wls_; }
  uint32_t imu_mask() const { return mask_; }
  // The Newton residual inertia − prop − hydro (X, Y, K, N) at a motion state, and its Jacobian
  // with respect to the INS error state as the pipeline uses it (hand-derived chain on central
  // differences of the load models; tested against central differences in δx). Need a wind and
  // a propulsion sample.
  Vec4 motion_residual(const Vec3& a_b, const Vec3& alpha_b, const Vec3& v_b, const Vec3& omega_b,
                       const Vec3& euler) const;
  Eigen::Matrix<double, 4, AidedIns::N> residual_jacobian(const Vec3& a_b, const Vec3& alpha_b,
                                                          const Vec3& v_b, const Vec3& omega_b,
                                                          const Vec3& euler) const;

 private:
  // Surge, sway and yaw components of eq. (1) at a motion state.
  // (X, Y, K, N)
  struct PlanarLoads {
    Vec4 inertia, prop, hydro, wind;
  };
  // Their Jacobians with respect to the INS error state (wind does not depend on it).
  struct LoadJacobians {
    using Mat = Eigen::Matrix<double, 4, AidedIns::N>;
    Mat inertia = Mat::Zero(), prop = Mat::Zero(), hydro = Mat::Zero();
    Mat residual() const { return inertia - prop - hydro; }
  };
  // The variance (X, Y, K, N) of prop + hydro from the models' parameter covariance (model_).
  Vec4 model_variance(const Vec3& v_b, const Vec3& omega_b, const Vec3& euler);
  // What the smoother needs of each estimate row.
  struct RowRecord {
    long node = 0;  // INS node (and Jacobians) the row belongs to
    Vec4 variance;  // white variance of the residual (X, Y, K, N)
  };

  uint32_t select_imus(const ImuEpoch& epoch);
  bool step_imu(const ImuEpoch& epoch, Estimate& out);
  // Counts the filters' new factorisation failures at t into health_ and the next row's quality.
  void note_failures(double t);
  void apply_aiding(double t);
  PlanarLoads planar_loads(const Vec3& a_b, const Vec3& alpha_b, const Vec3& v_b,
                           const Vec3& omega_b, const Vec3& euler) const;
  // What planar_loads needs of the attitude and the wind alone, made once for the Jacobians'
  // many evaluations at one attitude; `inertia_only`: the other loads left zero.
  struct LoadFrame {
    Mat3 R_nb, T;  // R_nb(Θ) and T(Θ)
    Vec3 wind;     // the wind load
  };
  LoadFrame load_frame(const Vec3& euler) const;
  PlanarLoads planar_loads(const Vec3& a_b, const Vec3& alpha_b, const Vec3& v_b,
                           const Vec3& omega_b, const Vec3& euler, const LoadFrame& frame,
                           bool inertia_only = false) const;
  // `da_b` = ∂a_b/∂δx at the INS attitude (AidedIns::a_b_jacobian).
  LoadJacobians load_jacobians(const Vec3& a_b, const Vec3& alpha_b, const Vec3& v_b,
                               const Vec3& omega_b, const Vec3& euler, const Mat3& R_nb,
                               const Eigen::Matrix<double, 3, AidedIns::N>& da_b) const;

  VesselParams vessel_;
  AidedOptions opt_;
  const BSeries& bseries_;
  // How well the load models' parameters are known: vessel.toml [model_uncertainty], or the
  // told-model prior (model_parameters.hpp) when the vessel has none.
  ModelUncertainty model_;
  struct ModelParam {
    double* value;    // the field of model_vessel_
    bool propulsion;  // in the propulsion load (else the hydrodynamic one)
  };
  VesselParams model_vessel_;  // the told load model, perturbed parameter by parameter
  std::vector<ModelParam> model_params_;
  WlsAccelerometer wls_;
  std::array<Mat3, kMaxImus> R_bs_;
  RigidBodyModel body_;
  std::array<bool, 6> dofs_;
  AidedIns ins_;
  LoadFilter load_;
  std::optional<LocalNed> ned_;

  // IMU health: in use, and since when a dropped one has been valid again.
  uint32_t mask_ = 0;  // IMUs with valid samples (select_imus)
  std::array<double, kMaxImus> valid_since_{};
  bool unusable_reported_ = false;

  double t_ins_ = 0.0, t_load_ = 0.0;
  std::optional<HeadingSample> heading_, pending_heading_;
  std::optional<WindSample> wind_;
  std::optional<PropulsionSample> propulsion_;
  std::optional<NedFix> last_fix_, pending_fix_;
  std::optional<NedFix> init_fix_;
  std::optional<SpeedLogSample> pending_log_;
  Vec3 current_n_ = Vec3::Zero();  // water over ground, NED (zero without a speed log)
  double current_weight_ = 0.0;    // samples in the current's mean so far (1/n, then dt/τ)
  std::optional<double> last_log_t_;
  long dropped_logs_ = 0;  // implausible speed-log readings dropped
  // Angular-acceleration bias of the WLS solution against the differentiated gyros.
  AlphaBiasFilter alpha_bias_;
  double nis_gnss_ = std::nan(""), nis_heading_ = std::nan("");
  NisMonitor gnss_monitor_, heading_monitor_;
  ImuFaultDetector fault_detector_;          // IMUs that do not fit the others
  InnovationGate gnss_gate_, heading_gate_;  // innovation gates (innovation_gate.hpp)
  double hdop_nominal_;                      // [gates] hdop_nominal: the HDOP of σ_gnss
  std::optional<double> t_gnss_used_;        // the last fix applied
  double t_fault_ = std::nan("");
  // Uncertainty from the INS, refreshed at each covariance node.
  long jacobian_node_ = -1;
  LoadJacobians jacobians_;
  Vec4 slow_variance_ = Vec4::Zero();   // INS errors through the loads
  Vec4 model_variance_ = Vec4::Zero();  // the parameters through the loads
  double t_model_ = -1e300;             // when model_variance_ was last computed
  // Numerical health: failures already counted, quality bits for the next row.
  long seen_ins_failures_ = 0, seen_load_failures_ = 0;
  std::uint32_t pending_quality_ = 0;
  // History for the smoother.
  bool keep_history_ = false;
  // By INS node: the load Jacobians and the parameters' variance.
  struct NodeRecord {
    LoadJacobians jacobians;
    Vec4 model_variance = Vec4::Zero();
  };
  Spool<NodeRecord> node_records_;
  Spool<RowRecord> rows_;
};

}  // namespace iceload
