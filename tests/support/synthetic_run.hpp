// Sensor streams of an analytic trajectory (tests only): the IMUs, GNSS, gyrocompass, wind and
// propulsion readings a ship would log, in time order, optionally with white noise. They can be
// fed to a Pipeline directly or written as a run directory (design.md) for the CLI.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>

#include "iceload/estimator/csv.hpp"
#include "iceload/estimator/geodetic.hpp"
#include "iceload/estimator/pipeline.hpp"
#include "iceload/estimator/vessel.hpp"
#include "support/analytic_trajectory.hpp"

namespace iceload::test {

struct SyntheticOptions {
  double duration = 120.0;                                   // s
  double imu_rate = 100.0;                                   // Hz
  double gnss_rate = 1.0;                                    // Hz
  double heading_rate = 10.0;                                // Hz
  double aux_rate = 1.0;                                     // Hz, wind and propulsion
  double sigma_accel = 0.0;                                  // m/s², white, per sample
  double sigma_gyro = 0.0;                                   // rad/s, white, per sample
  double sigma_gnss = 0.0;                                   // m, horizontal and vertical
  double sigma_heading = 0.0;                                // rad
  double wind_speed = 10.0, wind_angle = 135.0 * kDegToRad;  // relative, MWV
  PropulsionState propulsion{{120.0, 120.0}, {1.0, 1.0}, {0.0, 0.0}};
  double lat0 = 80.5, lon0 = 10.0;  // geodetic origin, deg
  uint64_t seed = 1;
};

// The long logs of the logs-of-days benchmark and test (make_long_run, LongLog): the noise of the
// MEMS grade the aided pipeline's defaults assume (6 mm/s² and 1.2 mrad/s per sample, GNSS 0.5 m,
// gyrocompass 0.1°), propellers at 135 rpm.
inline SyntheticOptions long_log_options(double seconds) {
  SyntheticOptions so;
  so.duration = seconds;
  so.sigma_accel = 6.0e-3;
  so.sigma_gyro = 1.2e-3;
  so.sigma_gnss = 0.5;
  so.sigma_heading = 0.1 * kDegToRad;
  so.propulsion.rpm = {135.0, 135.0};
  return so;
}

class SyntheticRun {
 public:
  SyntheticRun(const AnalyticTrajectory& traj, const VesselParams& vessel, SyntheticOptions o)
      : traj_(traj), vessel_(vessel), o_(o), ned_(o.lat0, o.lon0, 0.0) {
    vessel_.gnss.has_origin = true;
    vessel_.gnss.origin_lat_deg = o.lat0;
    vessel_.gnss.origin_lon_deg = o.lon0;
    vessel_.gnss.origin_alt = 0.0;
  }
  const VesselParams& vessel() const { return vessel_; }

  // Calls sink.gnss(GnssFix), .heading(HeadingSample), .wind(WindSample),
  // .propulsion(PropulsionSample) and .imu(ImuEpoch, TrajectoryPoint) in time order (other
  // streams before an IMU epoch at the same time).
  template <typename Sink>
  void generate(Sink&& sink) const {
    std::mt19937_64 rng(o_.seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    auto noise3 = [&](double s) { return Vec3(s * n01(rng), s * n01(rng), s * n01(rng)); };
    const long n_imu = static_cast<long>(o_.duration * o_.imu_rate);
    const int ratio_gnss = static_cast<int>(o_.imu_rate / o_.gnss_rate);
    const int ratio_heading = static_cast<int>(o_.imu_rate / o_.heading_rate);
    const int ratio_aux = static_cast<int>(o_.imu_rate / o_.aux_rate);
    for (long k = 0; k < n_imu; ++k) {
      const double t = static_cast<double>(k) / o_.imu_rate;
      const TrajectoryPoint x = traj_.at(t);
      if (k % ratio_aux == 0) {
        sink.wind(WindSample{t, o_.wind_speed, o_.wind_angle});
        sink.propulsion(PropulsionSample{t, o_.propulsion});
      }
      if (k % ratio_gnss == 0) {
        const Vec3 p_ant = x.p_n + x.R_nb * vessel_.gnss.lever_arm_b + noise3(o_.sigma_gnss);
        GnssFix fix{t, 0, 0, 0};
        ned_.to_geodetic(p_ant, fix.lat_deg, fix.lon_deg, fix.alt);
        sink.gnss(fix);
      }
      if (k % ratio_heading == 0) {
        sink.heading(HeadingSample{t, wrap_2pi(x.euler.z() + o_.sigma_heading * n01(rng))});
      }
      ImuEpoch epoch;
      epoch.t = t;
      epoch.count = static_cast<int>(vessel_.imus.size());
      for (size_t i = 0; i < vessel_.imus.size(); ++i) {
        const ImuMount& m = vessel_.imus[i];
        const Mat3 R_bs = R_nb_from_euler(m.installation);
        epoch.imu[i].f_s =
            R_bs.transpose() * traj_.specific_force_b(x, m.lever_arm_b) + noise3(o_.sigma_accel);
        epoch.imu[i].omega_s = R_bs.transpose() * x.omega_b + noise3(o_.sigma_gyro);
      }
      sink.imu(epoch, x);
    }
  }

  // The "ice load" that makes eq. (1) hold for this trajectory under the vessel's own models:
  // τ_i = M a − τ_p − τ_h − τ_w (surge, sway, yaw). The paper pipeline must recover it.
  Vec3 implied_ice_load(const TrajectoryPoint& x) const {
    const double psi_dot = x.euler_dot.z();
    return inertia_load(vessel_, x.a_b.x(), x.a_b.y(), x.alpha_b.z()) -
           propulsion_load(vessel_, BSeries::standard(), o_.propulsion, x.v_b.x()).tau -
           hydrodynamic_load(vessel_, x.v_b.x(), x.v_b.y(), psi_dot) -
           wind_load(vessel_, o_.wind_speed, o_.wind_angle);
  }

  // Writes RUN_DIR/sensors/*.csv and RUN_DIR/vessel.toml.
  void write_run_dir(const std::filesystem::path& dir) const {
    std::filesystem::create_directories(dir / "sensors");
    std::vector<std::unique_ptr<CsvWriter>> imu;
    for (const ImuMount& m : vessel_.imus) {
      imu.push_back(std::make_unique<CsvWriter>(
          dir / m.file, std::vector<std::string>{"t", "fx", "fy", "fz", "wx", "wy", "wz"}));
    }
    CsvWriter gnss(dir / "sensors/gnss.csv", {"t", "lat", "lon", "alt"});
    CsvWriter heading(dir / "sensors/heading.csv", {"t", "heading"});
    CsvWriter wind(dir / "sensors/wind.csv", {"t", "speed", "angle"});
    CsvWriter prop(dir / "sensors/propulsion.csv", {"t", "rpm_port", "rpm_stbd", "pd_port",
                                                    "pd_stbd", "rudder_port", "rudder_stbd"});
    struct Sink {
      std::vector<std::unique_ptr<CsvWriter>>& imus;
      CsvWriter &g, &h, &w, &p;
      void gnss(const GnssFix& f) { g.row(std::vector<double>{f.t, f.lat_deg, f.lon_deg, f.alt}); }
      void heading(const HeadingSample& s) {
        h.row(std::vector<double>{s.t, s.heading * kRadToDeg});
      }
      void wind(const WindSample& s) {
        w.row(std::vector<double>{s.t, s.speed, s.angle * kRadToDeg});
      }
      void propulsion(const PropulsionSample& s) {
        const PropulsionState& c = s.state;
        p.row(std::vector<double>{s.t, c.rpm[0], c.rpm[1], c.pd[0], c.pd[1],
                                  c.rudder[0] * kRadToDeg, c.rudder[1] * kRadToDeg});
      }
      void imu(const ImuEpoch& e, const TrajectoryPoint&) {
        for (int i = 0; i < e.count; ++i) {
          const ImuSample& s = e.imu[i];
          imus[i]->row(std::vector<double>{e.t, s.f_s.x(), s.f_s.y(), s.f_s.z(), s.omega_s.x(),
                                           s.omega_s.y(), s.omega_s.z()});
        }
      }
    };
    generate(Sink{imu, gnss, heading, wind, prop});
    for (auto& w : imu)
      w->commit();
    gnss.commit();
    heading.commit();
    wind.commit();
    prop.commit();
    std::ofstream(dir / "vessel.toml") << vessel_to_toml(vessel_);
  }

 private:
  const AnalyticTrajectory& traj_;
  VesselParams vessel_;
  SyntheticOptions o_;
  LocalNed ned_;
};

}  // namespace iceload::test
