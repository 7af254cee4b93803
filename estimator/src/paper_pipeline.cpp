#include "iceload/estimator/paper_pipeline.hpp"

#include <fmt/format.h>

#include "iceload/estimator/error.hpp"

namespace iceload {
namespace {

std::vector<Vec3> lever_arms(const VesselParams& vessel) {
  if (vessel.imus.size() > static_cast<size_t>(kMaxImus)) {
    throw InputError(fmt::format("vessel: {} IMUs given, at most {} are supported",
                                 vessel.imus.size(), kMaxImus));
  }
  std::vector<Vec3> l;
  for (const ImuMount& m : vessel.imus)
    l.push_back(m.lever_arm_b);
  return l;
}

Vec6 planar_load(const Vec3& xyn) {
  Vec6 tau = unestimated_load();
  tau(0) = xyn.x();
  tau(1) = xyn.y();
  tau(5) = xyn.z();
  return tau;
}

}  // namespace

PaperPipeline::PaperPipeline(const VesselParams& vessel, const PipelineOptions& options)
    : vessel_(vessel),
      options_(options),
      bseries_(BSeries::standard()),
      accel_(lever_arms(vessel), options.max_condition),
      attitude_(options.attitude),
      gnss_gate_(3, options.gates.p_gnss, options.gates.gnss_reset_after),
      heading_gate_(1, options.gates.p_heading, options.gates.heading_reset_after),
      linear_(options.linear) {
  for (size_t k = 0; k < vessel_.imus.size(); ++k) {
    R_bs_[k] = R_nb_from_euler(vessel_.imus[k].installation);
  }
  if (vessel_.gnss.has_origin) {
    ned_.emplace(vessel_.gnss.origin_lat_deg, vessel_.gnss.origin_lon_deg, vessel_.gnss.origin_alt);
  }
}

void PaperPipeline::on_heading(const HeadingSample& sample) {
  heading_ = sample;
  if (!attitude_ready_) return;
  attitude_.predict(sample.t - t_attitude_);
  t_attitude_ = sample.t;
  const double nis = attitude_.update_heading(sample.heading, heading_gate_.threshold());
  switch (heading_gate_.judge(nis)) {
    case InnovationGate::Verdict::rejected:
      pending_quality_ |= kQualityHeadingRejected;
      tell_gate(sample.t, "heading", heading_gate_, InnovationGate::Verdict::rejected);
      break;
    case InnovationGate::Verdict::reset:
      // A run of rejections: the gyrocompass is believed (the update applied ungated).
      attitude_.update_heading(sample.heading);
      pending_quality_ |= kQualityHeadingRejected;
      tell_gate(sample.t, "heading", heading_gate_, InnovationGate::Verdict::reset);
      break;
    default:
      break;
  }
  note_failures(sample.t);
}

void PaperPipeline::on_wind(const WindSample& sample) {
  wind_ = sample;
}
void PaperPipeline::on_propulsion(const PropulsionSample& sample) {
  propulsion_ = sample;
}

void PaperPipeline::advance_linear(double t) {
  if (t > t_linear_) linear_.predict(t - t_linear_, R_nb_last_, a_m_last_);
  t_linear_ = t;
}

void PaperPipeline::on_gnss(const GnssFix& fix) {
  if (!ned_) ned_.emplace(fix.lat_deg, fix.lon_deg, fix.alt);  // origin at the first fix
  const Vec3 p_ant_n = ned_->to_ned(fix.lat_deg, fix.lon_deg, fix.alt);
  const Vec3& l_b = vessel_.gnss.lever_arm_b;
  const double scale = gnss_sigma_scale(fix.hdop, options_.gates.hdop_nominal);
  if (linear_ready_) {
    advance_linear(fix.t);
    const double nis =
        linear_.update_position(p_ant_n, R_nb_last_, l_b, gnss_gate_.threshold(), scale);
    switch (gnss_gate_.judge(nis)) {
      case InnovationGate::Verdict::rejected:
        // The fix is not used, nor differenced with the next one.
        pending_quality_ |= kQualityGnssRejected;
        tell_gate(fix.t, "GNSS fix", gnss_gate_, InnovationGate::Verdict::rejected);
        note_failures(fix.t);
        return;
      case InnovationGate::Verdict::reset:
        // A run of rejections is a true jump: the linear filter restarts at the fix.
        linear_.initialize(p_ant_n - R_nb_last_ * l_b, linear_.v_b());
        t_linear_ = fix.t;
        pending_quality_ |= kQualityGnssRejected | kQualityGnssReset;
        tell_gate(fix.t, "GNSS fix", gnss_gate_, InnovationGate::Verdict::reset);
        break;
      default:
        if (options_.linear.use_gnss_velocity && last_fix_) {
          const double dt = fix.t - last_fix_->t;
          const double pair_scale =
              std::sqrt(0.5 * (scale * scale + last_fix_->sigma_scale * last_fix_->sigma_scale));
          linear_.update_velocity((p_ant_n - last_fix_->p_ant_n) / dt, dt, R_nb_last_, omega_last_,
                                  l_b, gnss_gate_.threshold(), pair_scale);
        }
    }
  } else if (attitude_ready_ && last_fix_) {
    // Start from the fix and the differenced velocity of the last two fixes, eq. (25).
    const double dt = fix.t - last_fix_->t;
    const Vec3 v_ant_n = (p_ant_n - last_fix_->p_ant_n) / dt;
    const Vec3 v_b = R_nb_last_.transpose() * v_ant_n - omega_last_.cross(l_b);
    linear_.initialize(p_ant_n - R_nb_last_ * l_b, v_b);
    t_linear_ = fix.t;
    linear_ready_ = true;
  }
  last_fix_ = NedFix{fix.t, p_ant_n, scale};
  note_failures(fix.t);
}

void PaperPipeline::tell_gate(double t, const char* what, const InnovationGate& gate,
                              InnovationGate::Verdict verdict) {
  if (auto m = gate.message(what, verdict)) report(t, *m);
}

void PaperPipeline::note_failures(double t) {
  const long attitude = attitude_.factorisation_failures(),
             linear = linear_.factorisation_failures();
  if (attitude == seen_attitude_failures_ && linear == seen_linear_failures_) return;
  health_.record("attitude UKF", t, attitude - seen_attitude_failures_);
  health_.record("linear-motion UKF", t, linear - seen_linear_failures_);
  seen_attitude_failures_ = attitude;
  seen_linear_failures_ = linear;
  pending_quality_ |= kQualityNumerical;
}

bool PaperPipeline::on_imu(const ImuEpoch& epoch, Estimate& out) {
  const bool produced = step_imu(epoch, out);
  note_failures(epoch.t);
  if (produced) {
    out.quality = pending_quality_;
    pending_quality_ = 0;
  }
  return produced;
}

bool PaperPipeline::step_imu(const ImuEpoch& epoch, Estimate& out) {
  const size_t n = accel_.imu_count();
  // Sensor axes → body axes (installation angles after calibration).
  std::array<Vec3, kMaxImus> f_b;
  Vec3 omega_m = Vec3::Zero();
  for (size_t k = 0; k < n; ++k) {
    f_b[k] = R_bs_[k] * epoch.imu[k].f_s;
    omega_m += R_bs_[k] * epoch.imu[k].omega_s;
  }
  omega_m /= static_cast<double>(n);

  // Eq. (13), first step of the gravity compensation, and eqs. (16)–(17).
  const Vec12 z_prime = accel_.z_prime(std::span<const Vec3>(f_b.data(), n));
  const Vec3 a_prime = z_prime.head<3>();
  const double roll_m = std::atan2(-a_prime.y(), -a_prime.z());
  const double pitch_m = std::atan2(a_prime.x(), std::hypot(a_prime.y(), a_prime.z()));

  // Attitude UKF, eqs. (18)–(24).
  Vec3 a_m, alpha_m;
  if (!attitude_ready_) {
    if (!heading_) return false;
    attitude_.initialize(Vec3(roll_m, pitch_m, heading_->heading), omega_m);
    attitude_ready_ = true;
  } else {
    attitude_.predict(epoch.t - t_attitude_);
    accel_.compensate(z_prime, R_nb_from_euler(attitude_.euler()), vessel_.env.gravity, a_m,
                      alpha_m);
    attitude_.update_imu(roll_m, pitch_m, omega_m, alpha_m);
  }
  t_attitude_ = epoch.t;

  // Eq. (15) with the updated attitude (eqs. (31)–(32)), then the linear-motion UKF.
  const Vec3 euler = attitude_.euler();
  const Mat3 R_nb = R_nb_from_euler(euler);
  accel_.compensate(z_prime, R_nb, vessel_.env.gravity, a_m, alpha_m);
  if (linear_ready_) advance_linear(epoch.t);
  R_nb_last_ = R_nb;
  a_m_last_ = a_m;
  omega_last_ = attitude_.omega();
  if (!linear_ready_ || !wind_ || !propulsion_) return false;

  // Motion.
  out.t = epoch.t;
  out.p_n = linear_.p_n();
  out.euler = Vec3(euler.x(), euler.y(), wrap_pi(euler.z()));
  out.v_b = linear_.v_b();
  out.omega_b = attitude_.omega();
  out.a_b = a_m - linear_.accel_bias();
  out.alpha_b = attitude_.alpha();
  out.roll_pitch_meas = Vec2(roll_m, pitch_m);
  out.a_uncompensated = a_prime;
  out.a_meas = a_m;

  // Loads of §3.4 and the ice load as the residual of eq. (1).
  const double psi_dot = (T_euler(euler) * out.omega_b).z();
  const Vec3 inertia = inertia_load(vessel_, out.a_b.x(), out.a_b.y(), out.alpha_b.z());
  const Vec3 prop = propulsion_load(vessel_, bseries_, propulsion_->state, out.v_b.x()).tau;
  const Vec3 hydro = hydrodynamic_load(vessel_, out.v_b.x(), out.v_b.y(), psi_dot);
  const Vec3 wind = wind_load(vessel_, wind_->speed, wind_->angle);
  out.inertia = planar_load(inertia);
  out.prop = planar_load(prop);
  out.hydro = planar_load(hydro);
  out.wind = planar_load(wind);
  out.ice = planar_load(inertia - prop - hydro - wind);
  return true;
}

}  // namespace iceload
