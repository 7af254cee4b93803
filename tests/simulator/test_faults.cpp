// Fault injection ([faults] of the scenario): each kind against the same run without it. The same
// seed gives the same noise, so the written difference is exactly the fault; the truth is the same
// file with and without faults; bad keys are refused naming the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "iceload/estimator/geodetic.hpp"
#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/simulator/run.hpp"
#include "sim_support.hpp"

namespace iceload::sim {
namespace {

namespace fs = std::filesystem;
using Rows = std::vector<std::vector<double>>;

// Open water at 6 m/s with a turn, MEMS noise, 20 s: every stream varies from sample to sample.
SimOptions base_options() {
  SimOptions o = test::calm_options(6.0);
  o.run.duration = 20.0;
  o.run.scene_rate = 0.0;
  o.autopilot.heading = {{0.0, 0.0}, {2.0, 20.0 * kDegToRad}};
  return o;
}

// The faults of a [faults] text, through the scenario parser.
SensorFaults parse_faults(const std::string& text) {
  return parse_scenario_string(text, "faults.toml").sensors.faults;
}

// The same scenario simulated without and with the faults.
struct Runs {
  SimOptions options = base_options();
  fs::path clean, faulty;
  explicit Runs(const std::string& faults) {
    clean = test::temp_dir("clean");
    faulty = test::temp_dir("faulty");
    run_simulation(options, clean);
    SimOptions f = options;
    f.sensors.faults = parse_faults(faults);
    run_simulation(f, faulty);
  }
  ~Runs() {
    fs::remove_all(clean);
    fs::remove_all(faulty);
  }
  Runs(const Runs&) = delete;
  Runs& operator=(const Runs&) = delete;
};

// Every column of a run-directory CSV (t first).
Rows all_columns(const fs::path& file) {
  return test::read_csv(file, csv_header(file));
}

// The rows of `rows` whose time is not in [t0, t1).
Rows outside(const Rows& rows, double t0, double t1) {
  Rows out;
  std::copy_if(rows.begin(), rows.end(), std::back_inserter(out),
               [&](const std::vector<double>& r) { return r[0] < t0 || r[0] >= t1; });
  return out;
}

// The GNSS fixes in the local NED frame of the scenario's origin, by time.
std::map<double, Vec3> fixes_ned(const fs::path& dir, const SimOptions& o) {
  const LocalNed geo(o.sensors.origin_lat, o.sensors.origin_lon, o.sensors.origin_alt);
  std::map<double, Vec3> out;
  for (const auto& r : test::read_csv(dir / rundir::kGnssFile, rundir::gnss_columns()))
    out[r[0]] = geo.to_ned(r[1], r[2], r[3]);
  return out;
}

std::string imu_file(int k) {
  return rundir::imu_file(k);  // sensors/imu<k>.csv, k from 1
}

TEST(Faults, GnssJumpOffsetsTheFixesByTheGivenMetres) {
  // 50 m north, 20 m west for 4 s from 5 s; 7.5 m east from 15 s for ever.
  const Runs r(
      "[[faults.gnss_jump]]\nt = 5\nduration = 4\nnorth = 50\neast = -20\n"
      "[[faults.gnss_jump]]\nt = 15\neast = 7.5\n");
  const auto clean = fixes_ned(r.clean, r.options), faulty = fixes_ned(r.faulty, r.options);
  ASSERT_EQ(clean.size(), 20u);
  ASSERT_EQ(faulty.size(), clean.size());
  int jumped = 0;
  for (const auto& [t, p] : clean) {
    ASSERT_TRUE(faulty.count(t)) << t;
    const Vec3 d = faulty.at(t) - p;
    const Vec3 expected = t >= 5.0 && t < 9.0 ? Vec3(50.0, -20.0, 0.0)
                          : t >= 15.0         ? Vec3(0.0, 7.5, 0.0)
                                              : Vec3::Zero();
    EXPECT_LT((d - expected).norm(), 1e-6) << "t = " << t << ": " << d.transpose();
    jumped += expected.norm() > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(jumped, 4 + 6);  // 5, 6, 7, 8 s and 15 … 20 s
  // outside the jumps the rows are the same, to the bit
  const Rows c = all_columns(r.clean / rundir::kGnssFile);
  const Rows f = all_columns(r.faulty / rundir::kGnssFile);
  EXPECT_EQ(outside(outside(c, 5.0, 9.0), 15.0, 1e9), outside(outside(f, 5.0, 9.0), 15.0, 1e9));
}

TEST(Faults, GnssOutageWritesNoRowsInItsWindow) {
  const Runs r("[[faults.gnss_outage]]\nt = 5\nduration = 4\n");
  const Rows c = all_columns(r.clean / rundir::kGnssFile);
  const Rows f = all_columns(r.faulty / rundir::kGnssFile);
  ASSERT_EQ(c.size(), 20u);
  EXPECT_EQ(f.size(), 16u);            // 5, 6, 7 and 8 s missing
  EXPECT_EQ(f, outside(c, 5.0, 9.0));  // the others as without the outage
}

TEST(Faults, GnssSpikeOffsetsOneFix) {
  // the first fix at or after 10.5 s: the one at 11 s
  const Runs r("[[faults.gnss_spike]]\nt = 10.5\nnorth = 30\neast = 40\n");
  const auto clean = fixes_ned(r.clean, r.options), faulty = fixes_ned(r.faulty, r.options);
  ASSERT_EQ(faulty.size(), clean.size());
  EXPECT_LT((faulty.at(11.0) - clean.at(11.0) - Vec3(30.0, 40.0, 0.0)).norm(), 1e-6);
  const Rows c = all_columns(r.clean / rundir::kGnssFile);
  const Rows f = all_columns(r.faulty / rundir::kGnssFile);
  EXPECT_EQ(outside(c, 11.0, 11.5), outside(f, 11.0, 11.5));
  EXPECT_NE(c, f);
}

// gnss.csv carries the receiver's fix quality and HDOP. A degraded geometry reports its HDOP
// and scales the noise by HDOP / gnss_hdop: the same draws, so against the noise-free fixes the
// error is exactly that factor times the clean run's.
TEST(Faults, GnssDegradedReportsItsHdopAndScalesTheNoise) {
  const Runs r("[[faults.gnss_degraded]]\nt = 5\nduration = 4\nhdop = 4.5\n");
  SimOptions exact = r.options;
  exact.sensors.noise_free = true;
  const fs::path nf = test::temp_dir("noise_free");
  run_simulation(exact, nf);
  const auto clean = fixes_ned(r.clean, r.options), faulty = fixes_ned(r.faulty, r.options),
             truth = fixes_ned(nf, r.options);
  ASSERT_EQ(faulty.size(), 20u);
  const double k = 4.5 / r.options.sensors.gnss_hdop;  // 5
  for (const auto& [t, p] : faulty) {
    const Vec3 n_clean = clean.at(t) - truth.at(t), n_faulty = p - truth.at(t);
    const double expected = t >= 5.0 && t < 9.0 ? k : 1.0;
    EXPECT_LT((n_faulty - expected * n_clean).norm(), 1e-6) << "t = " << t;
  }
  const std::vector<std::string> q{"t", "fix_quality", "hdop"};
  for (const auto& row : test::read_csv(r.faulty / rundir::kGnssFile, q)) {
    EXPECT_EQ(row[1], 1.0) << row[0];
    EXPECT_EQ(row[2], row[0] >= 5.0 && row[0] < 9.0 ? 4.5 : 0.9) << row[0];
  }
  fs::remove_all(nf);
}

// No fix: rows of fix quality 0 and HDOP 99.9 repeating the last position, as a receiver does.
TEST(Faults, GnssNoFixRepeatsTheLastPositionWithQualityZero) {
  const Runs r("[[faults.gnss_no_fix]]\nt = 5\nduration = 4\n");
  const std::vector<std::string> q{"t", "lat", "lon", "alt", "fix_quality", "hdop"};
  const Rows c = test::read_csv(r.clean / rundir::kGnssFile, q);
  const Rows f = test::read_csv(r.faulty / rundir::kGnssFile, q);
  ASSERT_EQ(f.size(), 20u);
  for (size_t i = 0; i < f.size(); ++i) {
    const double t = f[i][0];
    if (t >= 5.0 && t < 9.0) {
      EXPECT_EQ(f[i][4], 0.0) << t;
      EXPECT_EQ(f[i][5], 99.9) << t;
      for (int j = 1; j <= 3; ++j)
        EXPECT_EQ(f[i][static_cast<size_t>(j)], c[3][static_cast<size_t>(j)]) << t;  // 4 s's
    } else {
      EXPECT_EQ(f[i], c[i]) << t;
    }
  }
}

TEST(Faults, ImuBiasStepIsTheDifferenceInItsWindow) {
  const Runs r(
      "[[faults.imu_bias_step]]\nimu = 2\nt = 5\nduration = 3\naxis = \"y\"\nvalue = 0.5\n");
  const Rows c = all_columns(r.clean / imu_file(2)), f = all_columns(r.faulty / imu_file(2));
  ASSERT_EQ(c.size(), 2000u);
  ASSERT_EQ(f.size(), c.size());
  int stepped = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const double t = c[i][0];
    const bool in = t >= 5.0 && t < 8.0;
    for (size_t k = 0; k < 7; ++k) {
      const double d = f[i][k] - c[i][k];
      if (k == 2 && in) {  // fy
        EXPECT_NEAR(d, 0.5, 1e-12) << "t = " << t;
      } else {
        EXPECT_EQ(d, 0.0) << "t = " << t << " column " << k;
      }
    }
    stepped += in ? 1 : 0;
  }
  EXPECT_EQ(stepped, 300);
  // the other IMUs are untouched
  for (int k : {1, 3, 4})
    EXPECT_EQ(test::slurp(r.clean / imu_file(k)), test::slurp(r.faulty / imu_file(k))) << k;
}

TEST(Faults, ImuScaleStepScalesTheAxisFromItsStart) {
  const Runs r("[[faults.imu_scale_step]]\nimu = 1\nt = 5\naxis = \"z\"\nvalue = 0.01\n");
  const Rows c = all_columns(r.clean / imu_file(1)), f = all_columns(r.faulty / imu_file(1));
  ASSERT_EQ(f.size(), c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    std::vector<double> expected = c[i];
    if (c[i][0] >= 5.0) expected[3] *= 1.01;  // fz, for ever
    EXPECT_EQ(f[i], expected) << "t = " << c[i][0];
  }
  EXPECT_GT(std::abs(c.back()[3]), 9.0);  // |fz| ≈ g (IMU 1 is mounted upside down): ≈ 0.1 m/s²
}

TEST(Faults, ImuStuckRepeatsItsReadingAtTheStart) {
  const Runs r("[[faults.imu_stuck]]\nimu = 3\nt = 5\nduration = 2\n");
  const Rows c = all_columns(r.clean / imu_file(3)), f = all_columns(r.faulty / imu_file(3));
  ASSERT_EQ(f.size(), c.size());
  const auto at5 = std::find_if(c.begin(), c.end(), [](const auto& row) { return row[0] == 5.0; });
  ASSERT_NE(at5, c.end());
  int stuck = 0, varying = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const double t = c[i][0];
    if (t >= 5.0 && t < 7.0) {
      // all six channels as at 5 s (the clean reading then), the time stamps go on
      EXPECT_EQ(f[i][0], t);
      for (size_t k = 1; k < 7; ++k)
        EXPECT_EQ(f[i][k], (*at5)[k]) << "t = " << t << " column " << k;
      varying += c[i] != *at5 && c[i][1] != (*at5)[1] ? 1 : 0;
      ++stuck;
    } else {
      EXPECT_EQ(f[i], c[i]) << "t = " << t;
    }
  }
  EXPECT_EQ(stuck, 200);
  EXPECT_GT(varying, 150);  // without the fault the readings move (noise)
}

TEST(Faults, ImuAxisDeadReadsZero) {
  const Runs r("[[faults.imu_axis_dead]]\nimu = 4\nt = 5\nduration = 1\naxis = \"x\"\n");
  const Rows c = all_columns(r.clean / imu_file(4)), f = all_columns(r.faulty / imu_file(4));
  ASSERT_EQ(f.size(), c.size());
  int dead = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    std::vector<double> expected = c[i];
    if (c[i][0] >= 5.0 && c[i][0] < 6.0) {
      expected[1] = 0.0;  // fx
      dead += c[i][1] != 0.0 ? 1 : 0;
    }
    EXPECT_EQ(f[i], expected) << "t = " << c[i][0];
  }
  EXPECT_EQ(dead, 100);
}

TEST(Faults, ImuSaturationClipsEachAxisAtTheRange) {
  const Runs r("[[faults.imu_saturation]]\nimu = 1\nt = 5\nrange = 9.5\n");
  const Rows c = all_columns(r.clean / imu_file(1)), f = all_columns(r.faulty / imu_file(1));
  ASSERT_EQ(f.size(), c.size());
  int clipped = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    std::vector<double> expected = c[i];
    if (c[i][0] >= 5.0) {
      for (size_t k = 1; k < 4; ++k) {
        clipped += std::abs(c[i][k]) > 9.5 ? 1 : 0;
        expected[k] = std::clamp(c[i][k], -9.5, 9.5);
      }
    }
    EXPECT_EQ(f[i], expected) << "t = " << c[i][0];
  }
  EXPECT_EQ(clipped, 1501);  // |fz| ≈ g on every row from 5 s (5.00 … 20.00); gyros not clipped
}

TEST(Faults, HeadingDropoutWritesNoRowsInItsWindow) {
  const Runs r("[[faults.heading_dropout]]\nt = 5\nduration = 2.5\n");
  const Rows c = all_columns(r.clean / rundir::kHeadingFile);
  const Rows f = all_columns(r.faulty / rundir::kHeadingFile);
  ASSERT_EQ(c.size(), 200u);
  EXPECT_EQ(f.size(), 175u);           // 5.0 … 7.4 s at 10 Hz missing
  EXPECT_EQ(f, outside(c, 5.0, 7.5));  // the others as without the dropout
}

TEST(Faults, PropulsionStaleRepeatsTheLastReading) {
  const Runs r("[[faults.propulsion_stale]]\nt = 5\nduration = 4\n");
  const Rows c = all_columns(r.clean / rundir::kPropulsionFile);
  const Rows f = all_columns(r.faulty / rundir::kPropulsionFile);
  ASSERT_EQ(c.size(), 20u);
  ASSERT_EQ(f.size(), c.size());
  ASSERT_EQ(c[0].size(), 11u);  // with the shaft torque and power of the independent truth
  const std::vector<double>& last = c[3];  // 4 s, the last reading before the window
  ASSERT_EQ(last[0], 4.0);
  for (size_t i = 0; i < c.size(); ++i) {
    const double t = c[i][0];
    if (t >= 5.0 && t < 9.0) {
      std::vector<double> expected = last;
      expected[0] = t;  // new time stamps, the same values (every column)
      EXPECT_EQ(f[i], expected) << "t = " << t;
      EXPECT_NE(c[i][1], last[1]) << "t = " << t;  // the rpm moves without the fault (noise)
    } else {
      EXPECT_EQ(f[i], c[i]) << "t = " << t;
    }
  }
}

TEST(Faults, TruthIsUntouchedRunsAreDeterministicAndFaultsAreNoted) {
  const std::string all =
      "[[faults.gnss_jump]]\nt = 5\nduration = 4\nnorth = 50\neast = -20\n"
      "[[faults.gnss_outage]]\nt = 12\nduration = 3\n"
      "[[faults.gnss_spike]]\nt = 10\nnorth = 30\n"
      "[[faults.gnss_degraded]]\nt = 16\nduration = 2\nhdop = 3\n"
      "[[faults.gnss_no_fix]]\nt = 18\nduration = 1\n"
      "[[faults.imu_bias_step]]\nimu = 2\nt = 4\naxis = \"x\"\nvalue = 0.5\n"
      "[[faults.imu_scale_step]]\nimu = 2\nt = 6\nduration = 2\naxis = \"z\"\nvalue = 0.01\n"
      "[[faults.imu_stuck]]\nimu = 3\nt = 5\nduration = 2\n"
      "[[faults.imu_axis_dead]]\nimu = 4\nt = 5\naxis = \"y\"\n"
      "[[faults.imu_saturation]]\nimu = 1\nrange = 9.5\n"
      "[[faults.heading_dropout]]\nt = 3\nduration = 1\n"
      "[[faults.propulsion_stale]]\nt = 8\nduration = 5\n";
  const Runs r(all);
  // the truth, the wind and the description files as without faults, byte for byte
  for (const char* file :
       {rundir::kTruthMotionFile, rundir::kTruthLoadsFile, rundir::kTruthVesselFile,
        rundir::kTruthShipFile, rundir::kImuMountingFile, rundir::kWindFile, rundir::kVesselFile}) {
    EXPECT_EQ(test::slurp(r.clean / file), test::slurp(r.faulty / file)) << file;
  }
  // every sensor file with a fault differs
  for (const std::string& file :
       {std::string(rundir::kGnssFile), std::string(rundir::kHeadingFile),
        std::string(rundir::kPropulsionFile), imu_file(1), imu_file(2), imu_file(3), imu_file(4)}) {
    EXPECT_NE(test::slurp(r.clean / file), test::slurp(r.faulty / file)) << file;
  }
  // the same scenario and seed again: the same files
  const fs::path again = test::temp_dir("again");
  SimOptions o = r.options;
  o.sensors.faults = parse_faults(all);
  run_simulation(o, again);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(r.faulty)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), r.faulty);
    EXPECT_EQ(test::slurp(e.path()), test::slurp(again / rel)) << rel;
    ++files;
  }
  EXPECT_EQ(files, 14);  // 4 IMUs, gnss, heading, wind, propulsion, vessel.toml, 5 truth files
  fs::remove_all(again);
  // each fault is noted, in the scenario's syntax, in the file it changes (a `#` line)
  const auto has = [&](const std::string& file, const std::string& note) {
    const std::string text = test::slurp(r.faulty / file);
    EXPECT_NE(text.find("\n# fault injected: " + note + "\n"), std::string::npos)
        << file << ":\n"
        << text.substr(0, 400);
  };
  has(rundir::kGnssFile, "[[faults.gnss_jump]] t = 5, duration = 4, north = 50, east = -20");
  has(rundir::kGnssFile, "[[faults.gnss_outage]] t = 12, duration = 3");
  has(rundir::kGnssFile, "[[faults.gnss_spike]] t = 10, north = 30, east = 0");
  has(rundir::kGnssFile, "[[faults.gnss_degraded]] t = 16, duration = 2, hdop = 3");
  has(rundir::kGnssFile, "[[faults.gnss_no_fix]] t = 18, duration = 1");
  has(imu_file(2), "[[faults.imu_bias_step]] imu = 2, t = 4, axis = \"x\", value = 0.5");
  has(imu_file(2),
      "[[faults.imu_scale_step]] imu = 2, t = 6, duration = 2, axis = \"z\", value = 0.01");
  has(imu_file(3), "[[faults.imu_stuck]] imu = 3, t = 5, duration = 2");
  has(imu_file(4), "[[faults.imu_axis_dead]] imu = 4, t = 5, axis = \"y\"");
  has(imu_file(1), "[[faults.imu_saturation]] imu = 1, t = 0, range = 9.5");
  has(rundir::kHeadingFile, "[[faults.heading_dropout]] t = 3, duration = 1");
  has(rundir::kPropulsionFile, "[[faults.propulsion_stale]] t = 8, duration = 5");
  EXPECT_EQ(test::slurp(r.faulty / imu_file(2)).find("imu_stuck"), std::string::npos);
  // the noted files stay readable: the comment lines are skipped
  EXPECT_EQ(test::read_csv(r.faulty / rundir::kGnssFile, {"t"}).size(), 17u);
}

TEST(Faults, ScenarioKeysAreReadAndChecked) {
  // every kind, with its defaults
  const SensorFaults f = parse_faults(
      "[[faults.gnss_jump]]\nt = 200\nduration = 10\nnorth = 50\n"
      "[[faults.gnss_outage]]\nt = 300\nduration = 60\n"
      "[[faults.gnss_spike]]\nt = 20\neast = -5\n"
      "[[faults.imu_bias_step]]\nimu = 2\nt = 400\naxis = \"x\"\nvalue = 0.5\n"
      "[[faults.imu_scale_step]]\nimu = 4\nt = 1\nduration = 2\naxis = \"z\"\nvalue = -0.01\n"
      "[[faults.imu_stuck]]\nimu = 3\nt = 7\nduration = 60\n"
      "[[faults.imu_axis_dead]]\nimu = 1\nt = 9\naxis = \"y\"\n"
      "[[faults.imu_saturation]]\nimu = 1\nrange = 20\n"
      "[[faults.imu_saturation]]\nimu = 2\nt = 3\nduration = 4\nrange = 30\n"
      "[[faults.heading_dropout]]\nt = 5\nduration = 6\n"
      "[[faults.propulsion_stale]]\nt = 8\nduration = 9\n");
  ASSERT_EQ(f.gnss_jump.size(), 1u);
  EXPECT_EQ(f.gnss_jump[0].when.t, 200.0);
  EXPECT_EQ(f.gnss_jump[0].when.duration, 10.0);
  EXPECT_EQ(f.gnss_jump[0].north, 50.0);
  EXPECT_EQ(f.gnss_jump[0].east, 0.0);
  ASSERT_EQ(f.gnss_outage.size(), 1u);
  EXPECT_EQ(f.gnss_outage[0].t, 300.0);
  EXPECT_EQ(f.gnss_outage[0].duration, 60.0);
  ASSERT_EQ(f.gnss_spike.size(), 1u);
  EXPECT_EQ(f.gnss_spike[0].east, -5.0);
  ASSERT_EQ(f.imu_bias_step.size(), 1u);
  EXPECT_EQ(f.imu_bias_step[0].imu, 1);  // 0-based
  EXPECT_EQ(f.imu_bias_step[0].axis, 0);
  EXPECT_EQ(f.imu_bias_step[0].value, 0.5);
  EXPECT_EQ(f.imu_bias_step[0].when.duration, kForever);
  ASSERT_EQ(f.imu_scale_step.size(), 1u);
  EXPECT_EQ(f.imu_scale_step[0].imu, 3);
  EXPECT_EQ(f.imu_scale_step[0].axis, 2);
  EXPECT_EQ(f.imu_scale_step[0].value, -0.01);
  ASSERT_EQ(f.imu_stuck.size(), 1u);
  EXPECT_EQ(f.imu_stuck[0].imu, 2);
  EXPECT_EQ(f.imu_stuck[0].when.duration, 60.0);
  ASSERT_EQ(f.imu_axis_dead.size(), 1u);
  EXPECT_EQ(f.imu_axis_dead[0].axis, 1);
  ASSERT_EQ(f.imu_saturation.size(), 2u);
  EXPECT_EQ(f.imu_saturation[0].when.t, 0.0);  // from the start, for ever
  EXPECT_EQ(f.imu_saturation[0].when.duration, kForever);
  EXPECT_EQ(f.imu_saturation[1].range, 30.0);
  EXPECT_EQ(f.imu_saturation[1].when.duration, 4.0);
  ASSERT_EQ(f.heading_dropout.size(), 1u);
  EXPECT_EQ(f.heading_dropout[0].duration, 6.0);
  ASSERT_EQ(f.propulsion_stale.size(), 1u);
  EXPECT_EQ(f.propulsion_stale[0].t, 8.0);
  // no faults by default
  const SensorFaults none = parse_faults("");
  EXPECT_TRUE(none.gnss_jump.empty() && none.imu_stuck.empty() && none.propulsion_stale.empty());

  // bad input: the file, the line and the dotted key named
  auto expect_named = [](const std::string& text, int line, const std::string& what) {
    const std::string m = test::scenario_error(text);
    EXPECT_NE(m.find("bad.toml:" + std::to_string(line)), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  };
  expect_named("[[faults.gnss_jump]]\nt = 5\nnort = 50\n", 3,
               "unknown key 'faults.gnss_jump[1].nort'");
  expect_named("[[faults.gnss_drift]]\nt = 5\n", 1, "unknown key 'faults.gnss_drift'");
  expect_named("[faults.gnss_outage]\nt = 5\nduration = 2\n", 1,
               "key 'faults.gnss_outage': expected an array of tables");
  expect_named("[[faults.imu_bias_step]]\nimu = 5\nt = 1\naxis = \"x\"\nvalue = 0.5\n", 2,
               "key 'faults.imu_bias_step[1].imu': IMU 5 of 4");
  expect_named("[[faults.imu_stuck]]\nimu = 0\nt = 1\nduration = 2\n", 2,
               "key 'faults.imu_stuck[1].imu'");
  expect_named("[[faults.imu_axis_dead]]\nimu = 1\nt = 1\naxis = \"w\"\n", 4,
               "key 'faults.imu_axis_dead[1].axis': unknown axis 'w'");
  expect_named("[[faults.imu_axis_dead]]\nimu = 1\nt = 1\naxis = \"x\"\nvalue = 1\n", 5,
               "unknown key 'faults.imu_axis_dead[1].value'");
  expect_named("[[faults.imu_bias_step]]\nimu = 1\nt = 1\naxis = \"x\"\n", 1,
               "missing required key 'faults.imu_bias_step[1].value'");
  expect_named("[[faults.imu_scale_step]]\nimu = 1\nt = 1\naxis = \"x\"\nvalue = 2\n", 5,
               "key 'faults.imu_scale_step[1].value'");
  expect_named("[[faults.gnss_outage]]\nt = 1\nduration = 0\n", 3,
               "key 'faults.gnss_outage[1].duration': must be > 0");
  expect_named("[[faults.imu_bias_step]]\nimu = 1\nt = 1\nduration = -2\naxis = \"x\"\n", 4,
               "key 'faults.imu_bias_step[1].duration'");
  expect_named("[[faults.heading_dropout]]\nt = 1\n", 1,
               "missing required key 'faults.heading_dropout[1].duration'");
  expect_named("[[faults.propulsion_stale]]\nduration = 1\n", 1,
               "missing required key 'faults.propulsion_stale[1].t'");
  expect_named("[[faults.imu_saturation]]\nimu = 1\nrange = 0\n", 3,
               "key 'faults.imu_saturation[1].range': must be > 0");
  expect_named("[[faults.gnss_spike]]\nt = 1\nduration = 2\n", 3,
               "unknown key 'faults.gnss_spike[1].duration'");
  expect_named("[[faults.gnss_jump]]\nt = 1\nnorth = \"50\"\n", 3,
               "key 'faults.gnss_jump[1].north': expected a number");
  // the second of two is named as such
  expect_named(
      "[[faults.gnss_outage]]\nt = 1\nduration = 2\n[[faults.gnss_outage]]\nt = 5\nduration = "
      "-1\n",
      6, "key 'faults.gnss_outage[2].duration'");
  // options built in code are checked too
  SimOptions o = base_options();
  o.sensors.faults.imu_stuck.push_back({4, FaultWindow{1.0, 2.0}, 0.0});
  EXPECT_THROW(World{o}, InputError);
}

}  // namespace
}  // namespace iceload::sim
