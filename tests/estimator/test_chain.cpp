// Several run directories of consecutive logs read as one (RunLog over directories): a synthetic
// run split into three directories at two times, each re-based to t = 0 with its own
// utc_start.txt, estimated as the whole run; and the chains that are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>

#include "iceload/estimator/run_log.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/utc.hpp"
#include "support/cli.hpp"
#include "support/synthetic_run.hpp"

namespace iceload {
namespace {

namespace fs = std::filesystem;

constexpr double kUtc0 = 1440072000.123;          // Unix s of the whole run's t = 0
constexpr double kSplits[] = {0.0, 6.37, 13.21};  // s: where each part starts in the whole run

// `file`'s rows with t in [from, until), every column, t − shift, into `to`.
void copy_rows(const fs::path& file, const fs::path& to, double from, double until, double shift) {
  const std::vector<std::string> header = csv_header(file);
  ASSERT_EQ(header[0], "t") << file;
  CsvReader in(file, header);
  CsvWriter out(to, header);
  std::vector<double> row;
  while (in.next()) {
    if (in.time() < from || in.time() >= until) continue;
    row.assign(in.values().begin(), in.values().end());
    row[0] -= shift;
    out.row(row);
  }
  out.commit();
}

// A CSV file whole: its header and rows (NaN allowed).
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
};
Csv read_csv(const fs::path& file) {
  Csv c;
  c.names = csv_header(file);
  CsvOptions o;
  o.allow_nan = true;
  CsvReader r(file, c.names, o);
  while (r.next())
    c.rows.emplace_back(r.values().begin(), r.values().end());
  return c;
}

class Chain : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = test::fresh_dir("chain");
    test::SyntheticOptions so;
    so.duration = 20.0;
    so.sigma_accel = 0.01;
    so.sigma_gyro = 1e-4;
    so.sigma_gnss = 0.5;
    so.sigma_heading = 1e-3;
    const test::AnalyticTrajectory traj;
    test::SyntheticRun(traj, oden_vessel(), so).write_run_dir(whole());
    rundir::write_utc_start(whole() / rundir::kUtcStartFile, kUtc0);
    vessel_ = parse_vessel_toml(whole() / rundir::kVesselFile);
  }
  void TearDown() override { fs::remove_all(base_); }

  fs::path whole() const { return base_ / "whole"; }
  // The whole run in three directories part1..part3 (kSplits): with `rebase`, each part's t from
  // 0 and its utc_start.txt the whole's + its start; else the whole's times, no utc_start.txt.
  std::vector<fs::path> split(bool rebase) const {
    std::vector<fs::path> parts;
    for (size_t k = 0; k < 3; ++k) {
      const fs::path dir = base_ / ("part" + std::to_string(k + 1));
      fs::create_directories(dir / rundir::kSensorsDir);
      fs::copy_file(whole() / rundir::kVesselFile, dir / rundir::kVesselFile);
      const double until = k + 1 < 3 ? kSplits[k + 1] : std::numeric_limits<double>::infinity();
      const double shift = rebase ? kSplits[k] : 0.0;
      for (const auto& e : fs::directory_iterator(whole() / rundir::kSensorsDir)) {
        if (e.path().extension() != ".csv") continue;
        copy_rows(e.path(), dir / rundir::kSensorsDir / e.path().filename(),
                  k == 0 ? -std::numeric_limits<double>::infinity() : kSplits[k], until, shift);
      }
      if (rebase) rundir::write_utc_start(dir / rundir::kUtcStartFile, kUtc0 + kSplits[k]);
      parts.push_back(dir);
    }
    return parts;
  }
  EstimateSummary estimate(const std::vector<fs::path>& dirs, PipelineKind kind, bool smooth,
                           const fs::path& out) const {
    EstimateRequest request;
    request.pipeline = kind;
    request.smooth = smooth;
    return estimate_run_directory(dirs, vessel_, request, out);
  }
  // The InputError's message of estimating `dirs` (empty: none thrown).
  std::string refusal(const std::vector<fs::path>& dirs) const {
    try {
      estimate(dirs, PipelineKind::aided, false, base_ / "refused.csv");
    } catch (const InputError& e) {
      EXPECT_FALSE(fs::exists(base_ / "refused.csv"));
      return e.what();
    }
    return "";
  }

  fs::path base_;
  VesselParams vessel_;
};

struct Case {  // a pipeline, smoothed or not
  PipelineKind kind;
  bool smooth;
  const char* name;
};

// Every value equal, NaN to NaN.
bool same(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

TEST_F(Chain, RebasedPartsEstimateAsTheWhole) {
  const std::vector<fs::path> parts = split(true);
  for (const Case c :
       {Case{PipelineKind::paper, false, "paper"}, Case{PipelineKind::aided, false, "aided"},
        Case{PipelineKind::aided, true, "smoothed"}}) {
    SCOPED_TRACE(c.name);
    const fs::path whole_csv = base_ / (std::string(c.name) + "_whole.csv");
    const fs::path chain_csv = base_ / (std::string(c.name) + "_chain.csv");
    const EstimateSummary w = estimate({whole()}, c.kind, c.smooth, whole_csv);
    const EstimateSummary s = estimate(parts, c.kind, c.smooth, chain_csv);
    EXPECT_EQ(s.stats.imu_epochs, w.stats.imu_epochs);
    EXPECT_EQ(s.stats.gnss_fixes, w.stats.gnss_fixes);
    EXPECT_EQ(s.stats.headings, w.stats.headings);
    EXPECT_EQ(s.stats.winds, w.stats.winds);
    EXPECT_EQ(s.stats.propulsions, w.stats.propulsions);
    const Csv a = read_csv(whole_csv), b = read_csv(chain_csv);
    ASSERT_EQ(a.names, b.names);
    ASSERT_EQ(a.names[1], "utc");
    ASSERT_EQ(a.rows.size(), b.rows.size());
    ASSERT_GT(a.rows.size(), 1800u);
    // Tolerance 0, derived: the shift is the decimal difference of the utc_start.txt values
    // (utc_start_offset), the double nearest each T; a part's t' = t − T rounds onto a grid no
    // coarser than t's (t' < t), so t' + T is within half an ulp of t and rounds back to t. The
    // pipelines see the very numbers of the whole run: every column is equal bit for bit. (The
    // difference of the two UTC doubles would be off by 1.2e-7 s here: the 1e-9 s check on t.)
    for (size_t i = 0; i < a.rows.size(); ++i) {
      ASSERT_NEAR(b.rows[i][0], a.rows[i][0], 1e-9) << "row " << i;
      for (size_t j = 0; j < a.names.size(); ++j) {
        ASSERT_TRUE(same(a.rows[i][j], b.rows[i][j]))
            << a.names[j] << " at t = " << a.rows[i][0] << ": " << a.rows[i][j] << " against "
            << b.rows[i][j];
      }
    }
  }
}

TEST_F(Chain, TimesThatContinueWithoutUtcStart) {
  // No utc_start.txt anywhere: the times are taken as written, one clock; the estimate is the
  // whole run's file, byte for byte.
  fs::remove(whole() / rundir::kUtcStartFile);
  const std::vector<fs::path> parts = split(false);
  estimate({whole()}, PipelineKind::aided, false, base_ / "whole.csv");
  estimate(parts, PipelineKind::aided, false, base_ / "chain.csv");
  EXPECT_EQ(test::read_file(base_ / "chain.csv"), test::read_file(base_ / "whole.csv"));
}

TEST_F(Chain, OverlappingPartsAreRefused) {
  // Part 2 said to start 0.5 s before part 1 ends: the first stream to cross the boundary names
  // its file in both directories, the later one with the line.
  const std::vector<fs::path> parts = split(true);
  rundir::write_utc_start(parts[1] / rundir::kUtcStartFile, kUtc0 + kSplits[1] - 0.5);
  const std::string m = refusal(parts);
  const std::regex pattern(
      ".*part2/sensors/(\\w+)\\.csv:2: t = .* is not after t = .*, the last "
      "of .*part1/sensors/\\1\\.csv: .*consecutive.*");
  EXPECT_TRUE(std::regex_match(m, pattern)) << m;
  // The same directory twice overlaps as well.
  EXPECT_NE(refusal({parts[0], parts[0]}).find("is not after"), std::string::npos);
}

TEST_F(Chain, UtcStartInSomeDirectoriesOnlyIsRefused) {
  const std::vector<fs::path> parts = split(true);
  fs::remove(parts[2] / rundir::kUtcStartFile);
  std::string m = refusal(parts);
  EXPECT_EQ(m.find(parts[2].string() + ": no sensors/utc_start.txt, but " + parts[0].string()), 0u)
      << m;
  // The first without, the others with: the first is named.
  rundir::write_utc_start(parts[2] / rundir::kUtcStartFile, kUtc0 + kSplits[2]);
  fs::remove(parts[0] / rundir::kUtcStartFile);
  m = refusal(parts);
  EXPECT_EQ(m.find(parts[0].string() + ": no sensors/utc_start.txt, but " + parts[1].string()), 0u)
      << m;
}

TEST_F(Chain, MissingFileOfALaterDirectoryIsRefused) {
  const std::vector<fs::path> parts = split(true);
  fs::remove(parts[2] / rundir::kWindFile);
  const std::string m = refusal(parts);
  EXPECT_EQ(m, (parts[2] / rundir::kWindFile).string() + ": file not found");
}

TEST_F(Chain, GnssFilesWithOtherOptionalColumnsAreRefused) {
  const std::vector<fs::path> parts = split(true);
  const fs::path gnss = parts[1] / rundir::kGnssFile;
  std::string text = test::read_file(gnss);
  text.replace(text.find('\n'), 1, ",hdop\n");
  for (size_t at = text.find('\n') + 1; at < text.size(); at = text.find('\n', at) + 1)
    text.insert(text.find('\n', at), ",0.9");
  test::write_file(gnss, text);
  EXPECT_EQ(refusal(parts), gnss.string() + ":1: optional columns hdop, but " +
                                (parts[0] / rundir::kGnssFile).string() +
                                " has none: a log's gnss.csv files must have the same");
}

TEST_F(Chain, GapsAreAllowed) {
  // Part 2 left out: a 6.84 s gap in every stream, ridden through by the pipeline's own outage
  // handling; estimates on both sides of it.
  const std::vector<fs::path> parts = split(true);
  const EstimateSummary s =
      estimate({parts[0], parts[2]}, PipelineKind::aided, false, base_ / "gap.csv");
  EXPECT_EQ(s.stats.imu_epochs, 2000 - 684);
  const Csv e = read_csv(base_ / "gap.csv");
  ASSERT_FALSE(e.rows.empty());
  EXPECT_LT(e.rows.front()[0], kSplits[1]);
  EXPECT_GE(e.rows.back()[0], kSplits[2]);
}

TEST_F(Chain, TheCommandTakesSeveralRunDirectories) {
  const std::vector<fs::path> parts = split(true);
  estimate(parts, PipelineKind::paper, false, base_ / "library.csv");
  const test::CliResult r = test::run_cli("estimate " + parts[0].string() + " " +
                                          parts[1].string() + " " + parts[2].string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("runs          3 run directories as one log"), std::string::npos)
      << r.output;
  // The first directory's estimate.csv, the library's file byte for byte.
  EXPECT_EQ(test::read_file(parts[0] / rundir::kEstimateFile),
            test::read_file(base_ / "library.csv"));
  EXPECT_FALSE(fs::exists(parts[1] / rundir::kEstimateFile));
  // Refused: exit status 1, the message, nothing written.
  fs::remove(parts[0] / rundir::kEstimateFile);
  fs::remove(parts[1] / rundir::kUtcStartFile);
  const test::CliResult bad =
      test::run_cli("estimate " + parts[0].string() + " " + parts[1].string() + " -o " +
                    (base_ / "bad.csv").string());
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("no sensors/utc_start.txt"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(base_ / "bad.csv"));
}

}  // namespace
}  // namespace iceload
