#include "iceload/estimator/aided_pipeline.hpp"

#include <fmt/format.h>

#include "iceload/estimator/error.hpp"

namespace iceload {
namespace {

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

std::optional<std::string> NisMonitor::add(double t, double nis) {
  // Exponentially weighted mean over `window` seconds (effective sample count n_eff).
  const double a = started_ ? std::min(1.0, (t - t_last_) / window_) : 1.0;
  mean_ += a * (nis - mean_);
  n_eff_ = started_ ? (1.0 - a) * n_eff_ + 1.0 : 1.0;
  t_last_ = t;
  started_ = true;
  if (n_eff_ < 10.0) return std::nullopt;
  // The mean of n χ²(k) values: k ± 3 √(2k/n).
  const double band = 3.0 * std::sqrt(2.0 * dof_ / n_eff_);
  const bool outside = std::abs(mean_ - dof_) > band;
  if (outside == outside_) return std::nullopt;
  outside_ = outside;
  return outside
             ? fmt::format("{} NIS mean {:.2f} over the last {:.0f} s is outside {:.2f} ± {:.2f}",
                           name_, mean_, window_, dof_, band)
             : fmt::format("{} NIS back within its band ({:.2f})", name_, mean_);
}

AidedPipeline::AidedPipeline(const VesselParams& vessel, const PipelineOptions& options)
    : vessel_(vessel),
      opt_(options.aided),
      bseries_(BSeries::standard()),
      wls_(lever_arms(vessel), accel_sigmas(vessel, options.aided), options.max_condition),
      ins_(options.aided.ins, vessel.env.gravity, latitude_of(vessel)),
      load_(options.aided.load_bandwidth, {true, true, false, false, false, true}),
      gnss_monitor_("GNSS", 3.0, options.aided.nis_window),
      heading_monitor_("heading", 1.0, options.aided.nis_window),
      load_monitor_("load", 3.0, options.aided.nis_window) {
  for (size_t k = 0; k < vessel_.imus.size(); ++k) {
    R_bs_[k] = R_nb_from_euler(vessel_.imus[k].installation);
  }
  mask_ = wls_.all_mask();
  if (vessel_.gnss.has_origin) {
    ned_.emplace(vessel_.gnss.origin_lat_deg, vessel_.gnss.origin_lon_deg, vessel_.gnss.origin_alt);
  }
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
  last_fix_ = {fix.t, p_ant_n};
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

void AidedPipeline::apply_aiding(double t) {
  if (pending_fix_) {
    nis_gnss_ = ins_.update_gnss(pending_fix_->second, vessel_.gnss.lever_arm_b,
                                 std::max(0.0, t - pending_fix_->first));
    if (auto m = gnss_monitor_.add(t, nis_gnss_)) report(t, *m);
    pending_fix_.reset();
  }
  if (pending_heading_) {
    nis_heading_ =
        ins_.update_heading(pending_heading_->heading, std::max(0.0, t - pending_heading_->t));
    if (auto m = heading_monitor_.add(t, nis_heading_)) report(t, *m);
    pending_heading_.reset();
  }
}

bool AidedPipeline::on_imu(const ImuEpoch& epoch, Estimate& out) {
  const size_t n = wls_.imu_count();
  const uint32_t mask = select_imus(epoch);
  if (!wls_.usable(mask)) {
    if (!unusable_reported_) {
      report(epoch.t, fmt::format("fewer than three usable IMUs (mask {:#x}): no estimate", mask));
      unusable_reported_ = true;
    }
    return false;
  }
  unusable_reported_ = false;

  // Sensor axes → body axes; the mean gyro of the IMUs in use.
  std::array<Vec3, kMaxImus> f_b;
  Vec3 omega_m = Vec3::Zero();
  int used = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!(mask & (1u << k))) continue;
    f_b[k] = R_bs_[k] * epoch.imu[k].f_s;
    omega_m += R_bs_[k] * epoch.imu[k].omega_s;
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
    const Vec3 v_n =
        (last_fix_->second - init_fix_->second) / (last_fix_->first - init_fix_->first);
    ins_.initialize(R_nb, v_n, last_fix_->second - R_nb * vessel_.gnss.lever_arm_b);
    pending_fix_.reset();
    pending_heading_.reset();
    t_ins_ = epoch.t;
    omega_prev_ = omega_c;
    return false;
  }
  const double dt = epoch.t - t_ins_;
  ins_.propagate(dt, f0, omega_m);
  t_ins_ = epoch.t;
  apply_aiding(epoch.t);

  // Angular acceleration, its bias held against the differentiated gyros (their mean over a
  // long time is exact: the derivative of the gyro noise telescopes).
  const Vec3 omega_b = ins_.omega_b();
  alpha_bias_ +=
      (dt / opt_.alpha_bias_time) * ((z.tail<3>() - (omega_b - omega_prev_) / dt) - alpha_bias_);
  omega_prev_ = omega_b;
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
  out.alpha_b = z.tail<3>() - alpha_bias_;
  out.roll_pitch_meas =
      Vec2(std::atan2(-f0.y(), -f0.z()), std::atan2(f0.x(), std::hypot(f0.y(), f0.z())));
  out.a_uncompensated = f0;
  out.a_meas = f0 - ins_.accel_bias();
  out.imus_used = used;

  // Step 3: Newton's law with the full model; the residual measures the ice load.
  const RigidBodyModel body = rigid_body_model(vessel_);
  const double u = out.v_b.x(), v = out.v_b.y();
  const double psi_dot = (T_euler(euler) * omega_b).z();
  const Vec6 inertia = newton_inertia_load(body, out.a_b, out.alpha_b, out.v_b, omega_b);
  const Vec3 prop = propulsion_load(vessel_, bseries_, propulsion_->state, u).tau;
  const Vec3 hydro = hydrodynamic_load(vessel_, u, v, psi_dot);
  const Vec3 wind = wind_load(vessel_, wind_->speed, wind_->angle);
  auto planar = [](const Vec3& xyn) {
    Vec6 load = unestimated_load();
    load(0) = xyn.x(), load(1) = xyn.y(), load(5) = xyn.z();
    return load;
  };
  out.inertia = planar(Vec3(inertia(0), inertia(1), inertia(5)));
  out.prop = planar(prop);
  out.hydro = planar(hydro);
  out.wind = planar(wind);
  const Vec6 residual = out.inertia - out.prop - out.hydro - out.wind;

  // White part of the residual's noise: the WLS covariance through the masses.
  const Mat6& C = wls_.covariance(mask);
  const Vec3 m_t = Vec3::Constant(body.mass) + body.added_mass;
  const double I_z = body.inertia.z() + body.added_inertia.z();
  Vec6 var = Vec6::Zero();
  var(0) = m_t.x() * m_t.x() * C(0, 0);
  var(1) = m_t.y() * m_t.y() * C(1, 1);
  var(5) = I_z * I_z * C(5, 5);
  const double dt_load = load_.initialized() ? epoch.t - t_load_ : 0.0;
  t_load_ = epoch.t;
  out.nis_load = load_.update(dt_load, residual, var);
  if (load_.epochs() > 1) {
    if (auto m = load_monitor_.add(epoch.t, out.nis_load)) report(epoch.t, *m);
  }
  out.ice = load_.load();

  // Standard deviation: the filter's (white) part plus the slowly varying part from the INS
  // (attitude and accelerometer bias through the mass, velocity through eq. (36)).
  Eigen::Matrix<double, 2, AidedIns::N> J = ins_.a_b_jacobian().topRows<2>();
  J.row(0) *= m_t.x();
  J.row(1) *= m_t.y();
  const double du = 1e-3;
  const Vec3 dh_du = (hydrodynamic_load(vessel_, u + du, v, psi_dot) - hydro) / du;
  const Vec3 dh_dv = (hydrodynamic_load(vessel_, u, v + du, psi_dot) - hydro) / du;
  const Mat3 Rt = R_nb.transpose();
  for (int r = 0; r < 2; ++r) {
    const Eigen::RowVector3d dtau_dvb(r == 0 ? -dh_du.x() : -dh_du.y(),
                                      r == 0 ? -dh_dv.x() : -dh_dv.y(), 0.0);
    J.block<1, 3>(r, AidedIns::kVel) += dtau_dvb * Rt;
  }
  const Eigen::Matrix2d slow = J * ins_.P() * J.transpose();
  out.ice_sigma = load_.sigma();
  out.ice_sigma(0) = std::sqrt(out.ice_sigma(0) * out.ice_sigma(0) + slow(0, 0));
  out.ice_sigma(1) = std::sqrt(out.ice_sigma(1) * out.ice_sigma(1) + slow(1, 1));
  out.nis_gnss = nis_gnss_;
  out.nis_heading = nis_heading_;
  return true;
}

}  // namespace iceload
