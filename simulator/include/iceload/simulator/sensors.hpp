// The ship's sensors: IMU grades (named presets with datasheet-like numbers) and error models,
// GNSS, gyrocompass, anemometer, propulsion feedback and an optional speed log (SensorSuite). Every
// stream has its own seeded generator, so adding a sensor or changing one rate leaves the other
// streams' noise unchanged.
//
// IMU output (eq. (4), extended): for each sample interval Δ = 1/rate,
//   f_s = q( (I + S_a) f̄_s + b_a + w_a ),  ω_s = q( (I + S_g) ω̄_s + b_g + w_g ),
// with f̄_s, ω̄_s the true means over the interval in the IMU's own axes, S a fixed matrix of
// scale-factor errors (diagonal) and cross-axis sensitivities (off-diagonal), b = b_GM + b_RW a
// first-order Gauss–Markov bias instability plus a bias random walk, w white noise of density N
// (σ = N √rate for an interval mean), q() quantisation to the output LSB.
//
// Speed log (optional): the velocity of its transducer through the water in body axes,
//   v_w_b = v_b + ω_b × r_log − R_nbᵀ c_n,  read as  (1 + s) v_w_b + w  (along and across),
// with s one scale-factor error per run and w white noise per sample and axis.
//
// Faults (scenario [faults], docs/scenarios.md): injected into what the sensors write, after the
// error models, so every random stream is drawn as without them and the truth is untouched.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "iceload/estimator/geodetic.hpp"
#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/propulsion_state.hpp"
#include "iceload/estimator/vessel.hpp"
#include "iceload/simulator/random.hpp"
#include "iceload/simulator/state.hpp"

namespace iceload::sim {

struct InertialAxisGrade {
  double noise_density = 0.0;     // white noise, unit/√Hz (m/s²/√Hz or rad/s/√Hz)
  double bias_instability = 0.0;  // Gauss–Markov σ, unit
  double bias_time = 100.0;       // Gauss–Markov correlation time, s
  double bias_random_walk = 0.0;  // unit/s/√Hz
  double scale_factor = 0.0;      // 1σ, fraction
  double cross_axis = 0.0;        // 1σ, fraction
  double quantum = 0.0;           // output LSB, unit (0: none)
};

struct ImuGrade {
  std::string name;
  InertialAxisGrade accel, gyro;
  // A MEMS industrial grade (e.g. the class of Xsens MTi-600 / ADIS1647x datasheets).
  static ImuGrade mems();
  // A tactical grade (the class of Honeywell HG1700 / KVH 1750 datasheets).
  static ImuGrade tactical();
  // No error at all (the noise-free mode).
  static ImuGrade ideal();
};

inline constexpr double kForever = std::numeric_limits<double>::infinity();

// When a fault acts: from t for duration, t ≤ time < t + duration (1 ns of slack on both ends, so
// that decimal times in a scenario meet the sample times n / rate).
struct FaultWindow {
  double t = 0.0;              // s
  double duration = kForever;  // s
  bool covers(double time) const;
};

// gnss_jump: the offset on every fix in the window; gnss_spike: on the first fix at or after t.
struct GnssOffsetFault {
  FaultWindow when;
  double north = 0.0, east = 0.0;  // m
};

// gnss_degraded: the receiver reports `hdop` and its noise grows by hdop / gnss_hdop (a poor
// satellite geometry, multipath near ice ridges or the superstructure).
struct GnssDegradedFault {
  FaultWindow when;
  double hdop = 5.0;
};

// imu_bias_step (value in m/s²), imu_scale_step (value relative: (1 + value) f), imu_axis_dead
// (reads 0): one accelerometer axis of one IMU.
struct ImuAxisFault {
  int imu = 0;   // 0-based
  int axis = 0;  // 0, 1, 2: the IMU's own x, y, z
  FaultWindow when;
  double value = 0.0;
};

// imu_stuck (the reading at t repeated, all six channels) and imu_saturation (the accelerometer
// clipped at ±range per axis).
struct ImuFault {
  int imu = 0;  // 0-based
  FaultWindow when;
  double range = 0.0;  // m/s², saturation only
};

struct SensorFaults {
  std::vector<GnssOffsetFault> gnss_jump, gnss_spike;
  std::vector<FaultWindow> gnss_outage;  // no GNSS rows
  std::vector<GnssDegradedFault> gnss_degraded;
  std::vector<FaultWindow> gnss_no_fix;  // rows of fix quality 0 repeating the last position
  std::vector<ImuAxisFault> imu_bias_step, imu_scale_step, imu_axis_dead;
  std::vector<ImuFault> imu_stuck, imu_saturation;
  std::vector<FaultWindow> heading_dropout;   // no heading rows
  std::vector<FaultWindow> propulsion_stale;  // the last propulsion row repeated, new time stamps
};

// The log a fault changes, for the note in that file: gnss.csv, heading.csv, propulsion.csv or the
// IMU's own file.
enum class FaultLog { gnss, heading, propulsion, imu };
struct FaultNote {
  FaultLog log = FaultLog::gnss;
  int imu = -1;      // 0-based, FaultLog::imu only
  std::string text;  // in the scenario's syntax: `[[faults.gnss_jump]] t = 200, duration = 10, …`
};
std::vector<FaultNote> describe_faults(const SensorFaults& faults);

struct SensorParams {
  ImuGrade imu = ImuGrade::mems();
  double imu_rate = 100.0;                // Hz (must divide the physics rate)
  double misalignment = 0.3 * kDegToRad;  // 1σ per axis, unknown to the estimator, rad
  double gnss_rate = 1.0;                 // Hz
  double gnss_sigma_horizontal = 0.5;     // m
  double gnss_sigma_vertical = 1.0;       // m
  // The HDOP the receiver reports in open sky, at which the σ above hold (GPS + GLONASS at 81° N:
  // about 0.8–1.0); gnss.csv logs it with fix quality 1 (GGA).
  double gnss_hdop = 0.9;
  double origin_lat = 81.0, origin_lon = 20.0, origin_alt = 0.0;  // deg, deg, m (north of Svalbard)
  double heading_rate = 10.0;                                     // Hz
  double heading_sigma = 0.1 * kDegToRad;
  double wind_rate = 1.0;         // Hz
  double wind_speed_sigma = 0.3;  // m/s
  double wind_angle_sigma = 2.0 * kDegToRad;
  Vec3 anemometer_lever_arm_b = Vec3(5.0, 0.0, -30.0);  // m, on the mast
  double propulsion_rate = 1.0;                         // Hz
  double rpm_sigma = 0.5;                               // rev/min
  double pd_sigma = 0.005;
  double rudder_sigma = 0.2 * kDegToRad;
  double torque_sigma = 0.01;  // relative 1σ of the shaft torque meters (power follows: 2π n Q)
  // The speed log (docs/simulator.md, "Sensors"): off by default, so runs stay as they were. The
  // errors of a calibrated Doppler log, well inside IMO A.824(19)'s 2 % of the speed.
  bool speed_log = false;
  double speed_log_rate = 1.0;                        // Hz
  double speed_log_sigma = 0.02;                      // m/s, white noise per sample and axis
  double speed_log_scale_sigma = 0.005;               // 1σ scale-factor error, drawn once per run
  Vec3 speed_log_lever_arm_b = Vec3(20.0, 0.0, 8.5);  // m, flush in the flat bottom, forward
  bool noise_free = false;  // exact readings (misalignment is kept: it is mounting)
  SensorFaults faults;      // injected into the written readings (none by default)
};

// One IMU's error state (seeded, deterministic).
class ImuErrorModel {
 public:
  ImuErrorModel(const ImuGrade& grade, double rate, uint64_t seed);
  // Apply the error model to one interval mean (sensor axes).
  void apply(Vec3& f_s, Vec3& omega_s);

 private:
  struct Axis {
    Mat3 S = Mat3::Zero();
    Vec3 b_gm = Vec3::Zero(), b_rw = Vec3::Zero();
    double phi = 0.0, q_gm = 0.0, q_rw = 0.0, sigma_w = 0.0, quantum = 0.0;
  };
  void init(Axis& a, const InertialAxisGrade& g);
  Vec3 step(Axis& a, const Vec3& x);
  Axis accel_, gyro_;
  double dt_;
  Rng rng_;
};

// Physics substeps per sample of each stream.
struct SensorRatios {
  int imu = 1, gnss = 100, heading = 10, wind = 100, propulsion = 100, speed_log = 100;
};

// What the sensors see at the end of a substep.
struct SensorInputs {
  const HullState& hull;             // state at the sample time
  const Vec3& a_b;                   // inertial acceleration of CO over the substep, body axes
  const Vec3& alpha_b;               // angular acceleration over the substep
  const PropulsionState& actuators;  // shafts, pitches, rudders
  const Vec3& air_at_anemometer_b;   // air velocity relative to the anemometer, body axes
  const Vec3& water_at_speed_log_b;  // the speed log's velocity through the water, body axes
  const std::array<double, 2>* shaft_torque = nullptr;  // N m, port, stbd (null: not logged)
  double t = 0.0;  // s, the sample time (state n: n / physics rate), for the faults
};

// Every sensor of the ship: the IMUs (eqs. (4)-(5): the specific force at each lever arm, interval
// means in the IMU's own axes, the error model), GNSS at its antenna, the gyrocompass, the
// anemometer, the propulsion feedback and the speed log. Streams (of the run's seed): GNSS 2,
// heading 3, anemometer 4, propulsion 5, the mounting errors 6, torque meters 8, speed log 9,
// IMU i 100 + i (7 is the lever-arm survey of told_vessel, run.hpp).
class SensorSuite {
 public:
  SensorSuite(const SensorParams& params, const VesselParams& vessel, const SensorRatios& every,
              uint64_t seed);
  // The end of substep n − 1 (state n): adds the substep to the IMU means and writes the sensor
  // readings that became due into `out` (its truth is left alone).
  void sample(long n, const SensorInputs& in, Samples& out);
  // The true IMU mounting angles (installation + misalignment), rad.
  const std::vector<Vec3>& mounting() const { return model_.mounting; }

 private:
  struct Model {
    SensorParams p;
    SensorRatios every;
    std::vector<Vec3> imu_lever_arm_b;  // m
    std::vector<Vec3> mounting;         // true installation angles, rad
    std::vector<Mat3> R_bs;             // sensor → body
    Vec3 gnss_lever_arm_b = Vec3::Zero();
    double gravity = 9.81;  // m/s²
  };
  struct State {
    std::vector<ImuErrorModel> imu_error;
    std::vector<Vec3> sum_f, sum_w;  // interval sums, sensor axes
    int imu_count = 0;
    Rng gnss_rng{0}, heading_rng{0}, anemometer_rng{0}, propulsion_rng{0}, torque_rng{0};
    Rng speed_log_rng{0};
    double speed_log_scale = 0.0;  // s of (1 + s) v, drawn once
    // faults: the spikes done, the readings held by stuck IMUs and by a stale propulsion log
    std::vector<char> spike_done;
    bool have_fix = false;
    std::array<double, 3> last_fix{};  // lat, lon, alt: what a receiver without a fix repeats
    std::vector<char> stuck_held;
    std::vector<std::array<double, 6>> stuck_reading;
    bool have_propulsion = false;
    std::array<double, 6> last_propulsion{};
    std::array<double, 4> last_shaft{};
  };
  void sample_imus(long n, const SensorInputs& in, Samples& out);
  void sample_others(long n, const SensorInputs& in, Samples& out);
  void imu_faults(size_t imu, double t, Vec3& f, Vec3& omega);
  static Model make_model(const SensorParams& params, const VesselParams& vessel,
                          const SensorRatios& every, uint64_t seed);
  const Model model_;
  State state_;
  LocalNed geo_;  // NED about the origin ↔ WGS84
};

}  // namespace iceload::sim
