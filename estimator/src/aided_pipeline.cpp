#include "iceload/estimator/aided_pipeline.hpp"

#include <fmt/format.h>

#include "iceload/estimator/error.hpp"

namespace iceload {
namespace {

// The DoFs the aided pipeline models, (X, Y, K, N), as indices into (X, Y, Z, K, M, N).
constexpr std::array<int, 4> kLoadDofs = {0, 1, 3, 5};
constexpr std::array<const char*, 4> kLoadDofNames = {"X", "Y", "K", "N"};

Vec6 to_dof6(const Vec4& xykn) {
  Vec6 load = unestimated_load();
  for (size_t j = 0; j < kLoadDofs.size(); ++j)
    load(kLoadDofs[j]) = xykn(static_cast<int>(j));
  return load;
}

std::vector<Vec3> lever_arms(const VesselParams& vessel) {
  std::vector<Vec3> l;
  for (const ImuMount& m : vessel.imus)
    l.push_back(m.lever_arm_b);
  return l;
}

std::vector<double> accel_sigmas(const VesselParams& vessel, const AidedOptions& o) {
  if (o.imu_sigma_accel.empty()) return std::vector<double>(vessel.imus.size(), o.sigma_accel);
  if (o.imu_sigma_accel.size() != vessel.imus.size()) {
    throw InputError(fmt::format("aided.imu_sigma_accel: {} values for {} IMUs",
                                 o.imu_sigma_accel.size(), vessel.imus.size()));
  }
  return o.imu_sigma_accel;
}

double latitude_of(const VesselParams& v) {
  return v.gnss.has_origin ? v.gnss.origin_lat_deg : 0.0;
}

}  // namespace

void AlphaBiasFilter::initialize(const Vec3& omega, double sigma_bias) {
  omega_ = omega;
  b_.setZero();
  for (Eigen::Matrix2d& P : P_)
    P << 1e-4, 0.0, 0.0, sigma_bias * sigma_bias;
}

void AlphaBiasFilter::update(double dt, const Vec3& alpha, const Vec3& alpha_var,
                             const Vec3& omega_gyro, const Vec3& gyro_var) {
  for (int i = 0; i < 3; ++i) {
    // Predict: x = (ω, b), Φ = [1 −Δt; 0 1], α's noise into ω, the walk into b.
    Eigen::Matrix2d& P = P_[static_cast<size_t>(i)];
    omega_(i) += (alpha(i) - b_(i)) * dt;
    Eigen::Matrix2d Phi;
    Phi << 1.0, -dt, 0.0, 1.0;
    P = Phi * P * Phi.transpose();
    P(0, 0) += alpha_var(i) * dt * dt;
    P(1, 1) += q_ * dt;
    // Update with the gyro: H = [1 0].
    const double S = P(0, 0) + gyro_var(i);
    const Vec2 K = P.col(0) / S;
    const double r = omega_gyro(i) - omega_(i);
    omega_(i) += K(0) * r;
    b_(i) += K(1) * r;
    P -= K * P.row(0);
  }
}

std::optional<std::string> NisMonitor::add(double t, double nis) {
  // Exponentially weighted mean over `window` seconds (effective sample count n_eff).
  const double a = started_ ? std::min(1.0, (t - t_last_) / window_) : 1.0;
  mean_ += a * (nis - mean_);
  n_eff_ = started_ ? (1.0 - a) * n_eff_ + 1.0 : 1.0;
  if (!started_) t_first_ = t;
  t_last_ = t;
  started_ = true;
  if (n_eff_ < 10.0 || t - t_first_ < window_) return std::nullopt;
  const bool outside = mean_ > 2.0 * dof_;
  if (outside == outside_) return std::nullopt;
  outside_ = outside;
  return outside ? fmt::format(
                       "{} NIS mean {:.2f} over the last {:.0f} s is above 2 × {:.0f}: "
                       "the filter is overconfident",
                       name_, mean_, window_, dof_)
                 : fmt::format("{} NIS mean back below 2 × {:.0f} ({:.2f})", name_, dof_, mean_);
}

AidedPipeline::AidedPipeline(const VesselParams& vessel, const PipelineOptions& options)
    : vessel_(vessel),
      opt_(options.aided),
      bseries_(BSeries::standard()),
      model_(vessel.model_uncertainty.present ? vessel.model_uncertainty
                                              : told_model_prior(vessel)),
      wls_(lever_arms(vessel), accel_sigmas(vessel, options.aided), options.max_condition),
      body_(rigid_body_model(vessel)),
      dofs_{true, true, false, vessel.seakeeping.present, false, true},
      ins_(options.aided.ins, vessel.env.gravity, latitude_of(vessel)),
      load_(options.aided.load_bandwidth, dofs_),
      alpha_bias_(options.aided.alpha_bias_walk),
      gnss_monitor_("GNSS", 3.0, options.aided.nis_window),
      heading_monitor_("heading", 1.0, options.aided.nis_window),
      fault_detector_(lever_arms(vessel), accel_sigmas(vessel, options.aided),
                      options.aided.sigma_gyro, options.aided.imu_faults),
      gnss_gate_(3, options.gates.p_gnss, options.gates.gnss_reset_after),
      heading_gate_(1, options.gates.p_heading, options.gates.heading_reset_after),
      hdop_nominal_(options.gates.hdop_nominal) {
  for (size_t k = 0; k < vessel_.imus.size(); ++k) {
    R_bs_[k] = R_nb_from_euler(vessel_.imus[k].installation);
  }
  mask_ = wls_.all_mask();
  // The load model's copy the parameter Jacobian perturbs, and each parameter's field in it.
  model_vessel_ = vessel_;
  model_vessel_.imus.clear();
  for (const std::string& key : model_.names)
    model_params_.push_back(
        {&model_parameter(model_vessel_, key), key.rfind("propulsion.", 0) == 0});
  if (vessel_.gnss.has_origin) {
    ned_.emplace(vessel_.gnss.origin_lat_deg, vessel_.gnss.origin_lon_deg, vessel_.gnss.origin_alt);
  }
}

AidedPipeline::LoadFrame AidedPipeline::load_frame(const Vec3& euler) const {
  return {R_nb_from_euler(euler), T_euler(euler), wind_load(vessel_, wind_->speed, wind_->angle)};
}

AidedPipeline::PlanarLoads AidedPipeline::planar_loads(const Vec3& a_b, const Vec3& alpha_b,
                                                       const Vec3& v_b, const Vec3& omega_b,
                                                       const Vec3& euler) const {
  return planar_loads(a_b, alpha_b, v_b, omega_b, euler, load_frame(euler));
}

AidedPipeline::PlanarLoads AidedPipeline::planar_loads(const Vec3& a_b, const Vec3& alpha_b,
                                                       const Vec3& v_b, const Vec3& omega_b,
                                                       const Vec3& euler, const LoadFrame& frame,
                                                       bool inertia_only) const {
  // The hydrodynamics and the propellers see the velocity through the water, and so do the
  // added-mass terms: in a uniform current ν̇_r = a_b − ω × v_r (Fossen (10.1): M_A ν̇_r +
  // C_A(ν_r) ν_r), so Newton's left-hand side is newton_inertia_load at v_r.
  const Vec3 v_r = v_b - frame.R_nb.transpose() * current_n_;
  const Vec6 inertia = newton_inertia_load(body_, a_b, alpha_b, v_r, omega_b);
  PlanarLoads L;
  L.inertia = Vec4(inertia(0), inertia(1), inertia(3), inertia(5));
  if (inertia_only) {
    L.prop = L.hydro = L.wind = Vec4::Zero();
    return L;
  }
  const double u = v_r.x(), v = v_r.y();
  const double psi_dot = (frame.T * omega_b).z();
  const Vec3 prop = propulsion_load(vessel_, bseries_, propulsion_->state, u).tau;
  const Vec3 hydro = hydrodynamic_load(vessel_, u, v, psi_dot);
  const Vec3& wind = frame.wind;
  // Roll ([seakeeping]): restoring and damping go with the hydrodynamic loads.
  const RollMoments roll = vessel_.seakeeping.present
                               ? roll_moments(vessel_, euler.x(), omega_b.x(), prop.y(), wind.y())
                               : RollMoments{};
  L.prop = Vec4(prop.x(), prop.y(), roll.prop, prop.z());
  L.hydro = Vec4(hydro.x(), hydro.y(), roll.restoring + roll.damping, hydro.z());
  L.wind = Vec4(wind.x(), wind.y(), roll.wind, wind.z());
  return L;
}

// Σ_load = J Σ_θ Jᵀ with J = ∂(prop + hydro)/∂θ by central differences in each parameter, at
// a step of 10⁻³ of its σ (the loads are smooth in every parameter; the step only has to stay
// inside the parser's range, which it does for σ below a thousandth of the range).
Vec4 AidedPipeline::model_variance(const Vec3& v_b, const Vec3& omega_b, const Vec3& euler) {
  const auto m = static_cast<Eigen::Index>(model_.names.size());
  if (m == 0) return Vec4::Zero();
  const double u = v_b.x(), v = v_b.y();
  const double psi_dot = (T_euler(euler) * omega_b).z();
  // Each parameter is in the propulsion or in the hydrodynamic load: only that one is evaluated,
  // on the model copy whose fields model_params_ points into.
  auto load = [&](bool prop) {
    return prop ? Vec3(propulsion_load(model_vessel_, bseries_, propulsion_->state, u).tau)
                : hydrodynamic_load(model_vessel_, u, v, psi_dot);
  };
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const ModelParam& p = model_params_[static_cast<size_t>(k)];
    double& x = *p.value;
    const double x0 = x;
    const double h = std::max(1e-3 * std::sqrt(model_.covariance(k, k)), 1e-9 * std::abs(x0));
    if (!(h > 0.0)) {
      J.col(k).setZero();
      continue;
    }
    x = x0 + h;
    const Vec3 plus = load(p.propulsion);
    x = x0 - h;
    const Vec3 minus = load(p.propulsion);
    x = x0;
    J.col(k) = (plus - minus) / (2.0 * h);
  }
  const Vec3 var = (J * model_.covariance * J.transpose()).diagonal();
  return {var(0), var(1), 0.0, var(2)};  // roll: [seakeeping] is not among the parameters
}

// ∂(load)/∂δx by central differences in (a_b, v_b, ω_b), chained with δa_b = [g_b]× δθ − δb_a,
// δv_b = R̂ᵀ δv_n + [v_b]× δθ and δω_b = −δb_g.
AidedPipeline::LoadJacobians AidedPipeline::load_jacobians(
    const Vec3& a_b, const Vec3& alpha_b, const Vec3& v_b, const Vec3& omega_b, const Vec3& euler,
    const Mat3& R_nb, const Eigen::Matrix<double, 3, AidedIns::N>& da_b) const {
  using Mat4x9 = Eigen::Matrix<double, 4, 9>;
  Mat4x9 d_inertia, d_prop, d_hydro;
  const double h[3] = {1e-4, 1e-4, 1e-6};     // m/s², m/s, rad/s
  const LoadFrame frame = load_frame(euler);  // the attitude is not perturbed
  for (int c = 0; c < 9; ++c) {
    Vec3 a_p = a_b, a_m = a_b, v_p = v_b, v_m = v_b, w_p = omega_b, w_m = omega_b;
    const int group = c / 3, axis = c % 3;
    Vec3& xp = group == 0 ? a_p : (group == 1 ? v_p : w_p);
    Vec3& xm = group == 0 ? a_m : (group == 1 ? v_m : w_m);
    xp(axis) += h[group];
    xm(axis) -= h[group];
    // Only the inertia load depends on the acceleration (the others' columns are zero).
    const bool inertia_only = group == 0;
    const PlanarLoads Lp = planar_loads(a_p, alpha_b, v_p, w_p, euler, frame, inertia_only);
    const PlanarLoads Lm = planar_loads(a_m, alpha_b, v_m, w_m, euler, frame, inertia_only);
    d_inertia.col(c) = (Lp.inertia - Lm.inertia) / (2.0 * h[group]);
    d_prop.col(c) = (Lp.prop - Lm.prop) / (2.0 * h[group]);
    d_hydro.col(c) = (Lp.hydro - Lm.hydro) / (2.0 * h[group]);
  }
  Eigen::Matrix<double, 9, AidedIns::N> chain = Eigen::Matrix<double, 9, AidedIns::N>::Zero();
  chain.block<3, AidedIns::N>(0, 0) = da_b;
  chain.block<3, 3>(3, AidedIns::kVel) = R_nb.transpose();
  chain.block<3, 3>(3, AidedIns::kTheta) = skew(v_b);
  chain.block<3, 3>(6, AidedIns::kBg) = -Mat3::Identity();
  LoadJacobians J;
  J.inertia = d_inertia * chain;
  J.prop = d_prop * chain;
  J.hydro = d_hydro * chain;
  // The roll restoring through the roll angle: δφ = T(Θ).row(0) δθ.
  if (vessel_.seakeeping.present) {
    const double k44 = vessel_.ship.mass * vessel_.env.gravity * vessel_.seakeeping.gm_transverse;
    J.hydro.block<1, 3>(2, AidedIns::kTheta) += -k44 * std::cos(euler.x()) * T_euler(euler).row(0);
  }
  return J;
}

Vec4 AidedPipeline::motion_residual(const Vec3& a_b, const Vec3& alpha_b, const Vec3& v_b,
                                    const Vec3& omega_b, const Vec3& euler) const {
  const PlanarLoads L = planar_loads(a_b, alpha_b, v_b, omega_b, euler);
  return L.inertia - L.prop - L.hydro;
}

Eigen::Matrix<double, 4, AidedIns::N> AidedPipeline::residual_jacobian(const Vec3& a_b,
                                                                       const Vec3& alpha_b,
                                                                       const Vec3& v_b,
                                                                       const Vec3& omega_b,
                                                                       const Vec3& euler) const {
  const Mat3 R_nb = R_nb_from_euler(euler);
  return load_jacobians(a_b, alpha_b, v_b, omega_b, euler, R_nb,
                        AidedIns::a_b_jacobian(Eigen::Quaterniond(R_nb), vessel_.env.gravity))
      .residual();
}

void AidedPipeline::on_heading(const HeadingSample& sample) {
  heading_ = sample;
  pending_heading_ = sample;
}
void AidedPipeline::on_wind(const WindSample& sample) {
  wind_ = sample;
}
void AidedPipeline::on_propulsion(const PropulsionSample& sample) {
  propulsion_ = sample;
}

void AidedPipeline::on_gnss(const GnssFix& fix) {
  if (!ned_) ned_.emplace(fix.lat_deg, fix.lon_deg, fix.alt);  // origin at the first fix
  const Vec3 p_ant_n = ned_->to_ned(fix.lat_deg, fix.lon_deg, fix.alt);
  if (!ins_.initialized()) init_fix_ = last_fix_;
  last_fix_ = NedFix{fix.t, p_ant_n, gnss_sigma_scale(fix.hdop, hdop_nominal_)};
  pending_fix_ = last_fix_;
}

// Which IMUs to use: drop one at once when it has no valid sample, take it back after
// imu_return_time of valid samples.
uint32_t AidedPipeline::select_imus(const ImuEpoch& epoch) {
  for (size_t k = 0; k < wls_.imu_count(); ++k) {
    const uint32_t bit = 1u << k;
    const ImuSample& s = epoch.imu[k];
    const bool valid = epoch.valid[k] && s.f_s.allFinite() && s.omega_s.allFinite();
    if (mask_ & bit) {
      if (valid) continue;
      mask_ &= ~bit;
      valid_since_[k] = std::nan("");
      report(epoch.t, fmt::format("IMU {} ({}) dropped: {}", k + 1, vessel_.imus[k].file.string(),
                                  epoch.valid[k] ? "not a finite reading" : "no sample"));
    } else if (!valid) {
      valid_since_[k] = std::nan("");
    } else if (std::isnan(valid_since_[k])) {
      valid_since_[k] = epoch.t;
    } else if (epoch.t - valid_since_[k] >= opt_.imu_return_time) {
      mask_ |= bit;
      report(epoch.t, fmt::format("IMU {} ({}) taken back after {:.1f} s of valid data", k + 1,
                                  vessel_.imus[k].file.string(), epoch.t - valid_since_[k]));
    }
  }
  return mask_;
}

// A skipped update (S did not factorise, NIS NaN) leaves the NIS columns and monitors at the
// last update that was made.
void AidedPipeline::on_speed_log(const SpeedLogSample& sample) {
  if (vessel_.speed_log.present) pending_log_ = sample;
}

void AidedPipeline::apply_aiding(double t) {
  auto tell = [&](const char* what, const InnovationGate& gate, InnovationGate::Verdict v) {
    if (auto m = gate.message(what, v)) report(t, *m);
  };
  if (pending_fix_) {
    const Vec3& l_b = vessel_.gnss.lever_arm_b;
    const double dt_back = std::max(0.0, t - pending_fix_->t);
    const double nis = ins_.update_gnss(pending_fix_->p_ant_n, l_b, dt_back, gnss_gate_.threshold(),
                                        pending_fix_->sigma_scale);
    switch (gnss_gate_.judge(nis)) {
      case InnovationGate::Verdict::accepted:
        nis_gnss_ = nis;
        t_gnss_used_ = pending_fix_->t;
        if (auto m = gnss_monitor_.add(t, nis_gnss_)) report(t, *m);
        break;
      case InnovationGate::Verdict::rejected:
        pending_quality_ |= kQualityGnssRejected;
        tell("GNSS fix", gnss_gate_, InnovationGate::Verdict::rejected);
        break;
      case InnovationGate::Verdict::reset:
        // A run of rejections is a true jump: the position restarts at the fix (σ = 10 m).
        ins_.reset_position(pending_fix_->p_ant_n, l_b, dt_back, 10.0, pending_fix_->sigma_scale);
        t_gnss_used_ = pending_fix_->t;
        pending_quality_ |= kQualityGnssRejected | kQualityGnssReset;
        tell("GNSS fix", gnss_gate_, InnovationGate::Verdict::reset);
        break;
      case InnovationGate::Verdict::skipped:
        break;
    }
    pending_fix_.reset();
  }
  if (pending_heading_) {
    const double dt_back = std::max(0.0, t - pending_heading_->t);
    const double nis =
        ins_.update_heading(pending_heading_->heading, dt_back, heading_gate_.threshold());
    switch (heading_gate_.judge(nis)) {
      case InnovationGate::Verdict::accepted:
        nis_heading_ = nis;
        if (auto m = heading_monitor_.add(t, nis_heading_)) report(t, *m);
        break;
      case InnovationGate::Verdict::rejected:
        pending_quality_ |= kQualityHeadingRejected;
        tell("heading", heading_gate_, InnovationGate::Verdict::rejected);
        break;
      case InnovationGate::Verdict::reset:
        // A run of rejections: the gyrocompass is believed (the update applied ungated).
        ins_.update_heading(pending_heading_->heading, dt_back);
        pending_quality_ |= kQualityHeadingRejected;
        tell("heading", heading_gate_, InnovationGate::Verdict::reset);
        break;
      case InnovationGate::Verdict::skipped:
        break;
    }
    pending_heading_.reset();
  }
  if (pending_log_) {
    const Vec3& l_b = vessel_.speed_log.lever_arm_b;
    // A glitch is dropped and counted: a reading that is not finite or above 25 m/s, or, once the
    // current has settled (10 samples), more than 2 m/s (40σ) from the water velocity predicted.
    const Vec3 predicted =
        ins_.R_nb().transpose() * (ins_.v_n() - current_n_) + ins_.omega_b().cross(l_b);
    const Vec2& z = pending_log_->v_w;
    const bool plausible = z.allFinite() && z.norm() <= 25.0 &&
                           (current_weight_ < 10.0 || (z - predicted.head<2>()).norm() <= 2.0);
    if (!plausible) {
      // Told at the first and at each power of ten, with the reading.
      pending_quality_ |= kQualitySampleDropped;
      const long n = ++dropped_logs_;
      if (n == 1 || n == 10 || n == 100 || n == 1000 || n % 10000 == 0)
        report(t, fmt::format("speed log reading ({:.3g}, {:.3g}) m/s implausible (predicted "
                              "({:.2f}, {:.2f})): dropped; {} so far",
                              z.x(), z.y(), predicted.x(), predicted.y(), n));
      pending_log_.reset();
    }
  }
  if (pending_log_) {
    const Vec3& l_b = vessel_.speed_log.lever_arm_b;
    const bool gnss = t_gnss_used_ && t - *t_gnss_used_ <= opt_.gnss_outage;
    if (gnss) {
      // The current: the GNSS-aided velocity less the log's, in NED (the log's vertical taken as
      // the INS's: no vertical current); a running mean, then exponential over current_time.
      const Mat3 R = ins_.R_nb();
      const Vec3 v_b = R.transpose() * ins_.v_n();
      const Vec3 w_b = ins_.omega_b().cross(l_b);
      const Vec3 v_w_b(pending_log_->v_w.x() - w_b.x(), pending_log_->v_w.y() - w_b.y(), v_b.z());
      const Vec3 c = ins_.v_n() - R * v_w_b;
      const double dt = last_log_t_ ? std::max(pending_log_->t - *last_log_t_, 1e-3) : 1.0;
      current_weight_ = std::min(current_weight_ + 1.0, std::max(1.0, opt_.current_time / dt));
      current_n_ += (Vec3(c.x(), c.y(), 0.0) - current_n_) / current_weight_;
    } else {
      ins_.update_speed_log(pending_log_->v_w, current_n_, l_b, opt_.speed_log_sigma);
    }
    last_log_t_ = pending_log_->t;
    pending_log_.reset();
  }
}

void AidedPipeline::note_failures(double t) {
  const long ins = ins_.factorisation_failures(), load = load_.factorisation_failures();
  if (ins == seen_ins_failures_ && load == seen_load_failures_) return;
  health_.record("INS update (GNSS or heading)", t, ins - seen_ins_failures_);
  health_.record("load filter update", t, load - seen_load_failures_);
  seen_ins_failures_ = ins;
  seen_load_failures_ = load;
  pending_quality_ |= kQualityNumerical;
}

bool AidedPipeline::on_imu(const ImuEpoch& epoch, Estimate& out) {
  const bool produced = step_imu(epoch, out);
  note_failures(epoch.t);
  if (produced) {
    out.quality = pending_quality_;
    pending_quality_ = 0;
  }
  return produced;
}

bool AidedPipeline::step_imu(const ImuEpoch& epoch, Estimate& out) {
  const size_t n = wls_.imu_count();
  const uint32_t available = select_imus(epoch);
  // Sensor axes → body axes; the IMUs that do not fit the others left out (fault detection).
  std::array<Vec3, kMaxImus> f_b, omega_b_imu;
  for (size_t k = 0; k < n; ++k) {
    if (!(available & (1u << k))) continue;
    f_b[k] = R_bs_[k] * epoch.imu[k].f_s;
    omega_b_imu[k] = R_bs_[k] * epoch.imu[k].omega_s;
  }
  const double dt_fault = std::isnan(t_fault_) ? 0.0 : epoch.t - t_fault_;
  t_fault_ = epoch.t;
  const ImuFaultDetector::Result fault =
      fault_detector_.update(epoch.t, dt_fault, f_b, omega_b_imu, available);
  for (const std::string& m : fault.messages)
    report(epoch.t, m);
  for (size_t k = 0; k < n; ++k)
    if (!(fault.use & (1u << k))) pending_quality_ |= quality_imu_excluded(static_cast<int>(k));
  if (fault.sample_dropped) pending_quality_ |= kQualitySampleDropped;
  const uint32_t mask = fault.use;
  if (!wls_.usable(mask)) {
    if (!unusable_reported_) {
      report(epoch.t, fmt::format("fewer than three usable IMUs (mask {:#x}): no estimate", mask));
      unusable_reported_ = true;
    }
    return false;
  }
  unusable_reported_ = false;

  // The mean gyro of the IMUs in use.
  Vec3 omega_m = Vec3::Zero();
  int used = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!(mask & (1u << k))) continue;
    omega_m += omega_b_imu[k];
    ++used;
  }
  omega_m /= static_cast<double>(used);

  // Step 1: the least-squares virtual accelerometer with the bias-corrected gyro rate.
  const Vec3 omega_c = omega_m - ins_.gyro_bias();
  const Vec6 z = wls_.solve(std::span<const Vec3>(f_b.data(), n), omega_c, mask);
  const Vec3 f0 = z.head<3>();

  // Step 2: the INS, started from the first heading and two fixes (roll and pitch from f_0 once).
  if (!ins_.initialized()) {
    if (!heading_ || !last_fix_ || !init_fix_) return false;
    const double roll = std::atan2(-f0.y(), -f0.z());
    const double pitch = std::atan2(f0.x(), std::hypot(f0.y(), f0.z()));
    const Mat3 R_nb = R_nb_from_euler(Vec3(roll, pitch, heading_->heading));
    const Vec3 v_n = (last_fix_->p_ant_n - init_fix_->p_ant_n) / (last_fix_->t - init_fix_->t);
    ins_.initialize(epoch.t, R_nb, v_n, last_fix_->p_ant_n - R_nb * vessel_.gnss.lever_arm_b);
    t_gnss_used_ = last_fix_->t;  // the fixes it started from
    pending_fix_.reset();
    pending_heading_.reset();
    t_ins_ = epoch.t;
    alpha_bias_.initialize(omega_c, 1e-2);
    return false;
  }
  const double dt = epoch.t - t_ins_;
  ins_.propagate(dt, f0, omega_m);
  t_ins_ = epoch.t;
  apply_aiding(epoch.t);

  // Angular acceleration, its bias held by the gyros (AlphaBiasFilter).
  const Vec3 omega_b = ins_.omega_b();
  const Vec3 alpha_var = wls_.covariance(mask).diagonal().tail<3>();
  const double gyro_var = opt_.sigma_gyro * opt_.sigma_gyro / static_cast<double>(used);
  alpha_bias_.update(dt, z.tail<3>(), alpha_var, omega_b, Vec3::Constant(gyro_var));
  if (!wind_ || !propulsion_) return false;

  // Motion.
  const Mat3 R_nb = ins_.R_nb();
  const Vec3 euler = euler_from_R_nb(R_nb);
  out.t = epoch.t;
  out.p_n = ins_.p_n();
  out.euler = euler;
  out.v_b = R_nb.transpose() * ins_.v_n();
  out.omega_b = omega_b;
  out.a_b = ins_.a_b();
  out.alpha_b = z.tail<3>() - alpha_bias_.bias();
  out.roll_pitch_meas =
      Vec2(std::atan2(-f0.y(), -f0.z()), std::atan2(f0.x(), std::hypot(f0.y(), f0.z())));
  out.a_uncompensated = f0;
  out.a_meas = f0 - ins_.accel_bias();
  out.imus_used = used;

  // Step 3: Newton's law with the full model; the residual measures the ice load.
  const Vec3 alpha_b = out.alpha_b;
  const PlanarLoads loads = planar_loads(out.a_b, alpha_b, out.v_b, omega_b, euler);
  out.inertia = to_dof6(loads.inertia);
  out.prop = to_dof6(loads.prop);
  out.hydro = to_dof6(loads.hydro);
  out.wind = to_dof6(loads.wind);
  const Vec6 residual = out.inertia - out.prop - out.hydro - out.wind;

  // White part of the residual's noise: the WLS covariance through the masses.
  const Mat6& C = wls_.covariance(mask);
  const Vec3 m_t = Vec3::Constant(body_.mass) + body_.added_mass;
  const Vec3 I_t = body_.inertia + body_.added_inertia;
  Vec6 var = Vec6::Zero();
  var(0) = m_t.x() * m_t.x() * C(0, 0);
  var(1) = m_t.y() * m_t.y() * C(1, 1);
  var(3) = I_t.x() * I_t.x() * C(3, 3);
  var(5) = I_t.z() * I_t.z() * C(5, 5);
  const double dt_load = load_.initialized() ? epoch.t - t_load_ : 0.0;
  t_load_ = epoch.t;
  out.nis_load = load_.update(dt_load, residual, var);
  out.ice = load_.load();

  // The slowly varying part of the uncertainty, from the INS errors through every load that
  // depends on the motion: refreshed at each new covariance node.
  if (ins_.node_count() != jacobian_node_) {
    jacobian_node_ = ins_.node_count();
    jacobians_ =
        load_jacobians(out.a_b, alpha_b, out.v_b, omega_b, euler, R_nb, ins_.a_b_jacobian());
    const LoadJacobians::Mat J = jacobians_.residual();
    slow_variance_ = (J * ins_.P() * J.transpose()).diagonal();
    // The parameters' share changes with the operating point only: refreshed once a second.
    if (!(epoch.t - t_model_ < 1.0)) {
      model_variance_ = model_variance(out.v_b - R_nb.transpose() * current_n_, omega_b, euler);
      t_model_ = epoch.t;
    }
    if (keep_history_) {  // nodes between two IMU epochs are not referenced by any row
      while (node_records_.size() < static_cast<size_t>(jacobian_node_))
        node_records_.push_back(NodeRecord{});
      node_records_.back() = NodeRecord{jacobians_, model_variance_};
    }
  }
  if (keep_history_) rows_.push_back({jacobian_node_ - 1, Vec4(var(0), var(1), var(3), var(5))});
  out.ice_sigma = load_.sigma();
  for (size_t j = 0; j < kLoadDofs.size(); ++j) {
    const int i = kLoadDofs[j];
    if (!dofs_[static_cast<size_t>(i)]) continue;
    const double slow = slow_variance_(static_cast<int>(j)) + model_variance_(static_cast<int>(j));
    out.ice_sigma(i) = std::sqrt(out.ice_sigma(i) * out.ice_sigma(i) + slow);
    out.ice_sigma_slow(i) = std::sqrt(slow);
  }
  out.nis_gnss = nis_gnss_;
  out.nis_heading = nis_heading_;
  out.current_n = current_n_.head<2>();
  return true;
}

}  // namespace iceload

namespace iceload {

void AidedPipeline::keep_history() {
  keep_history_ = true;
  ins_.keep_history(true);
}

// The smoothed estimate: the INS's RTS pass gives, for every covariance node, the error of the
// causal (filtered) nominal state; each row is corrected to first order through the Jacobians
// of its node; the corrected residuals go through the load filter again and its RTS pass.
void AidedPipeline::smooth(const std::function<RowReader()>& open_causal,
                           const std::vector<std::string>& columns,
                           const std::function<void(const std::vector<double>&)>& write) {
  const ReversedSpool<AidedIns::SmoothedNode> nodes = ins_.smooth();
  for (size_t k = 0; k < nodes.size(); ++k)
    if (nodes[k].fallback) health_.record("INS smoother", nodes[k].t);
  auto col = [&](const std::string& name) {
    for (size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == name) return static_cast<int>(c);
    throw std::logic_error("estimate column missing: " + name);
  };
  // The modelled DoFs that are estimated (columns exist for them only).
  std::vector<int> est;  // indices into (X, Y, K, N)
  for (size_t j = 0; j < kLoadDofs.size(); ++j)
    if (dofs_[static_cast<size_t>(kLoadDofs[j])]) est.push_back(static_cast<int>(j));
  std::array<int, 4> c_inertia{}, c_prop{}, c_hydro{}, c_wind{}, c_ice{}, c_sigma{}, c_slow{};
  for (int j : est) {
    const std::string d = kLoadDofNames[static_cast<size_t>(j)];
    c_inertia[j] = col("inertia_" + d);
    c_prop[j] = col("prop_" + d);
    c_hydro[j] = col("hydro_" + d);
    c_wind[j] = col("wind_" + d);
    c_ice[j] = col("ice_" + d);
    c_sigma[j] = col("ice_sigma_" + d);
    c_slow[j] = col("ice_sigma_slow_" + d);
  }
  const int c_quality = col("quality");
  const int c_t = col("t"), c_n = col("n"), c_roll = col("roll"), c_u = col("u"), c_p = col("p"),
            c_ax = col("ax");
  auto vec3_at = [](const std::vector<double>& row, int c) {
    return Vec3(row[c], row[c + 1], row[c + 2]);
  };
  auto record = [&](size_t i) -> const RowRecord& {
    if (i >= rows_.size()) throw std::logic_error("more causal rows than the pipeline produced");
    return rows_[i];
  };

  // Pass 1: corrected residuals through the load filter, forward.
  LoadFilter filter(opt_.load_bandwidth, estimated_dofs());
  filter.keep_history(true);
  std::vector<double> row;
  {
    RowReader read = open_causal();
    double t_prev = 0.0;
    for (size_t i = 0; read(row); ++i) {
      const RowRecord& rec = record(i);
      const Vec4 correction = node_records_[static_cast<size_t>(rec.node)].jacobians.residual() *
                              nodes[static_cast<size_t>(rec.node)].error;
      Vec6 r = Vec6::Zero(), var = Vec6::Zero();
      for (int j : est) {
        const int k = kLoadDofs[static_cast<size_t>(j)];
        r(k) =
            row[c_inertia[j]] - row[c_prop[j]] - row[c_hydro[j]] - row[c_wind[j]] + correction(j);
        var(k) = rec.variance(j);
      }
      const double t = row[c_t];
      filter.update(i == 0 ? 0.0 : t - t_prev, r, var);
      t_prev = t;
    }
  }
  const ReversedSpool<LoadFilter::Smoothed> loads = filter.smooth();

  // Pass 2: every row corrected and written.
  RowReader read = open_causal();
  const Vec3 g_n(0.0, 0.0, vessel_.env.gravity);
  long slow_node = -1;
  Vec4 slow = Vec4::Zero();
  for (size_t i = 0; read(row); ++i) {
    const RowRecord& rec = record(i);
    const AidedIns::SmoothedNode& node = nodes[static_cast<size_t>(rec.node)];
    const AidedIns::ErrorState& e = node.error;
    const NodeRecord& node_record = node_records_[static_cast<size_t>(rec.node)];
    const LoadJacobians& J = node_record.jacobians;
    const Vec3 dtheta = e.segment<3>(AidedIns::kTheta);
    const Mat3 R_nb = R_nb_from_euler(vec3_at(row, c_roll));
    const Vec3 v_b = vec3_at(row, c_u);
    // Motion, to first order in the smoothed error.
    const Vec3 p_n = vec3_at(row, c_n) + e.segment<3>(AidedIns::kPos);
    const Vec3 v_s = v_b + skew(v_b) * dtheta + R_nb.transpose() * e.segment<3>(AidedIns::kVel);
    const Vec3 a_s =
        vec3_at(row, c_ax) + skew(R_nb.transpose() * g_n) * dtheta - e.segment<3>(AidedIns::kBa);
    const Vec3 w_s = vec3_at(row, c_p) - e.segment<3>(AidedIns::kBg);
    const Mat3 R_s =
        R_nb * Eigen::AngleAxisd(dtheta.norm(),
                                 dtheta.norm() > 0.0 ? Vec3(dtheta.normalized()) : Vec3::UnitX())
                   .toRotationMatrix();
    Vec3 euler = euler_from_R_nb(R_s);
    for (int k = 0; k < 3; ++k) {
      row[c_n + k] = p_n(k);
      row[c_roll + k] = euler(k);
      row[c_u + k] = v_s(k);
      row[c_ax + k] = a_s(k);
      row[c_p + k] = w_s(k);
    }
    // Loads: components corrected, the ice load and its uncertainty from the smoothers.
    const Vec4 d_inertia = J.inertia * e, d_prop = J.prop * e, d_hydro = J.hydro * e;
    if (rec.node != slow_node) {  // the INS part of the uncertainty, once per node
      const LoadJacobians::Mat Jr = J.residual();
      slow = (Jr * node.P * Jr.transpose()).diagonal().cwiseMax(0.0) + node_record.model_variance;
      slow_node = rec.node;
    }
    for (int j : est) {
      const int k = kLoadDofs[static_cast<size_t>(j)];
      row[c_inertia[j]] += d_inertia(j);
      row[c_prop[j]] += d_prop(j);
      row[c_hydro[j]] += d_hydro(j);
      row[c_ice[j]] = loads[i].load(k);
      row[c_sigma[j]] = std::sqrt(loads[i].sigma(k) * loads[i].sigma(k) + slow(j));
      row[c_slow[j]] = std::sqrt(slow(j));
    }
    if (node.fallback || loads[i].fallback) {
      if (loads[i].fallback) health_.record("load smoother", row[c_t]);
      row[c_quality] = static_cast<double>(static_cast<std::uint32_t>(row[c_quality]) |
                                           kQualitySmootherFallback);
    }
    write(row);
  }
}

}  // namespace iceload
