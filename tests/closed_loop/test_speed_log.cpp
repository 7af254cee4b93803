// The speed log in the aided pipeline: the current measured against the GNSS-aided velocity, and
// a GNSS outage bridged by the log (simulate → estimate; 200 s of open water in a current).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "iceload/estimator/run_log.hpp"
#include "iceload/rundir/table.hpp"
#include "iceload/scenarios/closed_loop.hpp"
#include "support/cli.hpp"

namespace iceload::scenarios {
namespace {

namespace fs = std::filesystem;

constexpr const char* kScenario = R"(
[scenario]
name = "speed_log_current"
[run]
duration = 200.0
seed = 77
initial_speed = 6.0
initial_heading = 0.0
[[autopilot.command]]
t = 0.0
speed = 6.0
heading = 0.0
[truth.current]
speed = 0.5
direction_to = 45.0
[sensors]
grade = "mems"
speed_log = true
[estimator]
pipeline = "aided"
calibration = "none"
[score]
skip = 60.0
)";

// The estimate's u against the truth's over [from, to): RMS, m/s.
double surge_velocity_rms(const fs::path& dir, const fs::path& estimate, double from, double to) {
  const rundir::Table e = rundir::read_table(estimate, {"t", "u"});
  const rundir::Table m = rundir::read_table(dir / "truth/motion.csv", {"t", "u"});
  double ss = 0.0, n = 0.0;
  size_t j = 0;
  for (size_t i = 0; i < e.at("t").size(); ++i) {
    const double t = e.at("t")[i];
    if (t < from || t >= to) continue;
    while (j + 1 < m.at("t").size() && m.at("t")[j + 1] <= t)
      ++j;
    const double d = e.at("u")[i] - m.at("u")[j];
    ss += d * d;
    n += 1.0;
  }
  return std::sqrt(ss / n);
}

TEST(SpeedLog, MeasuresTheCurrentAndBridgesAGnssOutage) {
  const fs::path dir = test::fresh_dir("speed_log_current");
  const Scenario s = parse_scenario_text(kScenario, "speed_log_current.toml");
  run_closed_loop(s, dir);
  // The current (0.5 m/s setting 45°: 0.354 north, 0.354 east) at the end of the log.
  // Measured 0.33 / 0.355 m/s on the longer transit; the log's scale error (0.5 %, 0.03 m/s at
  // 6 m/s along the hull, north here) bounds what the mean can reach: 0.05 m/s.
  const rundir::Table e = rundir::read_table(dir / "estimate.csv", {"t", "current_n", "current_e"});
  EXPECT_NEAR(e.at("current_n").back(), 0.5 * std::sqrt(0.5), 0.05);
  EXPECT_NEAR(e.at("current_e").back(), 0.5 * std::sqrt(0.5), 0.05);

  // A 60 s GNSS outage (120–180 s): the rows are cut from the log.
  std::istringstream in(test::read_file(dir / "sensors/gnss.csv"));
  std::string line, out;
  while (std::getline(in, line)) {
    const bool data = !line.empty() && line[0] != '#' && line[0] != 't';
    if (data) {
      const double t = std::stod(line.substr(0, line.find(',')));
      if (t >= 120.0 && t < 180.0) continue;
    }
    out += line + "\n";
  }
  test::write_file(dir / "sensors/gnss.csv", out);
  // Two glitches of the log inside the outage: a wild reading and a 3 m/s jump.
  {
    std::istringstream log(test::read_file(dir / "sensors/speed_log.csv"));
    std::string glitched;
    while (std::getline(log, line)) {
      const bool data = !line.empty() && line[0] != '#' && line[0] != 't';
      if (data) {
        const double t = std::stod(line.substr(0, line.find(',')));
        if (std::abs(t - 140.0) < 0.5) line = line.substr(0, line.find(',')) + ",1e6,-3e5";
        if (std::abs(t - 150.0) < 0.5) line = line.substr(0, line.find(',')) + ",9.0,0.0";
      }
      glitched += line + "\n";
    }
    test::write_file(dir / "sensors/speed_log.csv", glitched);
  }
  const VesselParams with_log = parse_vessel_toml(dir / "vessel.toml");
  VesselParams without = with_log;
  without.speed_log.present = false;
  EstimateRequest request;
  request.pipeline = PipelineKind::aided;
  std::vector<std::string> events;
  request.on_event = [&](double t, const std::string& m) {
    std::printf("event: %.2f %s\n", t, m.c_str());
    events.push_back(m);
  };
  estimate_run_directory(dir, with_log, request, dir / "with_log.csv");
  // Both glitches dropped and told (the first, then the count stays below 10).
  bool told = false;
  for (const std::string& m : events)
    told = told || m.find("speed log reading") != std::string::npos;
  EXPECT_TRUE(told);
  request.on_event = {};
  estimate_run_directory(dir, without, request, dir / "without_log.csv");
  const double rms_with = surge_velocity_rms(dir, dir / "with_log.csv", 120.0, 180.0);
  const double rms_without = surge_velocity_rms(dir, dir / "without_log.csv", 120.0, 180.0);
  std::printf("surge velocity RMS over the outage: with the speed log %.3f m/s, without %.3f\n",
              rms_with, rms_without);
  // Measured here 0.017 m/s with the log, 0.134 without (in ice on the transit: 0.008 and
  // 0.264). Bounds: the log's 1σ (0.02 m/s noise, 0.03 m/s scale error) with the current's
  // error; the free INS at least 4 times worse (measured 7.9 times).
  EXPECT_LT(rms_with, 0.05);
  EXPECT_GT(rms_without, 4.0 * rms_with);
  if (!std::getenv("ICELOAD_KEEP")) fs::remove_all(dir);
}

}  // namespace
}  // namespace iceload::scenarios
