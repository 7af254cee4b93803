// Input checks: vessel.toml and the run directory's CSV files. Every refusal is an InputError whose
// message names the file, the line and the key or column at fault.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "iceload/estimator/csv.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/vessel.hpp"

namespace iceload {
namespace {

namespace fs = std::filesystem;

class InputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("iceload_inputs_{}_{}", ::getpid(),
                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // The InputError message of parsing `text` as vessel.toml, or "" when it parses.
  std::string vessel_error(const std::string& text) {
    const fs::path p = write("vessel.toml", text);
    try {
      parse_vessel_toml(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string csv_error(const std::string& text,
                        std::vector<std::string> columns = {"t", "fx", "fy"}) {
    const fs::path p = write("imu1.csv", text);
    try {
      CsvReader r(p, columns);
      while (r.next()) {
      }
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  // Line number (1-based) of the first line of `text` containing `needle`.
  static int line_of(const std::string& text, const std::string& needle) {
    const size_t at = text.find(needle);
    EXPECT_NE(at, std::string::npos) << needle;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  }
  static std::string replace(std::string s, const std::string& from, const std::string& to) {
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  }
  fs::path dir_;
};

const std::string& oden_toml() {
  static const std::string s = vessel_to_toml(oden_vessel());
  return s;
}

// The message names the file, the line and the key.
#define EXPECT_NAMES(msg, file, line, key)                                             \
  do {                                                                                 \
    const std::string m_ = (msg);                                                      \
    EXPECT_NE(m_.find(fmt::format("{}:{}", (file), (line))), std::string::npos) << m_; \
    EXPECT_NE(m_.find(key), std::string::npos) << m_;                                  \
  } while (0)

TEST_F(InputFiles, OdenVesselParses) {
  EXPECT_EQ(vessel_error(oden_toml()), "");
}

TEST_F(InputFiles, UnknownKey) {
  const std::string text = replace(oden_toml(), "beam = ", "colour = 3\nbeam = ");
  EXPECT_NAMES(vessel_error(text), (dir_ / "vessel.toml").string(), line_of(text, "colour"),
               "'ship.colour'");
}

TEST_F(InputFiles, UnknownKeyInImu) {
  const std::string text =
      replace(oden_toml(), "installation = [180", "gain = 2\ninstallation = [180");
  const std::string m = vessel_error(text);
  EXPECT_NAMES(m, (dir_ / "vessel.toml").string(), line_of(text, "gain"), "gain");
  EXPECT_NE(m.find("imu[1]"), std::string::npos) << m;
}

TEST_F(InputFiles, WrongType) {
  const std::string text = replace(oden_toml(), "beam = 31.2", "beam = \"wide\"");
  EXPECT_NAMES(vessel_error(text), (dir_ / "vessel.toml").string(), line_of(text, "beam ="),
               "'ship.beam'");
  const std::string arr =
      replace(oden_toml(), "lever_arm = [1.6, 0.97, -0.6]", "lever_arm = [1.6, 0.97]");
  EXPECT_NAMES(vessel_error(arr), (dir_ / "vessel.toml").string(), line_of(arr, "[1.6, 0.97]"),
               "lever_arm");
}

TEST_F(InputFiles, OutOfRange) {
  const std::string text = replace(oden_toml(), "beam = 31.2", "beam = 1000");
  const std::string m = vessel_error(text);
  EXPECT_NAMES(m, (dir_ / "vessel.toml").string(), line_of(text, "beam ="), "'ship.beam'");
  EXPECT_NE(m.find("outside"), std::string::npos) << m;
  const std::string blades = replace(oden_toml(), "blades = 4", "blades = 4.5");
  EXPECT_NAMES(vessel_error(blades), (dir_ / "vessel.toml").string(), line_of(blades, "blades"),
               "'propulsion.blades'");
}

TEST_F(InputFiles, MissingOrTooFewImus) {
  const std::string& full = oden_toml();
  // No [[imu]] at all: the file and the key (a missing key has no line of its own; the message
  // gives the line of the table it is missing from).
  const std::string none = full.substr(0, full.find("\n[[imu]]")) + "\n";
  const std::string m = vessel_error(none);
  EXPECT_NE(m.find((dir_ / "vessel.toml").string()), std::string::npos) << m;
  EXPECT_NE(m.find("'imu'"), std::string::npos) << m;
  // Two IMUs: the line of the [[imu]] array.
  size_t third = full.find("[[imu]]");
  for (int k = 0; k < 2; ++k)
    third = full.find("[[imu]]", third + 1);
  const std::string two = full.substr(0, third);
  const std::string m2 = vessel_error(two);
  EXPECT_NAMES(m2, (dir_ / "vessel.toml").string(), line_of(two, "[[imu]]"), "'imu'");
  EXPECT_NE(m2.find("at least 3"), std::string::npos) << m2;
}

TEST_F(InputFiles, SyntaxError) {
  const std::string text = replace(oden_toml(), "beam = 31.2", "beam = = 31.2");
  const std::string m = vessel_error(text);
  // toml++ reports file:line:column.
  EXPECT_NE(m.find(fmt::format("{}:{}:", (dir_ / "vessel.toml").string(), line_of(text, "= ="))),
            std::string::npos)
      << m;
}

TEST_F(InputFiles, VesselRoundTrip) {
  // Every field away from its default, so that a field the writer or the parser drops shows up.
  VesselParams v = oden_vessel();
  v.env = {9.80, 1020.0, 1.3, 1.2e-6};
  v.ship.name = "Test ship";
  v.ship.mass = 1.1e7;
  v.ship.length_overall = 100.5;
  v.ship.length_waterline = 90.25;
  v.ship.beam = 30.0;
  v.ship.draught = 7.5;
  v.ship.added_mass_surge = 0.15;
  v.ship.added_mass_sway = 0.9;
  v.ship.yaw_radius_of_gyration = 25.0;
  v.ship.added_inertia_yaw = 0.4;
  v.hydro.wetted_surface = 2700.0;
  v.hydro.form_factor = 0.12;
  v.hydro.wave_resistance = 0.004;
  v.hydro.lateral_area = 900.0;
  v.hydro.crossflow_drag = 0.55;
  v.hydro.yaw_drag = 0.12;
  v.hydro.surge_time_constant = 150.0;
  v.hydro.sway_time_constant = 50.0;
  v.hydro.yaw_time_constant = 30.0;
  v.hydro.min_reynolds = 2e5;
  v.wind = {700.0, 1200.0, 0.7, 0.75, 0.12};
  PropulsionParams& p = v.propulsion;
  p.diameter = 4.5;
  p.blades = 5;
  p.area_ratio = 0.75;
  p.wake_fraction = 0.12;
  p.thrust_deduction = 0.05;
  p.shaft_y = 3.1;
  p.rudder_x = -45.0;
  p.rudder_area = 27.0;
  p.rudder_lift_slope = 1.9;
  p.rudder_drag_min = 0.03;
  p.rudder_drag_max = 0.9;
  p.rudder_inflow_factor = 0.6;
  p.pitch_offset = 0.07;
  // A covariance over two parameters, correlated.
  v.model_uncertainty.present = true;
  v.model_uncertainty.source = "identified";
  v.model_uncertainty.names = {"propulsion.thrust_deduction", "hydrodynamics.surge_time_constant"};
  v.model_uncertainty.covariance.resize(2, 2);
  v.model_uncertainty.covariance << 0.0004, -0.05, -0.05, 100.0;
  v.gnss.lever_arm_b = Vec3(9.0, 0.5, -29.0);
  v.gnss.has_origin = true;
  v.gnss.origin_lat_deg = 78.25;
  v.gnss.origin_lon_deg = 15.5;
  v.gnss.origin_alt = 12.0;
  v.imus[1].installation = Vec3(0.35, -0.65, 180.6) * kDegToRad;
  v.imus[2].file = "sensors/other name.csv";
  v.seakeeping = {true, 1.6e9, 9.4e9, 0.25, 0.9, 6.25, 0.06, 0.04, 5.25, 11.0};
  const std::string text = vessel_to_toml(v);
  const VesselParams back = parse_vessel_toml_string(text, "roundtrip.toml");
  EXPECT_EQ(vessel_to_toml(back), text);
  EXPECT_EQ(back.ship.name, "Test ship");
  EXPECT_EQ(back.propulsion.blades, 5);
  EXPECT_TRUE(back.gnss.has_origin);
  ASSERT_EQ(back.imus.size(), 4u);
  EXPECT_EQ(back.imus[2].file, fs::path("sensors/other name.csv"));
  // Angles pass through degrees with 12 significant digits: 1e-12 relative.
  EXPECT_LT((back.imus[1].installation - v.imus[1].installation).norm(), 1e-12 * kPi);
  EXPECT_EQ(back.imus[3].lever_arm_b, v.imus[3].lever_arm_b);
  EXPECT_TRUE(back.seakeeping.present);
  EXPECT_EQ(back.seakeeping.gm_transverse, 6.25);
  EXPECT_EQ(back.seakeeping.wind_centre_height, 11.0);
  EXPECT_EQ(back.hydro.wave_resistance, 0.004);
  EXPECT_EQ(back.propulsion.pitch_offset, 0.07);
  ASSERT_TRUE(back.model_uncertainty.present);
  EXPECT_EQ(back.model_uncertainty.names, v.model_uncertainty.names);
  // σ to full precision, the correlation (−0.25) to the six decimals the file keeps.
  EXPECT_NEAR((back.model_uncertainty.covariance - v.model_uncertainty.covariance).norm(), 0.0,
              1e-6 * 0.02 * 10.0);
  // Without the table, none is written and none is read back.
  EXPECT_FALSE(
      parse_vessel_toml_string(vessel_to_toml(oden_vessel()), "o.toml").seakeeping.present);
}

// Found by fuzzing (tests/fuzz, vessel: its round-trip check): names and paths were written
// between quotes unescaped, so a quote or a backslash made a vessel.toml that does not read back.
TEST_F(InputFiles, VesselStringsWithQuotesAndBackslashesRoundTrip) {
  VesselParams v = oden_vessel();
  v.ship.name = "Oden \"II\" \\ 'ice'\n\t";
  v.imus[0].file = "sensors\\imu 1.csv";
  v.imus[1].file = "sensors/\"imu2\".csv";
  v.speed_log = {true, "C:\\logs\\speed.csv", Vec3(20.0, 0.0, 8.5)};
  v.model_uncertainty.present = true;
  v.model_uncertainty.source = "told \"by hand\"";
  v.model_uncertainty.names = {"propulsion.thrust_deduction"};
  v.model_uncertainty.covariance = Eigen::MatrixXd::Constant(1, 1, 0.01);
  const std::string text = vessel_to_toml(v);
  const VesselParams back = parse_vessel_toml_string(text, "quoted.toml");
  EXPECT_EQ(back.ship.name, v.ship.name);
  EXPECT_EQ(back.imus[0].file, v.imus[0].file);
  EXPECT_EQ(back.imus[1].file, v.imus[1].file);
  EXPECT_EQ(back.speed_log.file, v.speed_log.file);
  EXPECT_EQ(back.model_uncertainty.source, v.model_uncertainty.source);
  EXPECT_EQ(vessel_to_toml(back), text);
  // Plain strings are written as before.
  EXPECT_NE(vessel_to_toml(oden_vessel()).find("name = \"Oden\"\n"), std::string::npos);
}

TEST_F(InputFiles, ModelUncertaintyNamesKnownParametersAndAMatchingMatrix) {
  auto with = [&](const std::string& table) {
    return replace(oden_toml(), "[gnss]", "[model_uncertainty]\n" + table + "\n[gnss]");
  };
  const std::string unknown = with("parameters = [\"propulsion.pitch\"]\nsigma = [0.1]\n");
  const std::string m = vessel_error(unknown);
  EXPECT_NAMES(m, (dir_ / "vessel.toml").string(), line_of(unknown, "parameters ="),
               "'model_uncertainty.parameters'");
  EXPECT_NE(m.find("propulsion.thrust_deduction"), std::string::npos) << m;  // the known ones
  const std::string two =
      "parameters = [\"propulsion.thrust_deduction\", "
      "\"propulsion.wake_fraction\"]\n";
  EXPECT_NE(vessel_error(with(two + "sigma = [0.1]\n")).find("1 values for 2 parameters"),
            std::string::npos);
  EXPECT_NE(vessel_error(with(two + "sigma = [0.1, 0.1]\ncorrelation = [1, 0.5, 0.4, 1]\n"))
                .find("symmetric"),
            std::string::npos);
  EXPECT_NE(vessel_error(with(two + "sigma = [0.1, 0.1]\ncorrelation = [1, 0.5, 0.5]\n"))
                .find("expected 2 × 2 = 4"),
            std::string::npos);
  EXPECT_NE(vessel_error(with("sigma = [0.1]\n")).find("parameters"), std::string::npos);
}

TEST_F(InputFiles, SeakeepingValuesAndRequiredKeys) {
  const std::string with = replace(
      oden_toml(), "[gnss]", "[seakeeping]\nroll_inertia = 1.6e9\ngm_transverse = -2\n\n[gnss]");
  const std::string m = vessel_error(with);
  EXPECT_NAMES(m, (dir_ / "vessel.toml").string(), line_of(with, "gm_transverse"),
               "'seakeeping.gm_transverse'");
  const std::string missing =
      replace(oden_toml(), "[gnss]", "[seakeeping]\nroll_inertia = 1.6e9\n\n[gnss]");
  EXPECT_NE(vessel_error(missing).find("gm_transverse"), std::string::npos);
}

TEST_F(InputFiles, SpeedLogRoundTripsAndIsCheckedLikeTheOtherTables) {
  // Written only when present (vessel.toml files without a speed log stay as they were), read
  // back to the bit.
  EXPECT_EQ(oden_toml().find("speed_log"), std::string::npos);
  EXPECT_FALSE(parse_vessel_toml_string(oden_toml(), "o.toml").speed_log.present);
  VesselParams v = oden_vessel();
  v.speed_log = {true, "sensors/log 2.csv", Vec3(20.125, -0.3, 8.5)};
  const std::string text = vessel_to_toml(v);
  const VesselParams back = parse_vessel_toml_string(text, "roundtrip.toml");
  EXPECT_EQ(vessel_to_toml(back), text);
  ASSERT_TRUE(back.speed_log.present);
  EXPECT_EQ(back.speed_log.file, fs::path("sensors/log 2.csv"));
  EXPECT_EQ(back.speed_log.lever_arm_b, v.speed_log.lever_arm_b);
  // `file` has its default; `lever_arm` is required.
  const std::string bare =
      replace(oden_toml(), "\n[[imu]]", "\n[speed_log]\nlever_arm = [20, 0, 8.5]\n\n[[imu]]");
  const VesselParams d = parse_vessel_toml_string(bare, "bare.toml");
  EXPECT_EQ(d.speed_log.file, fs::path("sensors/speed_log.csv"));
  const std::string missing =
      replace(oden_toml(), "\n[[imu]]", "\n[speed_log]\nfile = \"log.csv\"\n\n[[imu]]");
  EXPECT_NE(vessel_error(missing).find("'speed_log.lever_arm'"), std::string::npos)
      << vessel_error(missing);
  // A bad key or value: the file, the line and the dotted key.
  const std::string unknown = replace(
      oden_toml(), "\n[[imu]]", "\n[speed_log]\nlever_arm = [20, 0, 8.5]\nrate = 1\n\n[[imu]]");
  EXPECT_NAMES(vessel_error(unknown), (dir_ / "vessel.toml").string(), line_of(unknown, "rate ="),
               "'speed_log.rate'");
  const std::string short_arm =
      replace(oden_toml(), "\n[[imu]]", "\n[speed_log]\nlever_arm = [20, 0]\n\n[[imu]]");
  EXPECT_NAMES(vessel_error(short_arm), (dir_ / "vessel.toml").string(),
               line_of(short_arm, "lever_arm = [20, 0]"), "speed_log.lever_arm");
  const std::string empty = replace(
      oden_toml(), "\n[[imu]]", "\n[speed_log]\nfile = \"\"\nlever_arm = [20, 0, 8.5]\n\n[[imu]]");
  EXPECT_NAMES(vessel_error(empty), (dir_ / "vessel.toml").string(), line_of(empty, "file = \"\""),
               "'speed_log.file'");
}

// ---- CSV ------------------------------------------------------------------------------------

TEST_F(InputFiles, CsvMissingColumn) {
  const std::string m = csv_error("# comment\nt,fx\n0,1\n");
  EXPECT_NAMES(m, (dir_ / "imu1.csv").string(), 2, "'fy'");
}

TEST_F(InputFiles, CsvNaN) {
  const std::string m = csv_error("t,fx,fy\n0,1,2\n0.01,nan,2\n");
  EXPECT_NAMES(m, (dir_ / "imu1.csv").string(), 3, "'fx'");
  EXPECT_NAMES(csv_error("t,fx,fy\n0,1,inf\n"), (dir_ / "imu1.csv").string(), 2, "'fy'");
}

TEST_F(InputFiles, CsvNotANumber) {
  const std::string m = csv_error("t,fx,fy\n0,1,2\n0.01,1,2x\n");
  EXPECT_NAMES(m, (dir_ / "imu1.csv").string(), 3, "'fy'");
  EXPECT_NE(m.find("2x"), std::string::npos) << m;
  EXPECT_NAMES(csv_error("t,fx,fy\n0,,2\n"), (dir_ / "imu1.csv").string(), 2, "'fx'");
}

TEST_F(InputFiles, CsvShortRow) {
  const std::string m = csv_error("t,fx,fy\n0,1,2\n0.01,1\n");
  EXPECT_NAMES(m, (dir_ / "imu1.csv").string(), 3, "'fy'");
}

TEST_F(InputFiles, CsvTimeNotIncreasing) {
  const std::string m = csv_error("t,fx,fy\n0,1,2\n0.01,1,2\n0.01,1,2\n");
  EXPECT_NAMES(m, (dir_ / "imu1.csv").string(), 4, "'t'");
  EXPECT_NAMES(csv_error("t,fx,fy\n0,1,2\n-1,1,2\n"), (dir_ / "imu1.csv").string(), 3, "'t'");
}

TEST_F(InputFiles, CsvExtraColumnsAndCommentsAreFine) {
  EXPECT_EQ(csv_error("# made by hand\n\nfy,x,t,fx\n2,9,0,1\n# gap\n2,9,0.5,1\n"), "");
}

TEST_F(InputFiles, CsvMissingFile) {
  try {
    CsvReader r(dir_ / "nope.csv", {"t"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace iceload
