#include "iceload/simulator/sensors.hpp"

#include <cmath>

namespace iceload::sim {

namespace {
constexpr double kMicroG = 9.80665e-6;  // m/s²
constexpr double kDegPerHour = kDegToRad / 3600.0;

double wrap_deg360(double deg) {
  double h = std::fmod(deg, 360.0);
  if (h < 0.0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}
}  // namespace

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
    out.imu.push_back({f.x(), f.y(), f.z(), om.x(), om.y(), om.z()});
    st.sum_f[i].setZero();
    st.sum_w[i].setZero();
  }
  st.imu_count = 0;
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
    if (!nf) {
      p += Vec3(sp.gnss_sigma_horizontal * st.gnss_rng.normal(),
                sp.gnss_sigma_horizontal * st.gnss_rng.normal(),
                sp.gnss_sigma_vertical * st.gnss_rng.normal());
    }
    double lat, lon, h;
    geo_.to_geodetic(p, lat, lon, h);
    out.gnss = {lat, lon, h};
  }
  // heading: the gyrocompass, true heading with white noise
  if (n % m.every.heading == 0) {
    out.heading_due = true;
    const double noise = nf ? 0.0 : sp.heading_sigma * st.heading_rng.normal();
    out.heading = wrap_deg360((s.euler.z() + noise) * kRadToDeg);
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
