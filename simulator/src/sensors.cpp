#include "iceload/simulator/sensors.hpp"

#include <fmt/format.h>

#include <cmath>

#include "iceload/estimator/error.hpp"

namespace iceload::sim {

namespace {
constexpr double kMicroG = 9.80665e-6;  // m/s²
constexpr double kDegPerHour = kDegToRad / 3600.0;
constexpr double kFaultSlack = 1e-9;  // s, a scenario's decimal times against n / rate
constexpr std::array<const char*, 3> kAxisNames = {"x", "y", "z"};

// `t = …, duration = …` of a window (no duration: for ever).
std::string window_text(const FaultWindow& w) {
  std::string s = fmt::format("t = {}", w.t);
  if (w.duration != kForever) s += fmt::format(", duration = {}", w.duration);
  return s;
}

double wrap_deg360(double deg) {
  double h = std::fmod(deg, 360.0);
  if (h < 0.0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}
}  // namespace

bool FaultWindow::covers(double time) const {
  return time >= t - kFaultSlack && time < t + duration - kFaultSlack;
}

// One note per fault, in the scenario's own syntax, with the log it changes.
std::vector<FaultNote> describe_faults(const SensorFaults& f) {
  std::vector<FaultNote> notes;
  auto note = [&](FaultLog log, int imu, const std::string& kind, const std::string& keys) {
    notes.push_back({log, imu, fmt::format("[[faults.{}]] {}", kind, keys)});
  };
  for (const GnssOffsetFault& j : f.gnss_jump) {
    note(FaultLog::gnss, -1, "gnss_jump",
         fmt::format("{}, north = {}, east = {}", window_text(j.when), j.north, j.east));
  }
  for (const FaultWindow& w : f.gnss_outage)
    note(FaultLog::gnss, -1, "gnss_outage", window_text(w));
  for (const GnssDegradedFault& d : f.gnss_degraded)
    note(FaultLog::gnss, -1, "gnss_degraded",
         fmt::format("{}, hdop = {}", window_text(d.when), d.hdop));
  for (const FaultWindow& w : f.gnss_no_fix)
    note(FaultLog::gnss, -1, "gnss_no_fix", window_text(w));
  for (const GnssOffsetFault& s : f.gnss_spike) {
    note(FaultLog::gnss, -1, "gnss_spike",
         fmt::format("t = {}, north = {}, east = {}", s.when.t, s.north, s.east));
  }
  auto axis_notes = [&](const std::vector<ImuAxisFault>& list, const std::string& kind,
                        bool has_value) {
    for (const ImuAxisFault& a : list) {
      std::string keys = fmt::format("imu = {}, {}, axis = \"{}\"", a.imu + 1, window_text(a.when),
                                     kAxisNames.at(static_cast<size_t>(a.axis)));
      if (has_value) keys += fmt::format(", value = {}", a.value);
      note(FaultLog::imu, a.imu, kind, keys);
    }
  };
  axis_notes(f.imu_bias_step, "imu_bias_step", true);
  axis_notes(f.imu_scale_step, "imu_scale_step", true);
  for (const ImuFault& s : f.imu_stuck) {
    note(FaultLog::imu, s.imu, "imu_stuck",
         fmt::format("imu = {}, {}", s.imu + 1, window_text(s.when)));
  }
  axis_notes(f.imu_axis_dead, "imu_axis_dead", false);
  for (const ImuFault& s : f.imu_saturation) {
    note(FaultLog::imu, s.imu, "imu_saturation",
         fmt::format("imu = {}, {}, range = {}", s.imu + 1, window_text(s.when), s.range));
  }
  for (const FaultWindow& w : f.heading_dropout)
    note(FaultLog::heading, -1, "heading_dropout", window_text(w));
  for (const FaultWindow& w : f.propulsion_stale)
    note(FaultLog::propulsion, -1, "propulsion_stale", window_text(w));
  return notes;
}

ImuGrade ImuGrade::mems() {
  ImuGrade g;
  g.name = "mems";
  g.accel.noise_density = 60.0 * kMicroG;     // 60 µg/√Hz
  g.accel.bias_instability = 40.0 * kMicroG;  // 40 µg
  g.accel.bias_time = 100.0;
  g.accel.bias_random_walk = 2.0e-5;            // m/s³/√Hz
  g.accel.scale_factor = 1.0e-3;                // 0.1 %
  g.accel.cross_axis = 5.0e-4;                  // 0.05 %
  g.accel.quantum = 1.0e-4;                     // m/s²
  g.gyro.noise_density = 0.007 * kDegToRad;     // 0.007 °/s/√Hz
  g.gyro.bias_instability = 8.0 * kDegPerHour;  // 8 °/h
  g.gyro.bias_time = 100.0;
  g.gyro.bias_random_walk = 1.0e-6;  // rad/s²/√Hz
  g.gyro.scale_factor = 1.0e-3;
  g.gyro.cross_axis = 5.0e-4;
  g.gyro.quantum = 1.0e-6;  // rad/s
  return g;
}

ImuGrade ImuGrade::tactical() {
  ImuGrade g;
  g.name = "tactical";
  g.accel.noise_density = 25.0 * kMicroG;     // 25 µg/√Hz (VRW ≈ 0.015 m/s/√h)
  g.accel.bias_instability = 20.0 * kMicroG;  // 20 µg
  g.accel.bias_time = 300.0;
  g.accel.bias_random_walk = 2.0e-6;
  g.accel.scale_factor = 1.5e-4;  // 150 ppm
  g.accel.cross_axis = 1.0e-4;
  g.accel.quantum = 1.0e-5;
  g.gyro.noise_density = 0.1 * kDegToRad / 60.0;  // ARW 0.1 °/√h = 0.1/60 °/s/√Hz
  g.gyro.bias_instability = 1.0 * kDegPerHour;    // 1 °/h
  g.gyro.bias_time = 300.0;
  g.gyro.bias_random_walk = 1.0e-8;
  g.gyro.scale_factor = 1.5e-4;
  g.gyro.cross_axis = 1.0e-4;
  g.gyro.quantum = 1.0e-7;
  return g;
}

ImuGrade ImuGrade::ideal() {
  ImuGrade g;
  g.name = "ideal";
  return g;
}

ImuErrorModel::ImuErrorModel(const ImuGrade& grade, double rate, uint64_t seed)
    : dt_(1.0 / rate), rng_(seed) {
  init(accel_, grade.accel);
  init(gyro_, grade.gyro);
}

void ImuErrorModel::init(Axis& a, const InertialAxisGrade& g) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      a.S(r, c) = (r == c ? g.scale_factor : g.cross_axis) * rng_.normal();
    }
  }
  // Gauss–Markov started from its stationary distribution (the turn-on bias).
  for (int k = 0; k < 3; ++k)
    a.b_gm[k] = g.bias_instability * rng_.normal();
  a.phi = std::exp(-dt_ / g.bias_time);
  a.q_gm = g.bias_instability * std::sqrt(1.0 - a.phi * a.phi);
  a.q_rw = g.bias_random_walk * std::sqrt(dt_);
  a.sigma_w = g.noise_density / std::sqrt(dt_);  // σ of an interval mean: N √rate
  a.quantum = g.quantum;
}

Vec3 ImuErrorModel::step(Axis& a, const Vec3& x) {
  Vec3 y = x + a.S * x + a.b_gm + a.b_rw;
  for (int k = 0; k < 3; ++k) {
    y[k] += a.sigma_w * rng_.normal();
    a.b_gm[k] = a.phi * a.b_gm[k] + a.q_gm * rng_.normal();
    a.b_rw[k] += a.q_rw * rng_.normal();
    if (a.quantum > 0.0) y[k] = a.quantum * std::round(y[k] / a.quantum);
  }
  return y;
}

void ImuErrorModel::apply(Vec3& f_s, Vec3& omega_s) {
  f_s = step(accel_, f_s);
  omega_s = step(gyro_, omega_s);
}

SensorSuite::Model SensorSuite::make_model(const SensorParams& params, const VesselParams& vessel,
                                           const SensorRatios& every, uint64_t seed) {
  Model m;
  m.p = params;
  m.every = every;
  // The true mounting: installation plus a misalignment the estimator is not told.
  Rng mount_rng(stream_seed(seed, 6));
  for (const ImuMount& imu : vessel.imus) {
    Vec3 mis(mount_rng.normal(), mount_rng.normal(), mount_rng.normal());
    m.imu_lever_arm_b.push_back(imu.lever_arm_b);
    m.mounting.push_back(imu.installation + params.misalignment * mis);
    m.R_bs.push_back(R_nb_from_euler(m.mounting.back()));
  }
  m.gnss_lever_arm_b = vessel.gnss.lever_arm_b;
  m.gravity = vessel.env.gravity;
  return m;
}

SensorSuite::SensorSuite(const SensorParams& params, const VesselParams& vessel,
                         const SensorRatios& every, uint64_t seed)
    : model_(make_model(params, vessel, every, seed)),
      geo_(params.origin_lat, params.origin_lon, params.origin_alt) {
  state_.gnss_rng = Rng(stream_seed(seed, 2));
  state_.heading_rng = Rng(stream_seed(seed, 3));
  state_.anemometer_rng = Rng(stream_seed(seed, 4));
  state_.propulsion_rng = Rng(stream_seed(seed, 5));
  state_.torque_rng = Rng(stream_seed(seed, 8));
  // the speed log: its scale-factor error first, then its noise, from its own stream
  state_.speed_log_rng = Rng(stream_seed(seed, 9));
  if (params.speed_log && !params.noise_free) {
    state_.speed_log_scale = params.speed_log_scale_sigma * state_.speed_log_rng.normal();
  }
  // faults: every IMU named must exist (the scenario parser says which key; this is the check
  // for options built in code)
  const SensorFaults& f = params.faults;
  auto check_imu = [&](int imu) {
    if (imu < 0 || static_cast<size_t>(imu) >= model_.mounting.size()) {
      throw InputError(fmt::format("faults: IMU {} of {}", imu + 1, model_.mounting.size()));
    }
  };
  for (const auto* list : {&f.imu_bias_step, &f.imu_scale_step, &f.imu_axis_dead}) {
    for (const ImuAxisFault& a : *list) {
      check_imu(a.imu);
      if (a.axis < 0 || a.axis > 2) throw InputError("faults: axis must be 0, 1 or 2");
    }
  }
  for (const auto* list : {&f.imu_stuck, &f.imu_saturation}) {
    for (const ImuFault& a : *list)
      check_imu(a.imu);
  }
  state_.spike_done.assign(f.gnss_spike.size(), 0);
  state_.stuck_held.assign(f.imu_stuck.size(), 0);
  state_.stuck_reading.resize(f.imu_stuck.size());
  const ImuGrade grade = params.noise_free ? ImuGrade::ideal() : params.imu;
  for (size_t i = 0; i < model_.mounting.size(); ++i) {
    state_.imu_error.emplace_back(grade, params.imu_rate, stream_seed(seed, 100 + i));
    state_.sum_f.push_back(Vec3::Zero());
    state_.sum_w.push_back(Vec3::Zero());
  }
}

// State n, accelerations of the substep that led to it (eq. (4), (5)).
void SensorSuite::sample(long n, const SensorInputs& in, Samples& out) {
  sample_imus(n, in, out);
  sample_others(n, in, out);
}

// The specific force at each lever arm and the angular rate, summed in the IMU's axes; the means
// with their errors when due.
void SensorSuite::sample_imus(long n, const SensorInputs& in, Samples& out) {
  const Model& m = model_;
  State& st = state_;
  const HullState& s = in.hull;
  const Vec3 g_b = s.R_nb.transpose() * Vec3(0.0, 0.0, m.gravity);
  const Vec3& w = s.omega_b;
  for (size_t i = 0; i < m.R_bs.size(); ++i) {
    const Vec3& l = m.imu_lever_arm_b[i];
    const Vec3 f_b = in.a_b + in.alpha_b.cross(l) + w.cross(w.cross(l)) - g_b;  // eq. (5) − g
    st.sum_f[i] += m.R_bs[i].transpose() * f_b;                                 // f_s = R_bsᵀ f_b
    st.sum_w[i] += m.R_bs[i].transpose() * w;
  }
  ++st.imu_count;
  if (n % m.every.imu != 0) return;
  out.imu_due = true;
  for (size_t i = 0; i < m.R_bs.size(); ++i) {
    Vec3 f = st.sum_f[i] / st.imu_count, om = st.sum_w[i] / st.imu_count;
    if (!m.p.noise_free) st.imu_error[i].apply(f, om);
    imu_faults(i, in.t, f, om);
    out.imu.push_back({f.x(), f.y(), f.z(), om.x(), om.y(), om.z()});
    st.sum_f[i].setZero();
    st.sum_w[i].setZero();
  }
  st.imu_count = 0;
}

// The faults of IMU `imu` at time t on its reading, in this order: scale steps, bias steps, dead
// axes, saturation, then a stuck IMU repeats what it wrote at the start of its window.
void SensorSuite::imu_faults(size_t imu, double t, Vec3& f, Vec3& omega) {
  const SensorFaults& faults = model_.p.faults;
  const int i = static_cast<int>(imu);
  for (const ImuAxisFault& a : faults.imu_scale_step) {
    if (a.imu == i && a.when.covers(t)) f[a.axis] *= 1.0 + a.value;
  }
  for (const ImuAxisFault& a : faults.imu_bias_step) {
    if (a.imu == i && a.when.covers(t)) f[a.axis] += a.value;
  }
  for (const ImuAxisFault& a : faults.imu_axis_dead) {
    if (a.imu == i && a.when.covers(t)) f[a.axis] = 0.0;
  }
  for (const ImuFault& s : faults.imu_saturation) {
    if (s.imu == i && s.when.covers(t)) f = f.cwiseMax(-s.range).cwiseMin(s.range);
  }
  for (size_t k = 0; k < faults.imu_stuck.size(); ++k) {
    const ImuFault& s = faults.imu_stuck[k];
    if (s.imu != i || !s.when.covers(t)) continue;
    std::array<double, 6>& held = state_.stuck_reading[k];
    if (!state_.stuck_held[k]) {
      held = {f.x(), f.y(), f.z(), omega.x(), omega.y(), omega.z()};
      state_.stuck_held[k] = 1;
    }
    f = Vec3(held[0], held[1], held[2]);
    omega = Vec3(held[3], held[4], held[5]);
  }
}

// GNSS, heading, anemometer, propulsion feedback and the speed log at the sample time.
void SensorSuite::sample_others(long n, const SensorInputs& in, Samples& out) {
  const Model& m = model_;
  const SensorParams& sp = m.p;
  State& st = state_;
  const HullState& s = in.hull;
  const bool nf = sp.noise_free;
  // gnss: the antenna's position with white noise, as WGS84
  if (n % m.every.gnss == 0) {
    out.gnss_due = true;
    Vec3 p = s.p_n + s.R_nb * m.gnss_lever_arm_b;
    const SensorFaults& faults = sp.faults;
    // a degraded geometry: the HDOP reported and the noise grow together
    double hdop = sp.gnss_hdop;
    for (const GnssDegradedFault& d : faults.gnss_degraded) {
      if (d.when.covers(in.t)) hdop = std::max(hdop, d.hdop);
    }
    const double noise_scale = hdop / sp.gnss_hdop;
    if (!nf) {
      p += noise_scale * Vec3(sp.gnss_sigma_horizontal * st.gnss_rng.normal(),
                              sp.gnss_sigma_horizontal * st.gnss_rng.normal(),
                              sp.gnss_sigma_vertical * st.gnss_rng.normal());
    }
    // faults: jumps in their window, a spike on the first fix at or after its t (spent even
    // when an outage drops that fix), no row in an outage
    for (const GnssOffsetFault& j : faults.gnss_jump) {
      if (j.when.covers(in.t)) p += Vec3(j.north, j.east, 0.0);
    }
    for (size_t k = 0; k < faults.gnss_spike.size(); ++k) {
      const GnssOffsetFault& spike = faults.gnss_spike[k];
      if (st.spike_done[k] || !spike.when.covers(in.t)) continue;
      p += Vec3(spike.north, spike.east, 0.0);
      st.spike_done[k] = 1;
    }
    for (const FaultWindow& w : faults.gnss_outage) {
      if (w.covers(in.t)) out.gnss_due = false;
    }
    double lat, lon, h;
    geo_.to_geodetic(p, lat, lon, h);
    out.gnss = {lat, lon, h};
    out.gnss_fix_quality = 1.0;
    out.gnss_hdop = hdop;
    // no fix: quality 0, the last position repeated, HDOP 99.9 (what receivers report)
    bool no_fix = false;
    for (const FaultWindow& w : faults.gnss_no_fix)
      no_fix = no_fix || w.covers(in.t);
    if (no_fix) {
      out.gnss = st.have_fix ? st.last_fix : out.gnss;
      out.gnss_fix_quality = 0.0;
      out.gnss_hdop = 99.9;
    } else if (out.gnss_due) {
      st.have_fix = true;
      st.last_fix = out.gnss;
    }
  }
  // heading: the gyrocompass, true heading with white noise
  if (n % m.every.heading == 0) {
    out.heading_due = true;
    const double noise = nf ? 0.0 : sp.heading_sigma * st.heading_rng.normal();
    out.heading = wrap_deg360((s.euler.z() + noise) * kRadToDeg);
    // fault: no row in a dropout
    for (const FaultWindow& w : sp.faults.heading_dropout) {
      if (w.covers(in.t)) out.heading_due = false;
    }
  }
  // wind: the anemometer's relative wind, speed and the angle it comes from, clockwise from bow
  if (n % m.every.wind == 0) {
    out.wind_due = true;
    const Vec3& rel = in.air_at_anemometer_b;
    double speed = std::hypot(rel.x(), rel.y());
    double angle = std::atan2(-rel.y(), -rel.x());
    if (!nf) {
      speed = std::abs(speed + sp.wind_speed_sigma * st.anemometer_rng.normal());
      angle += sp.wind_angle_sigma * st.anemometer_rng.normal();
    }
    out.wind = {speed, wrap_deg360(angle * kRadToDeg)};
  }
  // propulsion: shaft speeds, pitches and rudder angles as fed back
  if (n % m.every.propulsion == 0) {
    out.propulsion_due = true;
    const PropulsionState& act = in.actuators;
    auto nz = [&](double sigma) { return nf ? 0.0 : sigma * st.propulsion_rng.normal(); };
    out.propulsion = {act.rpm[0] + nz(sp.rpm_sigma),
                      act.rpm[1] + nz(sp.rpm_sigma),
                      act.pd[0] + nz(sp.pd_sigma),
                      act.pd[1] + nz(sp.pd_sigma),
                      (act.rudder[0] + nz(sp.rudder_sigma)) * kRadToDeg,
                      (act.rudder[1] + nz(sp.rudder_sigma)) * kRadToDeg};
    // shaft torque and power, as torque meters log them (their own noise stream)
    if (in.shaft_torque) {
      out.shaft_logged = true;
      for (size_t i = 0; i < 2; ++i) {
        const double e = nf ? 0.0 : sp.torque_sigma * st.torque_rng.normal();
        const double Q = (*in.shaft_torque)[i] * (1.0 + e);
        out.shaft[i] = Q;
        out.shaft[2 + i] = 2.0 * kPi * act.rpm[i] / 60.0 * Q;
      }
    }
    // fault: a stale log repeats its last reading before the window (the first one in it when
    // there is none), with new time stamps
    bool stale = false;
    for (const FaultWindow& w : sp.faults.propulsion_stale)
      stale = stale || w.covers(in.t);
    if (stale && st.have_propulsion) {
      out.propulsion = st.last_propulsion;
      out.shaft = st.last_shaft;
    } else {
      st.last_propulsion = out.propulsion;
      st.last_shaft = out.shaft;
      st.have_propulsion = true;
    }
  }
  // speed log: the transducer's water velocity along and across, (1 + s) v + w
  if (sp.speed_log && n % m.every.speed_log == 0) {
    out.speed_log_due = true;
    const Vec3& v = in.water_at_speed_log_b;
    for (int i = 0; i < 2; ++i) {
      const double w = nf ? 0.0 : sp.speed_log_sigma * st.speed_log_rng.normal();
      out.speed_log[static_cast<size_t>(i)] = (1.0 + st.speed_log_scale) * v[i] + w;
    }
  }
}

}  // namespace iceload::sim
