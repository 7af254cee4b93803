// Numerical health (health.hpp): a failed factorisation is counted, the step is skipped (state
// and covariance those before it, the last good ones), the estimate row is flagged and the run
// reports one line per kind with the count. Forced here by covariances and measurement noises
// of zero (S = H P Hᵀ + R singular) and by an indefinite covariance.
#include <gtest/gtest.h>

#include "iceload/estimator/aided_ins.hpp"
#include "iceload/estimator/csv.hpp"
#include "iceload/estimator/health.hpp"
#include "iceload/estimator/load_filter.hpp"
#include "iceload/estimator/run_log.hpp"
#include "iceload/estimator/ukf.hpp"
#include "support/cli.hpp"
#include "support/synthetic_run.hpp"

namespace iceload {
namespace {

namespace fs = std::filesystem;
using Vec2d = Eigen::Vector2d;

TEST(Health, UkfUpdateWithSingularInnovationIsSkipped) {
  Ukf<2> ukf;
  ukf.reset(Vec2d(1.0, 2.0), Eigen::Matrix2d::Identity());
  ukf.predict_linear(Eigen::Matrix2d::Identity(), 0.01 * Eigen::Matrix2d::Identity());
  const Vec2d x_good = ukf.x();
  const Eigen::Matrix2d P_good = ukf.P();
  // H = 0 and R = 0: S = 0 cannot be factorised.
  const double nis =
      ukf.update_linear<1>(Eigen::Matrix<double, 1, 2>::Zero(), Eigen::Matrix<double, 1, 1>(3.0),
                           Eigen::Matrix<double, 1, 1>::Zero());
  EXPECT_TRUE(std::isnan(nis));
  EXPECT_EQ(ukf.factorisation_failures(), 1);
  EXPECT_EQ(ukf.x(), x_good);
  EXPECT_EQ(ukf.P(), P_good);  // the last good covariance, bit for bit
  // The same through the unscented update.
  const double nis_ut =
      ukf.update<1>([](const Vec2d&) { return Eigen::Matrix<double, 1, 1>(0.0); },
                    Eigen::Matrix<double, 1, 1>(1.0), Eigen::Matrix<double, 1, 1>::Zero(),
                    [](const Eigen::Matrix<double, 1, 1>& a, const Eigen::Matrix<double, 1, 1>& b) {
                      return Eigen::Matrix<double, 1, 1>(a - b);
                    });
  EXPECT_TRUE(std::isnan(nis_ut));
  EXPECT_EQ(ukf.factorisation_failures(), 2);
  EXPECT_EQ(ukf.P(), P_good);
  // A healthy update goes through afterwards.
  EXPECT_TRUE(std::isfinite(ukf.update_linear<1>(Eigen::Matrix<double, 1, 2>(1.0, 0.0),
                                                 Eigen::Matrix<double, 1, 1>(0.5),
                                                 Eigen::Matrix<double, 1, 1>(0.1))));
  EXPECT_EQ(ukf.factorisation_failures(), 2);
}

TEST(Health, UkfPredictWithIndefiniteCovarianceIsSkipped) {
  Ukf<2> ukf;
  Eigen::Matrix2d P;
  P << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and −1
  ukf.reset(Vec2d(1.0, -1.0), P);
  ukf.predict([](const Vec2d& x) { return Vec2d(2.0 * x); }, Eigen::Matrix2d::Identity());
  EXPECT_EQ(ukf.factorisation_failures(), 1);
  EXPECT_EQ(ukf.x(), Vec2d(1.0, -1.0));
  EXPECT_EQ(ukf.P(), P);
  // A NaN in the covariance is a failure too (Eigen's LLT alone would let it through).
  P << 1.0, 0.0, 0.0, std::nan("");
  ukf.reset(Vec2d::Zero(), P);
  ukf.predict([](const Vec2d& x) { return x; }, Eigen::Matrix2d::Identity());
  EXPECT_EQ(ukf.factorisation_failures(), 2);
}

TEST(Health, InsUpdateWithSingularInnovationIsSkipped) {
  AidedInsOptions o;
  o.init_sigma_position = o.init_sigma_roll_pitch = o.init_sigma_heading = 0.0;
  o.sigma_gnss_horizontal = o.sigma_gnss_vertical = o.sigma_heading = 0.0;
  AidedIns ins(o, 9.81);
  ins.initialize(0.0, Mat3::Identity(), Vec3(6.0, 0.0, 0.0), Vec3::Zero());
  const AidedIns::Cov P_good = ins.P();
  // Antenna position with no uncertainty and no noise: S = 0.
  const double nis = ins.update_gnss(Vec3(1.0, 0.0, 0.0), Vec3(-10.0, 0.0, -20.0));
  EXPECT_TRUE(std::isnan(nis));
  EXPECT_EQ(ins.factorisation_failures(), 1);
  EXPECT_EQ(ins.P(), P_good);
  EXPECT_TRUE(ins.P().allFinite());
  EXPECT_EQ(ins.p_n(), Vec3::Zero());  // no correction injected
  EXPECT_EQ(ins.v_n(), Vec3(6.0, 0.0, 0.0));
  EXPECT_TRUE(std::isnan(ins.update_heading(0.1)));
  EXPECT_EQ(ins.factorisation_failures(), 2);
}

TEST(Health, LoadFilterWithZeroNoiseSkipsTheUpdateAndTheSmootherFallsBack) {
  LoadFilter f(2.0, {true, true, false, false, false, true});
  f.keep_history(true);
  Vec6 r = Vec6::Constant(1e5);
  f.update(0.0, r, Vec6::Zero());         // starts with P = 0
  f.update(0.01, r * 2.0, Vec6::Zero());  // q = 0 too: S = 0 for each of the three DoFs
  EXPECT_EQ(f.factorisation_failures(), 3);
  EXPECT_EQ(f.load()(0), 1e5);  // the prediction stands (τ̇ = 0), no update
  EXPECT_EQ(f.sigma()(0), 0.0);
  const ReversedSpool<LoadFilter::Smoothed> s = f.smooth();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_TRUE(s[0].fallback);
  EXPECT_EQ(s[0].load(0), 1e5);  // gain zero: the filtered value
  EXPECT_TRUE(std::isfinite(s[0].sigma(0)));
}

TEST(Health, HealthLogSaysOneLinePerKind) {
  HealthLog log;
  log.record("INS update", 10.0);
  log.record("INS update", 12.5, 3);
  log.record("load filter update", 11.0);
  ASSERT_EQ(log.entries().size(), 2u);
  EXPECT_EQ(log.total(), 5);
  const std::vector<std::string> lines = log.summary();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("INS update: factorisation failed 4 times (t = 10.00 s to 12.50 s)", 0),
            0u)
      << lines[0];
  EXPECT_EQ(lines[1].rfind("load filter update: factorisation failed 1 time (t = 11.00 s", 0), 0u)
      << lines[1];
}

// A minute of a synthetic run through a pipeline; the events and the flags column.
struct Outcome {
  std::vector<std::string> events;
  long rows = 0, flagged = 0, smoother_flagged = 0;
  bool finite = true;
};

Outcome estimate(const fs::path& dir, const EstimateRequest& base) {
  Outcome o;
  EstimateRequest request = base;
  request.on_event = [&](double t, const std::string& m) {
    char tbuf[32];
    std::snprintf(tbuf, sizeof tbuf, "%.2f ", t);
    o.events.push_back(tbuf + m);
  };
  const VesselParams vessel = parse_vessel_toml(dir / "vessel.toml");
  estimate_run_directory(dir, vessel, request, dir / "estimate.csv");
  EXPECT_EQ(csv_header(dir / "estimate.csv").back(), "quality");  // always the last column
  CsvOptions csv;
  csv.allow_nan = true;  // the NIS columns before the first update
  CsvReader r(dir / "estimate.csv", {"t", "ice_X", "quality"}, csv);
  while (r.next()) {
    ++o.rows;
    const auto flags = static_cast<std::uint32_t>(r.value(2));
    if (flags & kQualityNumerical) ++o.flagged;
    if (flags & kQualitySmootherFallback) ++o.smoother_flagged;
    o.finite = o.finite && std::isfinite(r.value(1));
  }
  return o;
}

class HealthRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::fresh_dir("run");
    test::SyntheticOptions so;
    so.duration = 60.0;
    so.sigma_accel = 0.006;
    so.sigma_gyro = 1.2e-3;
    so.sigma_gnss = 0.5;
    so.sigma_heading = 0.1 * kDegToRad;
    traj_ = std::make_unique<test::AnalyticTrajectory>(test::TrajectoryParams{});
    run_ = std::make_unique<test::SyntheticRun>(*traj_, oden_vessel(), so);
    run_->write_run_dir(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  bool has(const Outcome& o, const std::string& needle) const {
    return std::any_of(o.events.begin(), o.events.end(),
                       [&](const std::string& e) { return e.find(needle) != std::string::npos; });
  }
  fs::path dir_;
  std::unique_ptr<test::AnalyticTrajectory> traj_;
  std::unique_ptr<test::SyntheticRun> run_;
};

TEST_F(HealthRun, HealthyRunsHaveNoFlags) {
  for (PipelineKind kind : {PipelineKind::paper, PipelineKind::aided}) {
    EstimateRequest request;
    request.pipeline = kind;
    const Outcome o = estimate(dir_, request);
    EXPECT_GT(o.rows, 5000) << to_string(kind);
    EXPECT_EQ(o.flagged, 0) << to_string(kind);
    EXPECT_TRUE(o.events.empty()) << o.events.front();
  }
}

TEST_F(HealthRun, AidedWithoutUncertaintyFlagsRowsAndSaysSoOnce) {
  // No process noise, no initial uncertainty, no GNSS or heading noise: P stays 0, so every
  // S = H P Hᵀ + R is 0 and every aiding update fails; the INS coasts on its nominal state.
  EstimateRequest request;
  request.pipeline = PipelineKind::aided;
  AidedInsOptions& n = request.options.aided.ins;
  n.accel_noise = n.gyro_noise = n.accel_bias_walk = n.gyro_bias_walk = 0.0;
  n.init_sigma_roll_pitch = n.init_sigma_heading = n.init_sigma_velocity = 0.0;
  n.init_sigma_position = n.init_sigma_accel_bias = n.init_sigma_gyro_bias = 0.0;
  n.sigma_gnss_horizontal = n.sigma_gnss_vertical = n.sigma_heading = 0.0;
  request.smooth = true;
  const Outcome o = estimate(dir_, request);
  for (const std::string& e : o.events)
    std::printf("event: %s\n", e.c_str());
  EXPECT_TRUE(o.finite);
  // GNSS at 1 Hz and heading at 10 Hz, each failing at the next IMU epoch: 11 rows a second.
  EXPECT_GT(o.flagged, 500);
  EXPECT_LT(o.flagged, o.rows);
  EXPECT_GT(o.smoother_flagged, 0);  // P⁻ = 0 at every node: the RTS gain falls back to zero
  ASSERT_EQ(std::count_if(o.events.begin(), o.events.end(),
                          [](const std::string& e) {
                            return e.find("INS update (GNSS or heading): factorisation failed") !=
                                   std::string::npos;
                          }),
            1);
  EXPECT_TRUE(has(o, "INS smoother: factorisation failed"));
  EXPECT_TRUE(has(o, "keeps its last good covariance"));
}

TEST_F(HealthRun, PaperWithoutUncertaintyFlagsEveryRow) {
  // An attitude UKF started with P = 0 and no process noise: its sigma points cannot be formed,
  // every step is skipped and every row flagged; the estimate stays finite.
  EstimateRequest request;
  request.pipeline = PipelineKind::paper;
  AttitudeFilterOptions& a = request.options.attitude;
  a.init_sigma_roll_pitch = a.init_sigma_heading = a.init_sigma_omega = a.init_sigma_alpha = 0.0;
  a.init_sigma_gyro_bias = a.init_sigma_alpha_bias = 0.0;
  a.q_euler = a.q_omega = a.q_alpha = a.q_gyro_bias = a.q_alpha_bias = 0.0;
  const Outcome o = estimate(dir_, request);
  EXPECT_TRUE(o.finite);
  EXPECT_EQ(o.flagged, o.rows);
  // One line for the failures; the frozen attitude also makes the GNSS fixes fail their gate
  // (told, with the restarts), and the quality summary counts both.
  EXPECT_EQ(std::count_if(o.events.begin(), o.events.end(),
                          [](const std::string& e) {
                            return e.find("attitude UKF: factorisation failed") !=
                                   std::string::npos;
                          }),
            1);
  EXPECT_TRUE(has(o, "quality: numerical fault (a factorisation failed): "));
}

}  // namespace
}  // namespace iceload
