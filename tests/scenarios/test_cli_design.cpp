// `iceload design`: the prediction as a table and as JSON, the candidates optimiser and its
// report directory, and clear refusals of bad input that leave no output behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "iceload/estimator/vessel.hpp"
#include "support/cli.hpp"

namespace iceload {
namespace {

namespace fs = std::filesystem;

const std::string kVessel =
    std::string(ICELOAD_SOURCE_DIR) + "/scenarios/examples/analytic_transit/vessel.toml";
const std::string kCandidates =
    std::string(ICELOAD_SOURCE_DIR) + "/scenarios/design/oden_candidates.csv";

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("iceload_design_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CliDesign, JsonHasEveryPipelineDofAndBandInSiUnits) {
  const test::CliResult r = test::run_cli("design " + kVessel + " --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  for (const char* p : {"paper", "aided", "aided_smoothed"})
    for (const char* d : {"X", "Y", "N"})
      for (const char* b : {"0.05", "0.2", "1"}) {
        const double s = j["pipelines"][p][d][b].get<double>();
        // N and N m: a MEMS layout's errors are kilonewtons, not newtons nor meganewtons
        EXPECT_GT(s, 1e3) << p << " " << d << " " << b;
        EXPECT_LT(s, 1e8) << p << " " << d << " " << b;
      }
  // A wider band holds more of the error.
  EXPECT_LT(j["pipelines"]["aided"]["X"]["0.05"].get<double>(),
            j["pipelines"]["aided"]["X"]["1"].get<double>());
  EXPECT_GT(j["condition"]["G"].get<double>(), 1.0);
  // "pipelines" holds the DoFs alone (the schema scripts read); budget and paths stand apart.
  for (const char* p : {"paper", "aided", "aided_smoothed"})
    for (const auto& [key, value] : j["pipelines"][p].items())
      EXPECT_TRUE(key == "X" || key == "Y" || key == "K" || key == "N") << p << ": " << key;
  EXPECT_GT(j["budget"]["aided"]["X"]["0.2"]["gyro noise"].get<double>(), 0.0);
  EXPECT_GT(j["paths"]["aided"]["X"]["0.2"]["attitude"].get<double>(), 0.0);
  EXPECT_FALSE(j["paths"].contains("paper"));
  EXPECT_FALSE(j["not_predicted"].empty());
}

TEST(CliDesign, ATacticalGradeAndABetterGnssPredictSmallerErrors) {
  const test::CliResult mems = test::run_cli("design " + kVessel + " --json");
  const test::CliResult tactical =
      test::run_cli("design " + kVessel + " --json --grade tactical --gnss 0.1,0.2,5");
  ASSERT_EQ(tactical.status, 0) << tactical.output;
  const nlohmann::json a = nlohmann::json::parse(mems.output);
  const nlohmann::json b = nlohmann::json::parse(tactical.output);
  for (const char* d : {"X", "Y", "N"})
    EXPECT_LT(b["pipelines"]["aided"][d]["0.2"].get<double>(),
              a["pipelines"]["aided"][d]["0.2"].get<double>())
        << d;
}

TEST(CliDesign, CandidatesGiveARankedOptimumAndAReportDirectory) {
  const fs::path d = scratch("report");
  const test::CliResult r = test::run_cli("design " + kVessel + " --candidates " + kCandidates +
                                          " -o " + (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("best 4 of 50 candidates"), std::string::npos) << r.output;
  for (const char* f : {"design.txt", "design.json", "design.png", "report.html", "vessel.toml"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  // The optimum is a vessel.toml both pipelines read: the vessel with four new IMUs.
  const VesselParams chosen = parse_vessel_toml(d / "out" / "vessel.toml");
  EXPECT_EQ(chosen.imus.size(), 4u);
  const nlohmann::json j = nlohmann::json::parse(slurp(d / "out" / "design.json"));
  ASSERT_GE(j["ranking"].size(), 2u);
  // Ranked best first, and the optimum no worse than the vessel's own layout.
  EXPECT_LE(j["ranking"][0]["criterion"].get<double>(), j["ranking"][1]["criterion"].get<double>());
  EXPECT_LE(j["ranking"][0]["criterion"].get<double>(), j["criterion"].get<double>());
  // Losing an IMU never helps.
  for (const auto& x : j["ranking"])
    EXPECT_GE(x["worst_one_lost"].get<double>(), x["criterion"].get<double>());
  // Deterministic: the same command writes the same prediction.
  const test::CliResult again = test::run_cli("design " + kVessel + " --candidates " + kCandidates +
                                              " -o " + (d / "again").string());
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(slurp(d / "out" / "design.json"), slurp(d / "again" / "design.json"));
  fs::remove_all(d);
}

TEST(CliDesign, BadInputIsRefusedByNameAndLeavesNoOutput) {
  const fs::path d = scratch("bad");
  const fs::path out = d / "out";
  auto refused = [&](const std::string& args, const std::string& needle) {
    const test::CliResult r = test::run_cli("design " + args + " -o " + out.string());
    EXPECT_NE(r.status, 0) << args;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
    EXPECT_FALSE(fs::exists(out.string() + ".tmp")) << args;
  };
  refused(kVessel + " --gnss 0.5,x,1", "--gnss");
  refused(kVessel + " --gnss 0.5,1", "--gnss");
  refused(kVessel + " --grade navigation", "--grade");
  refused(kVessel + " --imus 4", "--candidates");
  // A malformed candidates file: its name and line.
  const fs::path bad = d / "points.csv";
  std::ofstream(bad) << "x,y,z\n1,2,3\n4,five,6\n7,8,9\n";
  refused(kVessel + " --candidates " + bad.string(), "points.csv:3");
  // Too few candidates for the IMUs asked for.
  const fs::path few = d / "few.csv";
  std::ofstream(few) << "x,y,z\n10,0,0\n0,10,0\n0,0,5\n";
  refused(kVessel + " --candidates " + few.string() + " --imus 4", "3 candidate points for 4");
  // A grade file with an unknown key: the file, the line and the key.
  const fs::path grade = d / "grade.toml";
  std::ofstream(grade) << "[sensors]\ngrade = \"tactical\"\ngnss_sigma_horizontl = 0.3\n";
  refused(kVessel + " --grade " + grade.string(), "gnss_sigma_horizontl");
  fs::remove_all(d);
}

TEST(CliDesign, AGradeFileSetsTheAiding) {
  const fs::path d = scratch("grade");
  const fs::path grade = d / "grade.toml";
  std::ofstream(grade) << "[sensors]\ngrade = \"mems\"\ngnss_sigma_horizontal = 0.05\n"
                          "gnss_sigma_vertical = 0.1\ngnss_rate = 10.0\n";
  const test::CliResult good =
      test::run_cli("design " + kVessel + " --json --grade " + grade.string());
  ASSERT_EQ(good.status, 0) << good.output;
  const test::CliResult plain = test::run_cli("design " + kVessel + " --json");
  const nlohmann::json a = nlohmann::json::parse(good.output),
                       b = nlohmann::json::parse(plain.output);
  // RTK-class GNSS at 10 Hz: the aided pipeline's GNSS share falls.
  EXPECT_LT(a["budget"]["aided"]["N"]["0.2"]["GNSS"].get<double>(),
            b["budget"]["aided"]["N"]["0.2"]["GNSS"].get<double>());
  fs::remove_all(d);
}

}  // namespace
}  // namespace iceload
