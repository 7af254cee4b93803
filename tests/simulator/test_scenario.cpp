// The scenario file, the command line, determinism and the run directory.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>

#include "iceload/estimator/error.hpp"
#include "iceload/estimator/vessel.hpp"
#include "iceload/simulator/run.hpp"
#include "iceload/simulator/scenario.hpp"
#include "sim_support.hpp"

namespace iceload::sim {
namespace {

TEST(Scenario, ExampleParses) {
  const SimOptions o =
      parse_scenario_file(std::filesystem::path(ICELOAD_SOURCE_DIR) / "scenarios/sim_short.toml");
  EXPECT_EQ(o.run.duration, 60.0);
  EXPECT_NEAR(o.run.initial_heading, 30.0 * kDegToRad, 1e-15);
  ASSERT_EQ(o.autopilot.heading.size(), 2u);
  EXPECT_NEAR(o.autopilot.heading[1].value, 35.0 * kDegToRad, 1e-15);
  EXPECT_EQ(o.ice.concentration, 0.7);
}

TEST(Scenario, BadValuesNameFileLineAndKey) {
  const std::string neg =
      test::scenario_error("[run]\nduration = 5\n\n[ice]\nthickness_mean = -0.5\n");
  EXPECT_NE(neg.find("bad.toml:5"), std::string::npos) << neg;
  EXPECT_NE(neg.find("ice.thickness_mean"), std::string::npos) << neg;
  const std::string conc = test::scenario_error("[ice]\nconcentration = 1.2\n");
  EXPECT_NE(conc.find("bad.toml:2"), std::string::npos) << conc;
  EXPECT_NE(conc.find("ice.concentration"), std::string::npos) << conc;
  const std::string unknown = test::scenario_error("[ice]\nconcentration = 0.5\nthikness = 1\n");
  EXPECT_NE(unknown.find("bad.toml:3"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown key 'ice.thikness'"), std::string::npos) << unknown;
  const std::string table = test::scenario_error("[sea]\nstate = 3\n");
  EXPECT_NE(table.find("unknown key 'sea'"), std::string::npos) << table;
  const std::string rate = test::scenario_error("[sensors]\nimu_rate = 30\n");
  EXPECT_NE(rate.find("sensors.imu_rate"), std::string::npos) << rate;
  const std::string grade = test::scenario_error("[sensors]\ngrade = \"navigation\"\n");
  EXPECT_NE(grade.find("sensors.grade"), std::string::npos) << grade;
}

TEST(Scenario, WavesTableReadsTheSeaAndTheDecayIntoTheIce) {
  const SimOptions o = parse_scenario_string(
      "[ice]\nedge_north = -3000\n[waves]\nhs = 1.5\ntp = 10\ndirection = 180\n", "w.toml");
  EXPECT_TRUE(o.waves.enabled);
  EXPECT_EQ(o.waves.sea.hs, 1.5);
  EXPECT_EQ(o.waves.sea.tp, 10.0);
  EXPECT_NEAR(o.waves.sea.direction, kPi, 1e-15);
  EXPECT_EQ(o.ice.edge_north, -3000.0);
  EXPECT_EQ(o.waves.attenuation.a, IceAttenuation{}.a);  // Meylan et al. (2014) by default
  const std::string neg = test::scenario_error("[waves]\nhs = 2\nattenuation_b = -1\n");
  EXPECT_NE(neg.find("bad.toml:3"), std::string::npos) << neg;
  EXPECT_NE(neg.find("waves.attenuation_b"), std::string::npos) << neg;
}

int run_cli(const std::string& args, std::string* output = nullptr) {
  const auto log = std::filesystem::path(::testing::TempDir()) /
                   ("iceload_sim_cli_" + std::to_string(::getpid()) + ".txt");
  const int raw =
      std::system((std::string(ICELOAD_CLI) + " " + args + " > " + log.string() + " 2>&1").c_str());
  if (output) *output = test::slurp(log);
  std::filesystem::remove(log);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(Scenario, CommandRejectsBadInputAndWritesNothing) {
  const auto dir = test::temp_dir("cli");
  std::filesystem::create_directories(dir);
  const auto bad = dir / "bad.toml";
  std::ofstream(bad) << "[ice]\nconcentration = 0.7\nthickness_mean = -1.0\n";
  const auto out = dir / "run";
  std::string msg;
  EXPECT_EQ(run_cli("simulate " + bad.string() + " -o " + out.string(), &msg), 1);
  EXPECT_NE(msg.find("ice.thickness_mean"), std::string::npos) << msg;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(run_cli("simulate " + (dir / "missing.toml").string() + " -o " + out.string(), &msg),
            1);
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}

TEST(Scenario, SameSeedGivesByteIdenticalRuns) {
  const auto example = std::filesystem::path(ICELOAD_SOURCE_DIR) / "scenarios/sim_short.toml";
  const auto a = test::temp_dir("a"), b = test::temp_dir("b"), c = test::temp_dir("c");
  ASSERT_EQ(run_cli("simulate " + example.string() + " -o " + a.string() + " --duration 6 -q"), 0);
  ASSERT_EQ(run_cli("simulate " + example.string() + " -o " + b.string() + " --duration 6 -q"), 0);
  ASSERT_EQ(
      run_cli("simulate " + example.string() + " -o " + c.string() + " --duration 6 -q --seed 2"),
      0);
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const auto rel = std::filesystem::relative(e.path(), a);
    EXPECT_EQ(test::slurp(e.path()), test::slurp(b / rel)) << rel;
    ++files;
  }
  // 4 IMUs, gnss, heading, wind, propulsion, vessel.toml, 5 truth files (motion, loads,
  // imu_mounting, vessel, ship), 6 scene files.
  EXPECT_EQ(files, 20);
  EXPECT_NE(test::slurp(a / "sensors/imu1.csv"), test::slurp(c / "sensors/imu1.csv"));
  // The run directory is readable by the estimator's parsers.
  const VesselParams v = parse_vessel_toml(a / "vessel.toml");
  EXPECT_TRUE(v.gnss.has_origin);
  EXPECT_EQ(v.imus.size(), 4u);
  EXPECT_EQ(v.imus[0].installation, oden_vessel().imus[0].installation);  // nominal angles
  const auto rows = test::read_csv(a / "sensors/imu1.csv", {"t", "fx", "wz"});
  EXPECT_EQ(rows.size(), 600u);
  EXPECT_EQ(rows.front()[0], 0.01);
  EXPECT_EQ(rows.back()[0], 6.0);
  for (const char* f : {"sensors/gnss.csv", "sensors/heading.csv", "sensors/wind.csv",
                        "sensors/propulsion.csv", "truth/motion.csv", "truth/loads.csv"}) {
    EXPECT_NO_THROW(test::read_csv(a / f, {"t"})) << f;
  }
  for (const auto& d : {a, b, c})
    std::filesystem::remove_all(d);
}

}  // namespace
}  // namespace iceload::sim
