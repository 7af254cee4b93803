// The design tool's prediction against the pipelines themselves: a Monte-Carlo check on a
// synthetic straight transit (the operating point the prediction linearises about), where the
// sensor-driven error is the noisy run's estimate minus the noise-free run's.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "iceload/design/prediction.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/lowpass.hpp"
#include "iceload/estimator/run_log.hpp"
#include "iceload/rundir/table.hpp"
#include "support/synthetic_run.hpp"

namespace iceload {
namespace {

namespace fs = std::filesystem;

// White noise only, as the synthetic run draws it (per sample at 100 Hz: 6 mm/s², 1.2 mrad/s;
// GNSS 0.5 m on every axis; gyrocompass 0.1°).
design::SensorNoise white_sensors() {
  design::SensorNoise s;
  s.grade = "white";
  s.accel.noise_density = 6.0e-3 / std::sqrt(100.0);
  s.gyro.noise_density = 1.2e-3 / std::sqrt(100.0);
  s.gnss_sigma_horizontal = s.gnss_sigma_vertical = 0.5;
  s.heading_sigma = 0.1 * kDegToRad;
  return s;
}

std::vector<Vec3> lever_arms(const VesselParams& v) {
  std::vector<Vec3> l;
  for (const ImuMount& m : v.imus)
    l.push_back(m.lever_arm_b);
  return l;
}

TEST(DesignPrediction, ConditionNumbersOfTheTableOneLayout) {
  const VesselParams v = oden_vessel();
  const design::DesignModel model(v, white_sensors());
  const design::LayoutPrediction p = model.predict(lever_arms(v));
  // docs/accuracy.md: G(l_c) of the Table 1 layout has condition number 83.
  EXPECT_NEAR(p.condition_G, 83.0, 1.0);
  EXPECT_GT(p.condition_wls, 1.0);
  EXPECT_TRUE(p.paper.available);
  EXPECT_TRUE(p.aided.available);
  // Three IMUs: no paper pipeline, the aided one still.
  const std::vector<Vec3> all = lever_arms(v);
  const std::vector<Vec3> three(all.begin(), all.begin() + 3);
  const design::LayoutPrediction p3 = model.predict(three);
  EXPECT_FALSE(p3.paper.available);
  EXPECT_TRUE(p3.aided.available) << p3.condition_wls << " " << p3.aided.why_not;
}

TEST(DesignPrediction, BudgetSumsToTheVariance) {
  const VesselParams v = oden_vessel();
  const design::DesignModel model(v, white_sensors());
  const design::LayoutPrediction p = model.predict(lever_arms(v));
  for (const design::PipelinePrediction* q : {&p.paper, &p.aided, &p.aided_smoothed})
    for (int d = 0; d < 4; ++d) {
      if (!q->estimated[d]) continue;
      for (size_t b = 0; b < 3; ++b) {
        double sum = 0.0;
        for (double x : q->budget[d][b]) {
          EXPECT_GE(x, 0.0);
          sum += x;
        }
        EXPECT_NEAR(std::sqrt(sum), q->sigma[d][b], 1e-9 * q->sigma[d][b]);
        EXPECT_GT(q->sigma[d][b], 0.0);
      }
    }
}

// Runs the synthetic straight transit through `pipeline`, noisy or not; returns estimate.csv.
fs::path estimate(const test::SyntheticRun& run, const fs::path& dir, PipelineKind kind,
                  bool smooth) {
  run.write_run_dir(dir);
  EstimateRequest req;
  req.pipeline = kind;
  req.smooth = smooth;
  const fs::path out = dir / (std::string(kind == PipelineKind::paper ? "paper" : "aided") +
                              (smooth ? "_smoothed" : "") + ".csv");
  estimate_run_directory(dir, run.vessel(), req, out);
  return out;
}

TEST(DesignPrediction, AgreesWithTheAidedPipelineOnAStraightTransit) {
  const VesselParams v = oden_vessel();
  test::TrajectoryParams tp;
  tp.turn_rate = 0.0;
  tp.heading0 = 0.0;
  tp.roll_amp = tp.pitch_amp = tp.heave_amp = 0.0;
  const test::AnalyticTrajectory traj(tp);
  const double duration = 1500.0, skip = 300.0;
  test::SyntheticOptions clean;
  clean.duration = duration;
  clean.propulsion.rpm = {135.0, 135.0};
  test::SyntheticOptions noisy = clean;
  noisy.sigma_accel = 6.0e-3;
  noisy.sigma_gyro = 1.2e-3;
  noisy.sigma_gnss = 0.5;
  noisy.sigma_heading = 0.1 * kDegToRad;
  noisy.seed = 7;
  const fs::path base = fs::temp_directory_path() / "iceload_design_mc";
  fs::remove_all(base);
  const test::SyntheticRun run_clean(traj, v, clean), run_noisy(traj, v, noisy);

  design::OperatingPoint op;
  op.window = duration - skip;
  const design::DesignModel model(v, white_sensors(), PipelineOptions{}, op);
  const design::LayoutPrediction p = model.predict(lever_arms(v));

  struct Case {
    PipelineKind kind;
    bool smooth;
    const design::PipelinePrediction* predicted;
  };
  for (const Case& c : {Case{PipelineKind::aided, false, &p.aided},
                        Case{PipelineKind::aided, true, &p.aided_smoothed},
                        Case{PipelineKind::paper, false, &p.paper}}) {
    const fs::path a = estimate(run_clean, base / "clean", c.kind, c.smooth);
    const fs::path b = estimate(run_noisy, base / "noisy", c.kind, c.smooth);
    for (int d : {0, 1, 3}) {
      const std::string col = std::string("ice_") + design::kDofNames[d];
      const rundir::Table ta = rundir::read_table(a, {col}), tb = rundir::read_table(b, {col});
      ASSERT_EQ(ta.rows(), tb.rows());
      const auto& t = ta.at("t");
      std::vector<double> e(ta.rows());
      for (size_t i = 0; i < e.size(); ++i)
        e[i] = tb.at(col)[i] - ta.at(col)[i];
      for (size_t band = 0; band < 3; ++band) {
        const std::vector<double> lp = lowpass_zero_phase(e, design::kBands[band], 100.0);
        double sum = 0.0, sum2 = 0.0;
        long n = 0;
        for (size_t i = 0; i < lp.size(); ++i) {
          if (t[i] < skip) continue;
          sum += lp[i];
          sum2 += lp[i] * lp[i];
          ++n;
        }
        const double nd = static_cast<double>(n);
        const double mean = sum / nd, sd = std::sqrt(sum2 / nd - mean * mean);
        const double pred = c.predicted->sigma[d][band];
        std::printf("%s%s %s %s Hz: predicted %.4g, measured %.4g (ratio %.3f)\n",
                    c.kind == PipelineKind::paper ? "paper" : "aided", c.smooth ? " smoothed" : "",
                    design::kDofNames[d], design::kBandNames[band], pred, sd, pred / sd);
        // The measured σ of one 1200 s realisation scatters by ≈ 1/√(2 B T): 6 % at 0.05 Hz,
        // 3 % at 0.2 Hz and 1 Hz (B the band's noise bandwidth); three of those, plus the
        // linearisation's and the continuous-gain approximation's share (measured ≤ 11 % for the
        // causal filters, ≤ 17 % for the smoothers: the steady-state RTS form), bound the ratio.
        const double tolerance = c.smooth ? 0.25 : 0.15;
        EXPECT_NEAR(pred / sd, 1.0, tolerance)
            << (c.smooth ? "smoothed " : "") << design::kDofNames[d] << " "
            << design::kBandNames[band];
      }
    }
  }
  fs::remove_all(base);
}

}  // namespace
}  // namespace iceload
