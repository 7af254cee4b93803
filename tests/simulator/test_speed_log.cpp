// The speed log: its reading against the truth's body velocity at the transducer, with and
// without a current; its noise and its scale error; the scenario keys; what the estimator is told.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "iceload/estimator/vessel.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/simulator/hull.hpp"
#include "iceload/simulator/run.hpp"
#include "sim_support.hpp"
#include "support/chi2.hpp"

namespace iceload::sim {
namespace {

// Open water at 6 m/s turning through 40°, a 10 Hz speed log.
SimOptions turning_with_log(double duration) {
  SimOptions o = test::calm_options(6.0);
  o.run.duration = duration;
  o.autopilot.heading = {{0.0, 0.0}, {5.0, 40.0 * kDegToRad}};
  o.sensors.speed_log = true;
  o.sensors.speed_log_rate = 10.0;
  return o;
}

struct LogRow {
  Vec3 v_b, omega_b, euler;  // the truth at the log's time
  double along, across;      // the reading
};

// The speed log's rows with the truth rows of the same time.
std::vector<LogRow> log_with_truth(const std::filesystem::path& dir) {
  std::map<double, std::vector<double>> truth;
  for (const auto& r : test::read_csv(dir / rundir::kTruthMotionFile,
                                      {"t", "u", "v", "w", "p", "q", "r", "roll", "pitch", "yaw"}))
    truth[r[0]] = r;
  std::vector<LogRow> rows;
  for (const auto& r : test::read_csv(dir / rundir::kSpeedLogFile, rundir::speed_log_columns())) {
    const auto it = truth.find(r[0]);
    EXPECT_NE(it, truth.end()) << "no truth row at t = " << r[0];
    if (it == truth.end()) continue;
    const std::vector<double>& T = it->second;
    rows.push_back(
        {Vec3(T[1], T[2], T[3]), Vec3(T[4], T[5], T[6]), Vec3(T[7], T[8], T[9]), r[1], r[2]});
  }
  return rows;
}

// The velocity of the transducer over ground, body axes: v_b + ω_b × r_log.
Vec3 at_log(const LogRow& r, const Vec3& lever_b) {
  return r.v_b + r.omega_b.cross(lever_b);
}

TEST(SpeedLog, NoiseFreeInStillWaterIsTheBodyVelocityAtTheTransducer) {
  SimOptions o = turning_with_log(40.0);
  o.sensors.noise_free = true;
  const auto dir = test::temp_dir("run");
  run_simulation(o, dir);
  const std::vector<LogRow> rows = log_with_truth(dir);
  ASSERT_EQ(rows.size(), 400u);  // 10 Hz for 40 s
  const Vec3& l = o.sensors.speed_log_lever_arm_b;
  double lever_term = 0.0;
  for (const LogRow& r : rows) {
    const Vec3 v = at_log(r, l);
    // Both sides are the same double arithmetic on the state the truth row holds to the bit.
    EXPECT_NEAR(r.along, v.x(), 1e-12);
    EXPECT_NEAR(r.across, v.y(), 1e-12);
    lever_term = std::max(lever_term, std::abs(r.omega_b.cross(l).y()));
  }
  // The turn makes ω × r_log matter (r x of the 20 m arm), so the check is not the CO's velocity.
  EXPECT_GT(lever_term, 0.1);
  std::filesystem::remove_all(dir);
}

TEST(SpeedLog, InACurrentTheDifferenceIsTheCurrentInBodyAxes) {
  // 0.5 m/s setting east, its direction meandering ±30° over 40 s: the log reads the water
  // velocity, v_b + ω × r − R_nbᵀ c_n, with c_n at the sample's own time (a substep off would
  // be ≈ 4e-4 m/s off).
  SimOptions o = turning_with_log(40.0);
  o.sensors.noise_free = true;
  CurrentParams& c = o.truth.current;
  c.speed = 0.5;
  c.direction_to = 90.0 * kDegToRad;
  c.meander_amplitude = 30.0 * kDegToRad;
  c.meander_period = 40.0;
  const auto dir = test::temp_dir("run");
  run_simulation(o, dir);
  const auto times = test::read_csv(dir / rundir::kSpeedLogFile, {"t"});
  const std::vector<LogRow> rows = log_with_truth(dir);
  ASSERT_EQ(rows.size(), times.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const LogRow& r = rows[i];
    const double t = times[i][0];
    const double to =
        c.direction_to + c.meander_amplitude * std::sin(2.0 * kPi * t / c.meander_period);
    const Vec3 c_n = c.speed * Vec3(std::cos(to), std::sin(to), 0.0);
    const Vec3 c_b = R_nb_from_euler(r.euler).transpose() * c_n;
    const Vec3 v = at_log(r, o.sensors.speed_log_lever_arm_b);
    // Round-off of the Euler angles against the integrator's quaternion: 1e-9 m/s.
    EXPECT_NEAR(r.along - v.x(), -c_b.x(), 1e-9) << t;
    EXPECT_NEAR(r.across - v.y(), -c_b.y(), 1e-9) << t;
  }
  std::filesystem::remove_all(dir);
}

// The scale factor s of (1 + s) v + w, least squares over both axes, and the residuals' scatter.
struct ScaleFit {
  double s = 0.0, sigma = 0.0, se = 0.0;  // se: standard error of s for a given σ (× σ)
  size_t n = 0;
};
ScaleFit fit_scale(const std::vector<LogRow>& rows, const Vec3& lever_b) {
  double vy = 0.0, vv = 0.0;
  for (const LogRow& r : rows) {
    const Vec3 v = at_log(r, lever_b);
    vy += v.x() * (r.along - v.x()) + v.y() * (r.across - v.y());
    vv += v.x() * v.x() + v.y() * v.y();
  }
  ScaleFit f;
  f.s = vy / vv;
  double ee = 0.0;
  for (const LogRow& r : rows) {
    const Vec3 v = at_log(r, lever_b);
    const double ex = r.along - (1.0 + f.s) * v.x(), ey = r.across - (1.0 + f.s) * v.y();
    ee += ex * ex + ey * ey;
  }
  f.n = 2 * rows.size();
  f.sigma = std::sqrt(ee / static_cast<double>(f.n - 1));  // one parameter fitted
  f.se = 1.0 / std::sqrt(vv);
  return f;
}

TEST(SpeedLog, NoiseHasItsSigmaAndTheScaleErrorIsDrawnOnce) {
  // Without white noise the reading is (1 + s) v with one s: a constant ratio, s ≠ 0.
  SimOptions o = turning_with_log(60.0);
  o.sensors.speed_log_sigma = 0.0;
  const auto dir = test::temp_dir("scale");
  run_simulation(o, dir);
  const Vec3& l = o.sensors.speed_log_lever_arm_b;
  const std::vector<LogRow> scaled = log_with_truth(dir);
  ASSERT_EQ(scaled.size(), 600u);
  const double ratio = scaled.front().along / at_log(scaled.front(), l).x();
  for (const LogRow& r : scaled) {
    const Vec3 v = at_log(r, l);
    EXPECT_NEAR(r.along, ratio * v.x(), 1e-12);
    EXPECT_NEAR(r.across, ratio * v.y(), 1e-12);
  }
  const double s = ratio - 1.0;
  EXPECT_GT(std::abs(s), 1e-5);  // drawn (seed 1: s = 5.6e-4, a 0.11σ draw)
  EXPECT_LT(std::abs(s), 4.0 * o.sensors.speed_log_scale_sigma);

  // With the noise, the same seed draws the same s first (its own stream), then the noise.
  o.sensors.speed_log_sigma = 0.02;
  const auto noisy_dir = test::temp_dir("noisy");
  run_simulation(o, noisy_dir);
  const ScaleFit f = fit_scale(log_with_truth(noisy_dir), l);
  ASSERT_EQ(f.n, 1200u);
  const double sigma = o.sensors.speed_log_sigma;
  EXPECT_NEAR(f.s, s, 4.0 * sigma * f.se);  // within 4 standard errors (σ / √Σv² ≈ 1e-4)
  // (n − 1) σ̂²/σ² ~ χ²(n − 1): the two-sided 99.9 % band (z = 3.29) of the scatter, ±6.7 % here.
  const double k = static_cast<double>(f.n - 1), z = 3.2905;
  EXPECT_GT(f.sigma, sigma * std::sqrt(iceload::test::chi2_quantile(k, -z) / k));
  EXPECT_LT(f.sigma, sigma * std::sqrt(iceload::test::chi2_quantile(k, z) / k));
  std::printf("speed log: s = %.5f (fit %.5f), sigma %.4f m/s (asked %.4f)\n", s, f.s, f.sigma,
              sigma);
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(noisy_dir);
}

TEST(SpeedLog, OtherStreamsAndTheSurveyOfTheOtherLeverArmsAreUnchanged) {
  // The log has its own stream (9), and its survey draws come after the IMUs' and the antenna's:
  // every other file is the same with and without it, vessel.toml but for its [speed_log].
  SimOptions off = turning_with_log(10.0);
  off.sensors.speed_log = false;
  SimOptions on = turning_with_log(10.0);
  const auto a = test::temp_dir("off"), b = test::temp_dir("on");
  run_simulation(off, a);
  run_simulation(on, b);
  EXPECT_FALSE(std::filesystem::exists(a / rundir::kSpeedLogFile));
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const auto rel = std::filesystem::relative(e.path(), a);
    if (rel == rundir::kVesselFile || rel == rundir::kTruthVesselFile) continue;
    EXPECT_EQ(test::slurp(e.path()), test::slurp(b / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 10);
  for (const char* vessel : {rundir::kVesselFile, rundir::kTruthVesselFile}) {
    EXPECT_TRUE(parse_vessel_toml(b / vessel).speed_log.present) << vessel;
    std::string with = test::slurp(b / vessel);
    const size_t from = with.find("\n[speed_log]\n"), to = with.find("\n[[imu]]", from);
    ASSERT_NE(from, std::string::npos) << vessel;
    EXPECT_EQ(with.erase(from, to - from), test::slurp(a / vessel)) << vessel;
  }
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST(SpeedLog, TheEstimatorIsToldTheSurveyedLeverArm) {
  SimOptions o = turning_with_log(10.0);
  const Vec3& truth = o.sensors.speed_log_lever_arm_b;
  const VesselParams told = told_vessel(o);
  ASSERT_TRUE(told.speed_log.present);
  EXPECT_EQ(told.speed_log.file, std::filesystem::path(rundir::kSpeedLogFile));
  const Vec3 error = told.speed_log.lever_arm_b - truth;
  EXPECT_GT(error.norm(), 0.0);  // surveyed: the true arm plus an error
  EXPECT_LT(error.cwiseAbs().maxCoeff(), 4.0 * o.truth.survey_sigma);  // of survey_sigma per axis
  EXPECT_EQ(true_vessel(o).speed_log.lever_arm_b, truth);  // truth/vessel.toml: as mounted
  o.truth.model = TruthModel::estimator;
  EXPECT_EQ(told_vessel(o).speed_log.lever_arm_b, truth);  // the shared truth: no survey
  o.sensors.speed_log = false;
  o.vessel.speed_log = {true, "old.csv", Vec3(1, 2, 3)};  // a ship file's table does not count
  EXPECT_FALSE(told_vessel(o).speed_log.present);
}

TEST(SpeedLog, DefaultTransducerSitsOnTheFlatBottom) {
  // r_log = (20, 0, 8.5) m: on the centreline at the keel (z = the 8.5 m draught below CO on the
  // waterplane), 20 m forward of CO, aft of where the stem's forefoot starts rising.
  const Vec3 l = SensorParams{}.speed_log_lever_arm_b;
  const HullMesh mesh = make_hull_mesh(oden_vessel(), HullParams{});
  std::map<double, double> keel;  // station x → the deepest point near the centreline
  for (const Vec3& p : mesh.vertices) {
    if (p.x() >= l.x() - 5.0 && p.x() <= l.x() + 5.0 && std::abs(p.y()) < 1.0)
      keel[p.x()] = std::max(keel[p.x()], p.z());
  }
  ASSERT_GE(keel.size(), 3u);  // stations aft of, about and forward of the transducer
  for (const auto& [x, z] : keel)
    EXPECT_NEAR(z, l.z(), 1e-6) << "station x = " << x;
  EXPECT_EQ(l.z(), oden_vessel().ship.draught);
}

TEST(SpeedLog, ScenarioKeysAreReadAndChecked) {
  const SimOptions o = parse_scenario_string(
      "[sensors]\nspeed_log = true\nspeed_log_rate = 2\nspeed_log_sigma = 0.05\n"
      "speed_log_scale_sigma = 0.01\nspeed_log_lever_arm = [15, -1, 8]\n",
      "log.toml");
  EXPECT_TRUE(o.sensors.speed_log);
  EXPECT_EQ(o.sensors.speed_log_rate, 2.0);
  EXPECT_EQ(o.sensors.speed_log_sigma, 0.05);
  EXPECT_EQ(o.sensors.speed_log_scale_sigma, 0.01);
  EXPECT_EQ(o.sensors.speed_log_lever_arm_b, Vec3(15, -1, 8));
  EXPECT_FALSE(parse_scenario_string("", "empty.toml").sensors.speed_log);  // off by default
  auto expect_named = [](const std::string& text, int line, const std::string& key) {
    const std::string m = test::scenario_error(text);
    EXPECT_NE(m.find("bad.toml:" + std::to_string(line)), std::string::npos) << m;
    EXPECT_NE(m.find(key), std::string::npos) << m;
  };
  expect_named("[sensors]\nspeed_log = true\nspeed_log_sigma = -0.1\n", 3,
               "sensors.speed_log_sigma");
  expect_named("[sensors]\nspeed_log_scale_sigma = 0.5\n", 2, "sensors.speed_log_scale_sigma");
  expect_named("[sensors]\nspeed_log = 1\n", 2, "sensors.speed_log");
  expect_named("[sensors]\nspeed_log = true\nspeed_log_rate = 30\n", 3, "sensors.speed_log_rate");
  expect_named("[sensors]\nspeed_log_lever_arm = [20, 0, -2]\n", 2, "sensors.speed_log_lever_arm");
  expect_named("[sensors]\nspeed_log_bias = 0.1\n", 2, "sensors.speed_log_bias");
}

}  // namespace
}  // namespace iceload::sim
