// `iceload run --compare`: three estimates of the same log kept apart, the run's own files as
// without --compare, and the printed table equal to the metrics.json it comes from.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "iceload/scenarios/compare.hpp"
#include "support/cli.hpp"

namespace iceload::scenarios {
namespace {

namespace fs = std::filesystem;

// The lines of the comparison table after its title, up to the next line that is not a row.
std::vector<std::string> table_rows(const std::string& output) {
  std::vector<std::string> rows;
  std::istringstream in(output);
  bool inside = false;
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("comparison (compare/)", 0) == 0) {
      inside = true;
      std::getline(in, l);  // the header: DoF and the pipelines
      continue;
    }
    if (!inside) continue;
    if (l.find(" mean error ") == std::string::npos && l.find(" Hz ") == std::string::npos) break;
    rows.push_back(l);
  }
  return rows;
}

std::vector<std::smatch> matches(const std::string& line, const std::regex& re) {
  return {std::sregex_iterator(line.begin(), line.end(), re), std::sregex_iterator()};
}

TEST(Compare, ThreeEstimatesApartTheRunsOwnUnchangedAndTheTableIsTheMetrics) {
  // oden_miz_short cut to 90 s: 30 s of ice loads scored after the 60 s skip.
  const fs::path dir = test::fresh_dir("compare");
  const std::string scenario =
      (fs::path(ICELOAD_SOURCE_DIR) / "scenarios/library/oden_miz_short.toml").string();
  const std::string common = "run --no-report --duration 90 " + scenario + " -o ";
  const test::CliResult plain = test::run_cli(common + (dir / "plain").string());
  ASSERT_EQ(plain.status, 0) << plain.output;
  const test::CliResult cmp = test::run_cli(common + (dir / "cmp").string() + " --compare");
  ASSERT_EQ(cmp.status, 0) << cmp.output;
  EXPECT_EQ(plain.output.find("comparison (compare/)"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "plain" / "compare"));

  // The run's own files are byte-identical; the scenario's pipeline (paper) is copied as is.
  for (const char* f : {"estimate.csv", "metrics.json", "vessel.toml", "truth/loads.csv"}) {
    EXPECT_EQ(test::read_file(dir / "plain" / f), test::read_file(dir / "cmp" / f)) << f;
  }
  EXPECT_EQ(test::read_file(dir / "cmp/estimate.csv"),
            test::read_file(dir / "cmp/compare/paper/estimate.csv"));
  std::vector<nlohmann::json> metrics;
  for (const ComparedPipeline& p : kComparedPipelines) {
    const fs::path d = dir / "cmp" / "compare" / p.name;
    if (p.identified) {  // the scenario does not identify its ship: none of these
      EXPECT_FALSE(fs::exists(d)) << d;
      continue;
    }
    ASSERT_TRUE(fs::exists(d / "estimate.csv")) << d;
    ASSERT_TRUE(fs::exists(d / "metrics.json")) << d;
    metrics.push_back(nlohmann::json::parse(test::read_file(d / "metrics.json")));
  }
  EXPECT_EQ(metrics[0]["pipeline"], "paper");
  EXPECT_EQ(metrics[1]["pipeline"], "aided");
  EXPECT_EQ(metrics[2]["pipeline"], "aided --smooth");
  EXPECT_NE(test::read_file(dir / "cmp/compare/aided/estimate.csv"),
            test::read_file(dir / "cmp/compare/smoothed/estimate.csv"));

  // Every number in the table is its metrics.json value, to the printed digits.
  const std::vector<std::string> rows = table_rows(cmp.output);
  ASSERT_FALSE(rows.empty()) << cmp.output;
  const std::regex mean_cell(R"(([+-]\d+\.\d) kNm? ([+-]\d+\.\d) %|–)");
  const std::regex band_cell(R"((-?\d+\.\d{3}) / (-?\d+\.\d{3})|–)");
  std::string dof;
  int checked = 0;
  for (const std::string& row : rows) {
    if (row[0] != ' ') dof = row.substr(0, row.find(' '));
    const bool is_mean = row.find(" mean error ") != std::string::npos;
    const std::string band =
        is_mean ? "" : std::regex_replace(row, std::regex(R"(^\s*(\S+) Hz.*$)"), "$1");
    const std::string cells = row.substr(16);
    const std::vector<std::smatch> m = matches(cells, is_mean ? mean_cell : band_cell);
    ASSERT_EQ(m.size(), 3u) << row;
    for (size_t k = 0; k < 3; ++k) {
      const nlohmann::json& dofs = metrics[k]["dofs"];
      if (m[k].str() == "–") {
        EXPECT_FALSE(dofs.contains(dof)) << row;
        continue;
      }
      ASSERT_TRUE(dofs.contains(dof)) << row;
      const nlohmann::json& d = dofs[dof];
      if (is_mean) {
        const double err = d["mean_est"].get<double>() - d["mean_true"].get<double>();
        EXPECT_NEAR(std::stod(m[k][1]), err / 1e3, 0.05 + 1e-9) << row;
        EXPECT_NEAR(std::stod(m[k][2]), 100.0 * d["mean_rel_error"].get<double>(), 0.05 + 1e-9)
            << row;
      } else {
        const nlohmann::json& b = d["bands"][band];
        EXPECT_NEAR(std::stod(m[k][1]), b["nrmse"].get<double>(), 0.0005 + 1e-12) << row;
        EXPECT_NEAR(std::stod(m[k][2]), b["corr"].get<double>(), 0.0005 + 1e-12) << row;
      }
      ++checked;
    }
  }
  // X, Y, N for all three and K for the aided two, each with a mean and three bands.
  EXPECT_EQ(checked, (3 * 3 + 2) * 4);
  fs::remove_all(dir);
}

TEST(Compare, TableMarksADofAnEstimateLacks) {
  ComparedEstimate a, b;
  a.scores.pipeline = "paper";
  b.scores.pipeline = "aided";
  DofScore x;
  x.dof = "X";
  x.mean_true = -1000.0, x.mean_est = -1500.0, x.mean_rel_error = -0.5;
  x.bands = {{0.2, 1.0, 0.25, 0.9}};
  a.scores.dofs = {x};
  DofScore k = x;
  k.dof = "K";
  b.scores.dofs = {x, k};
  const std::string t = format_comparison({a, b});
  EXPECT_NE(t.find("-0.5 kN -50.0 %"), std::string::npos) << t;
  EXPECT_NE(t.find("0.250 / 0.900"), std::string::npos) << t;
  EXPECT_NE(t.find("-0.5 kNm -50.0 %"), std::string::npos) << t;  // K: a moment
  EXPECT_NE(t.find("–"), std::string::npos) << t;                 // K: paper has none
}

}  // namespace
}  // namespace iceload::scenarios
