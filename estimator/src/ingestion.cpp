#include "iceload/estimator/ingestion.hpp"

#include <fmt/format.h>

#include <cmath>

namespace iceload {

namespace {

bool within(double x, double lo, double hi) {
  return std::isfinite(x) && x >= lo && x <= hi;
}
bool within_abs(double x, double max) {
  return within(x, -max, max);
}

}  // namespace

IngestionGuard::IngestionGuard(std::unique_ptr<Pipeline> inner, const VesselParams& vessel)
    : inner_(std::move(inner)), limits_(vessel.limits) {
  for (size_t k = 0; k < vessel.imus.size(); ++k)
    imu_names_.push_back(fmt::format("IMU {} ({})", k + 1, vessel.imus[k].file.string()));
}

void IngestionGuard::drop(std::string_view what, double t) {
  if (drops_.first(what))
    report(t, fmt::format("dropped a sample: {} (counted from here on)", what));
  drops_.add(what, t);
  pending_ |= kQualitySampleDropped;
}

void IngestionGuard::on_gnss(const GnssFix& fix) {
  if (!within_abs(fix.lat_deg, 90.0) || !within_abs(fix.lon_deg, 180.0) ||
      !within_abs(fix.alt, limits_.altitude_max)) {
    drop(fmt::format("GNSS fix outside latitude ±90°, longitude ±180°, altitude ±{} m",
                     limits_.altitude_max),
         fix.t);
    return;
  }
  if (!gnss_fix_measured(fix.fix_quality)) {
    drop(fmt::format("GNSS fix quality {} (not a measured position)", fix.fix_quality), fix.t);
    return;
  }
  if (!std::isnan(fix.hdop) && !(fix.hdop > 0.0 && fix.hdop <= limits_.hdop_max)) {
    drop(fmt::format("GNSS HDOP outside (0, {}]", limits_.hdop_max), fix.t);
    return;
  }
  t_gnss_ = fix.t;
  inner_->on_gnss(fix);
}

void IngestionGuard::on_heading(const HeadingSample& s) {
  const double deg = s.heading * kRadToDeg;
  if (!within(deg, limits_.heading_min_deg, limits_.heading_max_deg)) {
    drop(
        fmt::format("heading outside {}° to {}°", limits_.heading_min_deg, limits_.heading_max_deg),
        s.t);
    return;
  }
  t_heading_ = s.t;
  inner_->on_heading(s);
}

void IngestionGuard::on_wind(const WindSample& s) {
  if (!within(s.speed, 0.0, limits_.wind_speed_max) || !within_abs(s.angle, 2.0 * kPi)) {
    drop(fmt::format("wind speed outside 0 to {} m/s or angle outside ±360°",
                     limits_.wind_speed_max),
         s.t);
    return;
  }
  t_wind_ = s.t;
  inner_->on_wind(s);
}

void IngestionGuard::on_propulsion(const PropulsionSample& s) {
  bool ok = true;
  for (size_t i = 0; i < s.state.rpm.size(); ++i) {
    ok = ok && within_abs(s.state.rpm[i], limits_.rpm_max) &&
         within_abs(s.state.pd[i], limits_.pitch_ratio_max) &&
         within_abs(s.state.rudder[i], limits_.rudder_max_deg * kDegToRad);
  }
  if (!ok) {
    drop(fmt::format("propulsion beyond |rpm| {}, |P/D| {} or |rudder| {}°", limits_.rpm_max,
                     limits_.pitch_ratio_max, limits_.rudder_max_deg),
         s.t);
    return;
  }
  t_propulsion_ = s.t;
  inner_->on_propulsion(s);
}

void IngestionGuard::on_speed_log(const SpeedLogSample& s) {
  if (!within_abs(s.v_w.x(), limits_.water_speed_max) ||
      !within_abs(s.v_w.y(), limits_.water_speed_max)) {
    drop(fmt::format("speed log beyond ±{} m/s", limits_.water_speed_max), s.t);
    return;
  }
  inner_->on_speed_log(s);
}

bool IngestionGuard::on_imu(const ImuEpoch& epoch, Estimate& out) {
  // Each IMU's sample: not finite or beyond the range is dropped; at the range, clipped.
  ImuEpoch e = epoch;
  bool complete = true;
  const double clip = 0.995 * limits_.accel_range;
  for (int k = 0; k < e.count; ++k) {
    if (!e.valid[k]) {
      complete = false;
      continue;
    }
    const ImuSample& s = e.imu[k];
    const double f_max = s.f_s.cwiseAbs().maxCoeff(), w_max = s.omega_s.cwiseAbs().maxCoeff();
    const std::string& name = imu_names_[static_cast<size_t>(k)];
    if (!s.f_s.allFinite() || !s.omega_s.allFinite() || !(f_max <= limits_.accel_range) ||
        !(w_max <= limits_.angular_rate_max)) {
      drop(fmt::format("{}: not finite, or beyond ±{} m/s² or ±{} rad/s", name, limits_.accel_range,
                       limits_.angular_rate_max),
           e.t);
      e.valid[k] = false;
    } else if (f_max >= clip) {
      if (!(pending_ & kQualitySaturation))
        report(e.t, fmt::format("{}: accelerometer at its range ({} m/s²): sample not used", name,
                                limits_.accel_range));
      pending_ |= kQualitySaturation;
      e.valid[k] = false;
    }
    complete = complete && e.valid[k];
  }
  // A pipeline that needs every IMU skips an incomplete epoch; the next row says so.
  if (!complete && !inner_->tolerates_imu_faults()) {
    pending_ |= kQualityImuEpochSkipped;
    return false;
  }
  if (!inner_->on_imu(e, out)) return false;
  // The streams' silence, from the first sample of each on.
  auto silent = [&](const std::optional<double>& t_last, double timeout) {
    return t_last && e.t - *t_last > timeout;
  };
  std::uint32_t q = pending_;
  if (silent(t_gnss_, limits_.gnss_timeout)) q |= kQualityGnssOutage;
  if (silent(t_heading_, limits_.heading_timeout)) q |= kQualityHeadingMissing;
  if (silent(t_wind_, limits_.wind_timeout)) q |= kQualityWindStale;
  if (silent(t_propulsion_, limits_.propulsion_timeout)) q |= kQualityPropulsionStale;
  out.quality |= q;
  pending_ = 0;
  quality_log_.add(out.t, out.quality);
  return true;
}

void IngestionGuard::report_health() const {
  inner_->report_health();
  const std::vector<std::string> dropped = drops_.summary();
  for (size_t i = 0; i < dropped.size(); ++i)
    report(drops_.entries()[i].t_first, dropped[i]);
  const std::vector<std::string> lines = quality_log_.summary();
  if (lines.empty()) return;
  // The account closes the run: it carries the last row's time.
  const double t_end = quality_log_.t_last();
  report(t_end, fmt::format("quality: {} of {} rows degraded", quality_log_.degraded_rows(),
                            quality_log_.rows()));
  for (const std::string& line : lines)
    report(t_end, "quality: " + line);
}

}  // namespace iceload
