// `iceload estimate` on a run directory written from an analytic trajectory, and every kind of
// bad input: a message naming the file, line or key, exit status 1, and no estimate.csv.
#include <gtest/gtest.h>

#include "iceload/estimator/quality.hpp"
#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/npy.hpp"
#include "iceload/rundir/table.hpp"
#include "support/cli.hpp"
#include "support/synthetic_run.hpp"

namespace iceload {
namespace {

namespace fs = std::filesystem;

class CliEstimate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::fresh_dir("run");
    test::SyntheticOptions so;
    so.duration = 20.0;
    so.sigma_accel = 0.01;
    so.sigma_gnss = 0.5;
    const test::AnalyticTrajectory traj;
    test::SyntheticRun(traj, oden_vessel(), so).write_run_dir(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs estimate, expects failure with every `needles` in the message and no output left.
  void expect_refused(const std::vector<std::string>& needles) {
    const test::CliResult r = test::run_cli("estimate " + dir_.string());
    EXPECT_EQ(r.status, 1) << r.output;
    for (const std::string& n : needles)
      EXPECT_NE(r.output.find(n), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "estimate.csv"));
    EXPECT_FALSE(fs::exists(dir_ / "estimate.csv.tmp"));
  }

  fs::path dir_;
};

TEST_F(CliEstimate, WritesEstimateAndSummary) {
  const test::CliResult r = test::run_cli("estimate " + dir_.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("mean ice load surge X"), std::string::npos) << r.output;
  const std::string csv = test::read_file(dir_ / "estimate.csv");
  const std::string header =
      csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
  for (const char* col : {"t", "n", "roll", "u", "ax", "alphaz", "prop_X", "hydro_Y", "wind_N",
                          "inertia_X", "ice_X", "ice_Y", "ice_N"}) {
    EXPECT_NE(("," + header + ",").find(std::string(",") + col + ","), std::string::npos) << col;
  }
  // 20 s at 100 Hz, less the start-up before the second GNSS fix (1 s).
  const long rows = std::count(csv.begin(), csv.end(), '\n') - 2;
  EXPECT_GT(rows, 1800);
  EXPECT_LT(rows, 2000);
}

TEST_F(CliEstimate, SameInputGivesIdenticalOutput) {
  ASSERT_EQ(test::run_cli("estimate -q " + dir_.string()).status, 0);
  const std::string first = test::read_file(dir_ / "estimate.csv");
  ASSERT_EQ(test::run_cli("estimate -q " + dir_.string()).status, 0);
  EXPECT_EQ(first, test::read_file(dir_ / "estimate.csv"));
}

TEST_F(CliEstimate, UnknownPipeline) {
  const test::CliResult r = test::run_cli("estimate --pipeline nope " + dir_.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("unknown pipeline 'nope'"), std::string::npos) << r.output;
}

TEST_F(CliEstimate, MissingFile) {
  fs::remove(dir_ / "sensors/heading.csv");
  expect_refused({"heading.csv", "not found"});
}

TEST_F(CliEstimate, MissingVessel) {
  fs::remove(dir_ / "vessel.toml");
  expect_refused({"vessel.toml", "not found"});
}

TEST_F(CliEstimate, MissingColumn) {
  test::replace_in_file(dir_ / "sensors/wind.csv", "t,speed,angle", "t,speed,direction");
  expect_refused({"wind.csv:1", "missing column 'angle'"});
}

TEST_F(CliEstimate, NanInImuLog) {
  // Line 1 is the header; corrupt the first value of data line 500 (file line 501).
  const fs::path p = dir_ / "sensors/imu2.csv";
  std::string s = test::read_file(p);
  size_t at = 0;
  for (int i = 0; i < 500; ++i)
    at = s.find('\n', at) + 1;
  const size_t comma = s.find(',', at);
  s.replace(comma + 1, s.find(',', comma + 1) - comma - 1, "nan");
  test::write_file(p, s);
  // Bad data in a well-formed file: the sample is dropped (the paper pipeline skips the epoch),
  // the run goes on, says so and counts it; the skipped epoch's next row is flagged.
  const test::CliResult r = test::run_cli("estimate " + dir_.string() + " --pipeline paper");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("dropped 1 sample: IMU 2 (sensors/imu2.csv)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("quality: IMU epoch skipped: 1 row"), std::string::npos) << r.output;
  const rundir::Table e = rundir::read_table(dir_ / "estimate.csv", {"t", "quality"});
  long skipped = 0;
  for (double q : e.at("quality"))
    skipped += (static_cast<std::uint32_t>(q) & kQualityImuEpochSkipped) ? 1 : 0;
  EXPECT_EQ(skipped, 1);
}

TEST_F(CliEstimate, GnssFixQualityAndHdopColumnsAreRead) {
  // gnss.csv with the optional GGA columns: fix quality 0 on data line 5, HDOP 40 on line 7, an
  // empty (NaN) HDOP on line 9 (not logged: the fix is used as it is). Both pipelines drop the
  // first two, say so, and flag their rows.
  const fs::path p = dir_ / "sensors/gnss.csv";
  std::vector<std::string> lines;
  std::stringstream ss(test::read_file(p));
  for (std::string l; std::getline(ss, l);)
    lines.push_back(l);
  std::string out;
  int data = 0;
  for (const std::string& l : lines) {
    if (l.starts_with("#")) {
      out += l + "\n";
    } else if (l.starts_with("t,")) {
      out += l + ",fix_quality,hdop\n";
    } else {
      ++data;
      out += l + (data == 5   ? ",0,99.9\n"
                  : data == 7 ? ",1,40\n"
                  : data == 9 ? ",1,nan\n"
                              : ",1,0.9\n");
    }
  }
  test::write_file(p, out);
  for (const char* pipeline : {"paper", "aided"}) {
    const test::CliResult r =
        test::run_cli("estimate " + dir_.string() + " --pipeline " + pipeline);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("dropped 1 sample: GNSS fix quality 0"), std::string::npos)
        << pipeline << r.output;
    EXPECT_NE(r.output.find("dropped 1 sample: GNSS HDOP outside (0, 10]"), std::string::npos)
        << pipeline << r.output;
    EXPECT_EQ(r.output.find("rejected"), std::string::npos) << pipeline << r.output;
  }
}

TEST_F(CliEstimate, NanTimeInImuLog) {
  // A NaN time is a malformed file: refused, naming file, line and column.
  const fs::path p = dir_ / "sensors/imu2.csv";
  std::string s = test::read_file(p);
  size_t at = 0;
  for (int i = 0; i < 500; ++i)
    at = s.find('\n', at) + 1;
  s.replace(at, s.find(',', at) - at, "nan");
  test::write_file(p, s);
  expect_refused({"imu2.csv:501", "column 't'"});
}

TEST_F(CliEstimate, NonIncreasingTime) {
  const fs::path p = dir_ / "sensors/gnss.csv";
  std::string s = test::read_file(p);
  // Swap data lines 3 and 4 (file lines 4 and 5).
  std::vector<std::string> lines;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);)
    lines.push_back(l);
  std::swap(lines[3], lines[4]);
  std::string out;
  for (const auto& l : lines)
    out += l + "\n";
  test::write_file(p, out);
  expect_refused({"gnss.csv:5", "does not increase"});
}

TEST_F(CliEstimate, CoplanarImuLayout) {
  // Put every IMU on the z = 0 deck.
  const fs::path p = dir_ / "vessel.toml";
  test::replace_in_file(p, "lever_arm = [1.6, 0.97, -0.6]", "lever_arm = [1.6, 0.97, 0]");
  test::replace_in_file(p, "lever_arm = [33, -1.25, 5]", "lever_arm = [33, -1.25, 0]");
  test::replace_in_file(p, "lever_arm = [-15.2, -10, 7]", "lever_arm = [-15.2, -10, 0]");
  test::replace_in_file(p, "lever_arm = [-47.81, 3.975, 1]", "lever_arm = [-47.81, 3.975, 0]");
  expect_refused({"IMU layout", "condition number"});
}

TEST_F(CliEstimate, UnknownKeyInVessel) {
  test::replace_in_file(dir_ / "vessel.toml", "beam = 31.2", "beam = 31.2\nbeem = 3");
  expect_refused({"vessel.toml:", "unknown key 'ship.beem'"});
}

TEST_F(CliEstimate, WrongTypeInVessel) {
  test::replace_in_file(dir_ / "vessel.toml", "beam = 31.2", "beam = \"wide\"");
  expect_refused({"vessel.toml:", "'ship.beam'", "expected a number"});
}

TEST_F(CliEstimate, ShortRow) {
  const fs::path p = dir_ / "sensors/propulsion.csv";
  std::string s = test::read_file(p);
  const size_t line3 = s.find('\n', s.find('\n') + 1) + 1;
  s.erase(s.find(',', line3), s.find('\n', line3) - s.find(',', line3));
  test::write_file(p, s);
  expect_refused({"propulsion.csv:3"});
}

TEST_F(CliEstimate, KeepsPreviousEstimateOnFailure) {
  ASSERT_EQ(test::run_cli("estimate -q " + dir_.string()).status, 0);
  const std::string good = test::read_file(dir_ / "estimate.csv");
  test::replace_in_file(dir_ / "sensors/wind.csv", "t,speed,angle", "t,speed,direction");
  EXPECT_EQ(test::run_cli("estimate -q " + dir_.string()).status, 1);
  EXPECT_EQ(test::read_file(dir_ / "estimate.csv"), good);  // loses nothing
}

}  // namespace
}  // namespace iceload

namespace iceload {
namespace {

// `-o FILE.npy`: the binary table holds the CSV's columns and the very same doubles (the CSV's
// shortest round-trip text reads back exactly), causal and smoothed; a refused run leaves no .npy.
TEST_F(CliEstimate, NpyOutputHoldsTheCsvsValues) {
  for (const std::string mode :
       {"--pipeline paper", "--pipeline aided", "--pipeline aided --smooth"}) {
    const fs::path csv = dir_ / "e.csv", npy = dir_ / "e.npy";
    ASSERT_EQ(
        test::run_cli("estimate -q " + dir_.string() + " " + mode + " -o " + csv.string()).status,
        0);
    ASSERT_EQ(
        test::run_cli("estimate -q " + dir_.string() + " " + mode + " -o " + npy.string()).status,
        0);
    const rundir::NpyTable table = rundir::read_npy_table(npy);
    CsvOptions options;
    options.allow_nan = true;
    CsvReader reader(csv, csv_header(csv), options);
    ASSERT_EQ(reader.columns(), table.names) << mode;
    size_t row = 0;
    for (; reader.next(); ++row) {
      ASSERT_LT(row, table.columns[0].size());
      for (size_t c = 0; c < table.names.size(); ++c) {
        const double a = reader.value(c), b = table.columns[c][row];
        ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b)))
            << mode << " " << table.names[c] << " row " << row << ": " << a << " vs " << b;
      }
    }
    EXPECT_EQ(row, table.columns[0].size()) << mode;
  }
  const fs::path refused = dir_ / "refused.npy";
  fs::remove(dir_ / "sensors/wind.csv");
  EXPECT_EQ(test::run_cli("estimate -q " + dir_.string() + " -o " + refused.string()).status, 1);
  EXPECT_FALSE(fs::exists(refused));
  EXPECT_FALSE(fs::exists(refused.string() + ".tmp"));
}

}  // namespace
}  // namespace iceload

namespace iceload {
namespace {

// The bundled example told its own noise (its options.toml) raises no flag under the aided
// pipeline, causal or smoothed: every row's quality is 0. Left at the defaults (noise 3.3 times
// quieter than the example's) the fault detection flags most rows, as it should.
TEST(BundledExample, ToldItsNoiseTheAidedPipelineFlagsNothing) {
  const fs::path example = fs::path(ICELOAD_SOURCE_DIR) / "scenarios/examples/analytic_transit";
  const fs::path out = test::fresh_dir("out") / "estimate.csv";
  auto flagged = [&](const std::string& extra) {
    const test::CliResult r = test::run_cli("estimate -q " + example.string() +
                                            " --pipeline aided -o " + out.string() + extra);
    EXPECT_EQ(r.status, 0) << r.output;
    const rundir::Table t = rundir::read_table(out, {"t", "quality"});
    long n = 0;
    for (double q : t.at("quality"))
      n += q != 0.0 ? 1 : 0;
    return std::pair<long, size_t>(n, t.rows());
  };
  const std::string told = " --options " + (example / "options.toml").string();
  for (const std::string& mode : {told, told + " --smooth"}) {
    const auto [n, rows] = flagged(mode);
    EXPECT_EQ(n, 0) << mode << ": " << n << " of " << rows << " rows flagged";
  }
  const auto [n, rows] = flagged("");
  EXPECT_GT(n, static_cast<long>(rows) / 2) << "the defaults should find the example too noisy";
}

}  // namespace
}  // namespace iceload

namespace iceload {
namespace {

// The smoother's history needs a temporary directory: without one the command says so (naming
// it and TMPDIR), exits 1 and writes nothing.
TEST_F(CliEstimate, SmoothingWithoutATemporaryDirectoryIsRefused) {
  const fs::path out = dir_ / "smoothed.csv", said = dir_ / "said.txt";
  const std::string cmd = "TMPDIR=/nonexistent/iceload-tmp " + std::string(ICELOAD_CLI) +
                          " estimate -q " + dir_.string() + " --pipeline aided --smooth -o " +
                          out.string() + " > " + said.string() + " 2>&1";
  const int raw = std::system(cmd.c_str());
  const std::string output = test::read_file(said);
  EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 1) << output;
  EXPECT_NE(output.find("/nonexistent/iceload-tmp"), std::string::npos) << output;
  EXPECT_NE(output.find("TMPDIR"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
}

}  // namespace
}  // namespace iceload
