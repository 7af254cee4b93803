// metrics.json as one type: write → read gives the same values (the consistency block included),
// writing again gives the same bytes, and a partial file reads with NaN for what is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "iceload/rundir/error.hpp"
#include "iceload/rundir/metrics.hpp"
#include "rundir/temp_dir.hpp"
#include "support/cli.hpp"

namespace fs = std::filesystem;
using namespace iceload;

namespace {

rundir::Metrics example() {
  rundir::Metrics m;
  m.scenario = "level_ice \"short\"";
  m.pipeline = "aided --smooth";
  m.duration = 540.0;
  m.skip = 60.0;
  m.samples = 54001;
  for (const char* dof : {"X", "Y", "N"}) {
    rundir::DofMetrics d;
    d.dof = dof;
    d.mean_true = -6.123456789e5;
    d.mean_est = -5.6e5 + 1.0 / 3.0;
    d.mean_rel_error = 0.0855;
    for (double fc : {0.05, 0.2, 1.0})
      d.bands.push_back({fc, 5.0e4 * fc, 0.1 / fc, 0.99 - fc});
    if (d.dof != "Y") d.consistency = {true, 1.0, 0.93, 0.951, 2.5e4};
    m.dofs.push_back(d);
  }
  m.motion = {0.011, 0.022, 0.033, 0.044, 0.055, 0.066, 0.077};
  m.palmer_croasdale = {{0.7, 0.9, 1.2}, {5.5e5, 7.699e5, 9.8e5}, 5.6e5, 6.1e5};
  return m;
}

}  // namespace

TEST(Metrics, RoundTripsValuesAndBytes) {
  const test::TempDir dir("metrics");
  const fs::path file = dir.path() / "metrics.json";
  const rundir::Metrics m = example();
  rundir::write_metrics(m, file);
  const rundir::Metrics r = rundir::read_metrics(file);
  EXPECT_EQ(r.scenario, m.scenario);
  EXPECT_EQ(r.pipeline, m.pipeline);
  EXPECT_EQ(r.duration, m.duration);
  EXPECT_EQ(r.samples, m.samples);
  ASSERT_EQ(r.dofs.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const rundir::DofMetrics &a = m.dofs[k], &b = r.dofs[k];
    EXPECT_EQ(a.dof, b.dof);
    EXPECT_EQ(a.mean_true, b.mean_true);
    EXPECT_EQ(a.mean_est, b.mean_est);
    ASSERT_EQ(b.bands.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(a.bands[i].cutoff_hz, b.bands[i].cutoff_hz);
      EXPECT_EQ(a.bands[i].rmse, b.bands[i].rmse);
      EXPECT_EQ(a.bands[i].corr, b.bands[i].corr);
    }
    // the consistency block, which render's old reader dropped
    EXPECT_EQ(a.consistency.available, b.consistency.available) << a.dof;
    EXPECT_EQ(a.consistency.nees, b.consistency.nees);
    EXPECT_EQ(a.consistency.coverage, b.consistency.coverage);
    EXPECT_EQ(a.consistency.mean_sigma, b.consistency.mean_sigma);
  }
  EXPECT_EQ(r.motion.accel_rmse_1hz, m.motion.accel_rmse_1hz);
  EXPECT_EQ(r.motion.pitch_deg_max, m.motion.pitch_deg_max);
  EXPECT_EQ(r.palmer_croasdale.load, m.palmer_croasdale.load);
  EXPECT_EQ(r.palmer_croasdale.mean_true_surge, m.palmer_croasdale.mean_true_surge);
  EXPECT_EQ(rundir::metrics_json(r), test::read_file(file));
  EXPECT_FALSE(fs::exists(dir.path() / "metrics.json.tmp"));
}

TEST(Metrics, WritesTheFormatKeysInOrder) {
  const std::string j = rundir::metrics_json(example());
  const char* keys[] = {"\"scenario\"",      "\"pipeline\"",       "\"duration\"",
                        "\"skip\"",          "\"samples\"",        "\"dofs\"",
                        "\"consistency\"",   "\"motion\"",         "\"roll_deg_rmse\"",
                        "\"pitch_deg_max\"", "\"accel_rmse_1hz\"", "\"palmer_croasdale\""};
  size_t at = 0;
  for (const char* k : keys) {
    const size_t next = j.find(k, at);
    ASSERT_NE(next, std::string::npos) << k;
    at = next;
  }
  EXPECT_NE(j.find("\"0.05\": {"), std::string::npos);
  EXPECT_NE(j.find("\"coverage_2sigma\": 0.951"), std::string::npos);
  EXPECT_EQ(j.back(), '\n');
}

TEST(Metrics, PartialFilesReadAbsentAsNaN) {
  const test::TempDir dir("metrics_partial");
  const fs::path file = dir.path() / "metrics.json";
  std::ofstream(file) << R"({"scenario": "s", "dofs": {"N": {"mean_true": 2.1e5,
      "bands": {"1": {"rmse": 5e4}}}, "Q": {}}, "motion": {"roll_deg_rmse": 0.11},
      "palmer_croasdale": {"load": [1, 2]}})";
  const rundir::Metrics m = rundir::read_metrics(file);
  EXPECT_EQ(m.scenario, "s");
  EXPECT_TRUE(m.pipeline.empty());
  EXPECT_TRUE(std::isnan(m.duration));
  ASSERT_EQ(m.dofs.size(), 1u);  // "Q" is not a DoF
  EXPECT_EQ(m.dofs[0].dof, "N");
  EXPECT_TRUE(std::isnan(m.dofs[0].mean_est));
  ASSERT_EQ(m.dofs[0].bands.size(), 1u);
  EXPECT_EQ(m.dofs[0].bands[0].cutoff_hz, 1.0);
  EXPECT_EQ(m.dofs[0].bands[0].rmse, 5e4);
  EXPECT_TRUE(std::isnan(m.dofs[0].bands[0].corr));
  EXPECT_FALSE(m.dofs[0].consistency.available);
  EXPECT_EQ(m.motion.roll_deg_rmse, 0.11);
  EXPECT_TRUE(std::isnan(m.motion.velocity_rmse));
  EXPECT_TRUE(std::isnan(m.palmer_croasdale.load[0]));  // two elements are not a triple
}

TEST(Metrics, NotJsonNamesTheFile) {
  const test::TempDir dir("metrics_bad");
  const fs::path file = dir.path() / "metrics.json";
  std::ofstream(file) << "{ not json";
  try {
    rundir::read_metrics(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": not JSON", 0), 0u) << e.what();
  }
  EXPECT_THROW(rundir::read_metrics(dir.path() / "none.json"), InputError);
}

// Found by fuzzing (tests/fuzz, metrics): a number beyond double escaped as nlohmann's
// out_of_range, not InputError; and a count of null or 1e300 was cast to long (undefined).
TEST(Metrics, NumbersOutOfRangeAreRefusedOrReadAsAbsent) {
  const test::TempDir dir("metrics_range");
  const fs::path file = dir.path() / "metrics.json";
  std::ofstream(file) << R"({"duration": 0.34e82358165276084})";
  try {
    rundir::read_metrics(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": not JSON", 0), 0u) << e.what();
  }
  for (const std::string windows : {"null", "1e300", "-1e300", "\"3\"", "18446744073709551615"}) {
    std::ofstream(file) << R"({"samples": 1e300, "dofs": {"X": {"consistency": {"nees": 1, )"
                        << R"("windows": )" << windows << "}}}}";
    const rundir::Metrics m = rundir::read_metrics(file);
    ASSERT_EQ(m.dofs.size(), 1u) << windows;
    EXPECT_EQ(m.dofs[0].consistency.windows, 0) << windows;
    EXPECT_EQ(m.samples, 0) << windows;
  }
  std::ofstream(file) << R"({"samples": 5800, "dofs": {"X": {"consistency": {"windows": 12}}}})";
  const rundir::Metrics m = rundir::read_metrics(file);
  EXPECT_EQ(m.samples, 5800);
  EXPECT_EQ(m.dofs[0].consistency.windows, 12);
}
