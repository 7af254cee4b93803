// The closed-loop scenario file: defaults, every table, and errors that name file, line and key.
#include <gtest/gtest.h>

#include "iceload/estimator/error.hpp"
#include "iceload/scenarios/scenario.hpp"

namespace iceload::scenarios {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scenario_text(text, "case.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioFile, EmptyFileIsTheDefaultScenario) {
  const Scenario s = parse_scenario_text("", "empty.toml");
  EXPECT_EQ(s.name, "empty");
  EXPECT_EQ(to_string(s.pipeline), "paper");
  EXPECT_EQ(to_string(s.calibration), "grid");
  EXPECT_FALSE(s.model_mismatch);
  EXPECT_EQ(s.sim.vessel.imus.size(), 4u);
  EXPECT_NEAR(s.score.thickness[1], s.sim.ice.thickness_mean, 1e-12);
}

TEST(ScenarioFile, EstimatorModelMismatch) {
  const Scenario s = parse_scenario_text(R"(
[estimator]
pipeline = "paper"
calibration = "closed-form"
[estimator.vessel.hydrodynamics]
surge_time_constant = 150.0
[estimator.attitude]
sigma_heading_deg = 0.5
)",
                                         "m.toml");
  EXPECT_TRUE(s.model_mismatch);
  EXPECT_EQ(s.told.hydro.surge_time_constant, 150.0);
  EXPECT_EQ(s.sim.vessel.hydro.surge_time_constant, oden_vessel().hydro.surge_time_constant);
  EXPECT_NEAR(s.estimator.attitude.sigma_heading, 0.5 * kDegToRad, 1e-15);
  EXPECT_EQ(to_string(s.calibration), "closed-form");
}

// Three IMUs of a scenario's [[vessel.imu]] layout.
const char* const kThreeImus = R"(
[[vessel.imu]]
file = "sensors/imu1.csv"
lever_arm = [10, 0, 0]
[[vessel.imu]]
file = "sensors/imu2.csv"
lever_arm = [-10, 5, 2]
[[vessel.imu]]
file = "sensors/imu3.csv"
lever_arm = [0, -8, 4]
)";

TEST(ScenarioFile, TruthVesselOverridesAndImuLayout) {
  const Scenario s = parse_scenario_text(std::string("[vessel]\nname = \"oden\"\n[vessel.ship]\n"
                                                     "mass = 12.0e6\n") +
                                             kThreeImus +
                                             "[[vessel.imu]]\nfile = \"sensors/imu4.csv\"\n"
                                             "lever_arm = [30, 3, -3]\n",
                                         "v.toml");
  EXPECT_EQ(s.sim.vessel.ship.mass, 12.0e6);
  EXPECT_EQ(s.sim.vessel.imus[0].lever_arm_b, Vec3(10, 0, 0));
  // The estimator is told the layout as surveyed: the true lever arms plus N(0, 5 cm²) per axis
  // (every one of the 15 draws within 5σ = 25 cm, and no lever arm told exactly).
  for (size_t i = 0; i < 4; ++i) {
    const Vec3 e = s.told.imus[i].lever_arm_b - s.sim.vessel.imus[i].lever_arm_b;
    EXPECT_LT(e.cwiseAbs().maxCoeff(), 0.25) << i;
    EXPECT_GT(e.norm(), 0.0) << i;
  }
  EXPECT_LT((s.told.gnss.lever_arm_b - s.sim.vessel.gnss.lever_arm_b).cwiseAbs().maxCoeff(), 0.25);
}

TEST(ScenarioFile, TheToldSeakeepingIsTheStabilityBookletsNotTheHulls) {
  const Scenario s = parse_scenario_text("", "v.toml");
  const ShipParticulars& p = s.sim.vessel.ship;
  const SeakeepingParams& k = s.told.seakeeping;
  ASSERT_TRUE(k.present);
  // IMO IS Code 2008, Part A 2.3.4: T = 2 C B / √GM, C = 0.373 + 0.023 B/d − 0.043 L_wl/100;
  // I (1 + a) = m g GM (T/2π)² = m (C B)² g / π² (Oden: C = 0.4175).
  const double C = 0.373 + 0.023 * p.beam / p.draught - 0.043 * p.length_waterline / 100.0;
  EXPECT_NEAR(C, 0.4175, 5e-4);
  const double total = p.mass * (C * p.beam) * (C * p.beam) * 9.81 / (kPi * kPi);
  EXPECT_NEAR(k.roll_inertia * (1.0 + k.added_inertia_roll), total, 1e-9 * total);
  EXPECT_EQ(k.roll_damping_ratio, 0.10);
  EXPECT_EQ(k.roll_drag_coefficient, 0.0);
  // The shared model tells the hull's own (0.36 B rigid, a = 0.2, 5 % damping and drag 0.05).
  const Scenario shared = parse_scenario_text("[truth]\nmodel = \"estimator\"\n", "v.toml");
  const double kxx = 0.36 * p.beam;
  EXPECT_NEAR(shared.told.seakeeping.roll_inertia, p.mass * kxx * kxx, 1e-6 * p.mass * kxx * kxx);
  EXPECT_EQ(shared.told.seakeeping.roll_damping_ratio, 0.05);
  EXPECT_NE(k.roll_inertia, shared.told.seakeeping.roll_inertia);
  // GM_T is the hull's in both (a booklet states it).
  EXPECT_EQ(k.gm_transverse, shared.told.seakeeping.gm_transverse);
}

TEST(ScenarioFile, TheSharedTruthModelTellsTheTrueLayoutAndTheSurveyErrorIsSeeded) {
  const std::string layout = kThreeImus;
  const Scenario shared =
      parse_scenario_text(layout + "[truth]\nmodel = \"estimator\"\n", "v.toml");
  EXPECT_EQ(shared.told.imus[1].lever_arm_b, Vec3(-10, 5, 2));
  EXPECT_EQ(shared.told.gnss.lever_arm_b, shared.sim.vessel.gnss.lever_arm_b);
  // The same seed gives the same survey, another seed another one.
  const Scenario a = parse_scenario_text(layout + "[run]\nseed = 4\n", "v.toml");
  const Scenario b = parse_scenario_text(layout + "[run]\nseed = 4\n", "v.toml");
  const Scenario c = parse_scenario_text(layout + "[run]\nseed = 5\n", "v.toml");
  EXPECT_EQ(a.told.imus[2].lever_arm_b, b.told.imus[2].lever_arm_b);
  EXPECT_NE(a.told.imus[2].lever_arm_b, c.told.imus[2].lever_arm_b);
  // No survey error: the true layout.
  const Scenario exact = parse_scenario_text(layout + "[truth]\nsurvey_sigma = 0.0\n", "v.toml");
  EXPECT_EQ(exact.told.imus[0].lever_arm_b, Vec3(10, 0, 0));
}

TEST(ScenarioFile, ErrorsNameLineAndKey) {
  std::string e = error_of("[estimator]\npipeline = \"kalman9000\"\n");
  EXPECT_NE(e.find("case.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("estimator.pipeline"), std::string::npos) << e;
  e = error_of("[estimator]\ncalibration = \"magic\"\n");
  EXPECT_NE(e.find("estimator.calibration"), std::string::npos) << e;
  e = error_of("[score]\nskip = \"long\"\n");
  EXPECT_NE(e.find("case.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("score.skip"), std::string::npos) << e;
  e = error_of("[ice]\nthickness_mean = -1.0\n");
  EXPECT_NE(e.find("case.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("ice.thickness_mean"), std::string::npos) << e;
  e = error_of("[ice]\nconcentration = 1.5\n");
  EXPECT_NE(e.find("ice.concentration"), std::string::npos) << e;
  e = error_of("[estimator.vessel.ship]\nmasss = 3\n");
  EXPECT_NE(e.find("unknown key 'estimator.vessel.ship.masss'"), std::string::npos) << e;
  e = error_of("[scenaro]\nname = \"x\"\n");
  EXPECT_NE(e.find("unknown key 'scenaro'"), std::string::npos) << e;
  e = error_of("[vessel]\nname = \"titanic\"\n");
  EXPECT_NE(e.find("vessel.name"), std::string::npos) << e;
  e = error_of("[estimator]\nsmooth = true\n");  // the paper pipeline cannot smooth
  EXPECT_NE(e.find("case.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("estimator.smooth"), std::string::npos) << e;
  EXPECT_EQ(error_of("[estimator]\npipeline = \"aided\"\nsmooth = true\n"), "");
  e = error_of("[estimator]\npipeline = \"aided\"\nsmooth = \"yes\"\n");
  EXPECT_NE(e.find("estimator.smooth"), std::string::npos) << e;
  e = error_of("[estimator.aided]\nload_bandwidth_hz = 0\n");
  EXPECT_NE(e.find("estimator.aided.load_bandwidth_hz"), std::string::npos) << e;
  e = error_of("[run]\nduration = 10\n[run]\n");
  EXPECT_NE(e.find("case.toml:3"), std::string::npos) << e;  // TOML syntax: table defined twice
}

TEST(ScenarioFile, FaultsNameTheScenariosOwnImus) {
  // [faults] imu counts the scenario's [[vessel.imu]] layout: three here, so IMU 4 is refused.
  auto with_imu = [&](int k) {
    std::string text = kThreeImus;
    return text + "[[faults.imu_stuck]]\nimu = " + std::to_string(k) + "\nt = 1\nduration = 2\n";
  };
  EXPECT_EQ(parse_scenario_text(with_imu(3), "case.toml").sim.sensors.faults.imu_stuck.at(0).imu,
            2);
  const std::string e = error_of(with_imu(4));
  EXPECT_NE(e.find("key 'faults.imu_stuck[1].imu': IMU 4 of 3"), std::string::npos) << e;
}

TEST(ScenarioFile, TheFaultsLibraryScenarioIsOdenMizShortWithItsFaults) {
  const std::filesystem::path dir = std::filesystem::path(ICELOAD_SOURCE_DIR) / "scenarios/library";
  const Scenario clean = parse_scenario(dir / "oden_miz_short.toml");
  const Scenario faulty = parse_scenario(dir / "oden_miz_short_faults.toml");
  EXPECT_EQ(faulty.name, "oden_miz_short_faults");
  // the same run: duration, seed, schedule, ice, wind, sensors, scoring
  EXPECT_EQ(faulty.sim.run.duration, clean.sim.run.duration);
  EXPECT_EQ(faulty.sim.run.seed, clean.sim.run.seed);
  EXPECT_EQ(faulty.sim.autopilot.speed.size(), clean.sim.autopilot.speed.size());
  EXPECT_EQ(faulty.sim.ice.concentration, clean.sim.ice.concentration);
  EXPECT_EQ(faulty.sim.wind.mean_speed, clean.sim.wind.mean_speed);
  EXPECT_EQ(faulty.sim.sensors.origin_lat, clean.sim.sensors.origin_lat);
  EXPECT_EQ(faulty.score.skip, clean.score.skip);
  EXPECT_TRUE(clean.sim.sensors.faults.gnss_jump.empty());
  // and its three faults, inside the run
  const sim::SensorFaults& f = faulty.sim.sensors.faults;
  ASSERT_EQ(f.gnss_jump.size(), 1u);
  EXPECT_EQ(f.gnss_jump[0].when.t, 200.0);
  EXPECT_EQ(f.gnss_jump[0].when.duration, 10.0);
  EXPECT_EQ(f.gnss_jump[0].north, 50.0);
  ASSERT_EQ(f.gnss_outage.size(), 1u);
  EXPECT_EQ(f.gnss_outage[0].duration, 60.0);
  EXPECT_LE(f.gnss_outage[0].t + f.gnss_outage[0].duration, faulty.sim.run.duration);
  ASSERT_EQ(f.imu_bias_step.size(), 1u);
  EXPECT_EQ(f.imu_bias_step[0].imu, 1);  // IMU 2
  EXPECT_EQ(f.imu_bias_step[0].axis, 0);
  EXPECT_EQ(f.imu_bias_step[0].value, 0.5);
  EXPECT_LT(f.imu_bias_step[0].when.t, faulty.sim.run.duration);
}

TEST(ScenarioFile, TheSwellLibraryScenariosAreThePapersCaseInASwell) {
  const std::filesystem::path dir = std::filesystem::path(ICELOAD_SOURCE_DIR) / "scenarios/library";
  for (const auto& [base, swell] : {std::pair{"oden_miz.toml", "miz_swell.toml"},
                                    std::pair{"oden_miz_short.toml", "miz_swell_short.toml"}}) {
    const Scenario clean = parse_scenario(dir / base);
    const Scenario s = parse_scenario(dir / swell);
    EXPECT_EQ(s.sim.run.duration, clean.sim.run.duration) << swell;
    EXPECT_EQ(s.sim.run.seed, clean.sim.run.seed) << swell;
    EXPECT_EQ(s.sim.ice.concentration, clean.sim.ice.concentration) << swell;
    EXPECT_EQ(s.sim.ice.thickness_mean, clean.sim.ice.thickness_mean) << swell;
    EXPECT_EQ(s.sim.wind.mean_speed, clean.sim.wind.mean_speed) << swell;
    EXPECT_FALSE(clean.sim.waves.enabled);
    // the issue's swell: H_s 1.5 m, T_p 10 s, from the open sea to the south (head seas)
    EXPECT_TRUE(s.sim.waves.enabled) << swell;
    EXPECT_EQ(s.sim.waves.sea.hs, 1.5);
    EXPECT_EQ(s.sim.waves.sea.tp, 10.0);
    EXPECT_NEAR(s.sim.waves.sea.direction, s.sim.run.initial_heading, 1e-12);
    // the ice edge south of the whole southbound run, so that the ship stays in the ice
    const double travelled = 6.0 * s.sim.run.duration;
    EXPECT_LT(s.sim.ice.edge_north, -travelled) << swell;
  }
}

TEST(ScenarioFile, EveryLibraryScenarioParses) {
  const std::filesystem::path dir = std::filesystem::path(ICELOAD_SOURCE_DIR) / "scenarios/library";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(parse_scenario(entry.path())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 8);
}

}  // namespace
}  // namespace iceload::scenarios
