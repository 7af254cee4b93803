// The seed paper's method (§2–3), equation by equation:
//   IMU axes → body axes (installation angles, §4.2.1)
//   → z′ = G⁻¹ a_mc (eq. (13)) → φ_m, θ_m (eqs. (16)–(17))
//   → attitude UKF (eqs. (18)–(24)) with gyros, α^m and the gyrocompass
//   → gravity compensation a^m with the estimated attitude (eqs. (15), (31)–(32))
//   → linear-motion UKF (eqs. (25)–(30)) with GNSS
//   → loads of §3.4 and the ice load as the residual of eq. (1).
// Its approximations are kept as written (no Coriolis term in eq. (1); v̇ = a in eq. (27);
// roll and pitch from a′ assume no sustained acceleration); the testbed measures their cost.
#pragma once

#include <optional>

#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/geodetic.hpp"
#include "iceload/estimator/pipeline.hpp"
#include "iceload/estimator/virtual_accelerometer.hpp"

namespace iceload {

class PaperPipeline final : public Pipeline {
 public:
  PaperPipeline(const VesselParams& vessel, const PipelineOptions& options);

  PipelineKind kind() const override { return PipelineKind::paper; }
  std::array<bool, 6> estimated_dofs() const override {
    return {true, true, false, false, false, true};
  }

  void on_gnss(const GnssFix& fix) override;
  void on_heading(const HeadingSample& sample) override;
  void on_wind(const WindSample& sample) override;
  void on_propulsion(const PropulsionSample& sample) override;
  bool on_imu(const ImuEpoch& epoch, Estimate& out) override;

  const AttitudeFilter& attitude() const { return attitude_; }
  const LinearMotionFilter& linear() const { return linear_; }
  const VirtualAccelerometer& virtual_accelerometer() const { return accel_; }

 private:
  void advance_linear(double t);
  bool step_imu(const ImuEpoch& epoch, Estimate& out);
  // Counts the filters' new factorisation failures at t into health_ and the next row's quality.
  void note_failures(double t);
  // Tells a gated update: the first, each power of ten, and every reset.
  void tell_gate(double t, const char* what, const InnovationGate& gate,
                 InnovationGate::Verdict verdict);

  VesselParams vessel_;
  PipelineOptions options_;
  const BSeries& bseries_;
  VirtualAccelerometer accel_;
  std::array<Mat3, kMaxImus> R_bs_;  // sensor → body, from the installation angles
  AttitudeFilter attitude_;
  InnovationGate gnss_gate_, heading_gate_;  // innovation gates (innovation_gate.hpp)
  LinearMotionFilter linear_;
  std::optional<LocalNed> ned_;

  bool attitude_ready_ = false, linear_ready_ = false;
  double t_attitude_ = 0.0, t_linear_ = 0.0;
  std::optional<HeadingSample> heading_;
  std::optional<WindSample> wind_;
  std::optional<PropulsionSample> propulsion_;
  std::optional<NedFix> last_fix_;
  // Inputs of the next linear-motion prediction (forward Euler uses the previous epoch's).
  Mat3 R_nb_last_ = Mat3::Identity();
  Vec3 a_m_last_ = Vec3::Zero();
  Vec3 omega_last_ = Vec3::Zero();
  // Numerical health: failures already counted, quality bits for the next row.
  long seen_attitude_failures_ = 0, seen_linear_failures_ = 0;
  std::uint32_t pending_quality_ = 0;
};

}  // namespace iceload
