// `iceload import nmea`: a synthetic run directory written out as a ship's NMEA 0183 log (its own
// NMEA writer here) and IMU files in UTC, 30 s before midnight, imported back. With logger stamps
// every stream comes back to the NMEA fields' rounding; without, the time base is GGA/RMC's UTC
// across midnight and the untimed sentences fall between their neighbours. The estimate of the
// imported run is that of the original. Bad logs are refused naming file and reason.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "iceload/ingest/nmea_import.hpp"
#include "iceload/nmea/sentence.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/table.hpp"
#include "iceload/rundir/utc.hpp"
#include "support/cli.hpp"
#include "support/synthetic_run.hpp"

namespace iceload::ingest {
namespace {

namespace fs = std::filesystem;
using rundir::read_table;
using rundir::Table;

// 2015-08-20T23:59:30Z: midnight 30 s into the run
constexpr double kUtcStart = 1440115170.0;

std::string sentence(const std::string& body) {
  return fmt::format("${}*{:02X}", body, nmea::checksum(body));
}
std::string hhmmss(double unix) {
  const double s = std::fmod(unix, 86400.0);
  const int h = int(s / 3600.0), m = int(std::fmod(s, 3600.0) / 60.0);
  return fmt::format("{:02}{:02}{:06.3f}", h, m, std::fmod(s, 60.0));
}
std::string ddmmyy(double unix) {
  const std::string iso = rundir::iso8601_utc(unix);  // YYYY-MM-DD...
  return fmt::format("{}{}{}", iso.substr(8, 2), iso.substr(5, 2), iso.substr(2, 2));
}
std::string latlon(double deg, int width, char pos, char neg) {
  const double a = std::abs(deg);
  const double d = std::floor(a), m = (a - d) * 60.0;
  return fmt::format("{:0{}.0f}{:010.7f},{}", d, width, m, deg < 0 ? neg : pos);
}

struct Timed {
  double t;  // run time, s
  int order;
  std::string line;
};

// The run directory's streams as NMEA lines in time order (GGA, RMC; HDT; MWV; RPM × 2, RSA),
// with an ISO 8601 logger stamp when `stamps`.
std::vector<std::string> as_nmea(const fs::path& run, bool stamps) {
  std::vector<Timed> out;
  const Table g = read_table(run / rundir::kGnssFile, rundir::gnss_columns());
  for (size_t i = 0; i < g.rows(); ++i) {
    const double u = kUtcStart + g.at("t")[i];
    out.push_back({g.at("t")[i], 0,
                   sentence(fmt::format("GPGGA,{},{},{},1,12,0.9,{:.3f},M,0.0,M,,", hhmmss(u),
                                        latlon(g.at("lat")[i], 2, 'N', 'S'),
                                        latlon(g.at("lon")[i], 3, 'E', 'W'), g.at("alt")[i]))});
    out.push_back({g.at("t")[i], 1,
                   sentence(fmt::format("GPRMC,{},A,{},{},12.0,45.0,{},,", hhmmss(u),
                                        latlon(g.at("lat")[i], 2, 'N', 'S'),
                                        latlon(g.at("lon")[i], 3, 'E', 'W'), ddmmyy(u)))});
  }
  const Table h = read_table(run / rundir::kHeadingFile, rundir::heading_columns());
  for (size_t i = 0; i < h.rows(); ++i)
    out.push_back({h.at("t")[i], 2, sentence(fmt::format("HEHDT,{:.4f},T", h.at("heading")[i]))});
  const Table w = read_table(run / rundir::kWindFile, rundir::wind_columns());
  for (size_t i = 0; i < w.rows(); ++i) {
    out.push_back(
        {w.at("t")[i], 3,
         sentence(fmt::format("WIMWV,{:.3f},R,{:.4f},M,A", w.at("angle")[i], w.at("speed")[i]))});
  }
  const Table p = read_table(run / rundir::kPropulsionFile, rundir::propulsion_columns());
  for (size_t i = 0; i < p.rows(); ++i) {
    const double t = p.at("t")[i];
    // the rudder first, then both shafts (the row is made at the second); starboard right-handed
    // (+ ahead), port left-handed (− ahead); pitch in % of P/D 1.2
    out.push_back({t, 4,
                   sentence(fmt::format("IIRSA,{:.3f},A,{:.3f},A", p.at("rudder_stbd")[i],
                                        p.at("rudder_port")[i]))});
    out.push_back({t, 5,
                   sentence(fmt::format("RCRPM,S,1,{:.3f},{:.4f},A", p.at("rpm_stbd")[i],
                                        100.0 * p.at("pd_stbd")[i] / 1.2))});
    out.push_back({t, 6,
                   sentence(fmt::format("RCRPM,S,2,{:.3f},{:.4f},A", -p.at("rpm_port")[i],
                                        100.0 * p.at("pd_port")[i] / 1.2))});
  }
  std::stable_sort(out.begin(), out.end(), [](const Timed& a, const Timed& b) {
    return a.t != b.t ? a.t < b.t : a.order < b.order;
  });
  std::vector<std::string> lines;
  for (const Timed& x : out)
    lines.push_back(stamps ? rundir::iso8601_utc(kUtcStart + x.t) + " " + x.line : x.line);
  return lines;
}

// An IMU file as a separate logger writes it: its stamps t' = t0 + (t − t0) · scale + offset.
fs::path shifted_imu(const fs::path& file, double offset, double scale, const fs::path& out) {
  const Table t = read_table(file, rundir::imu_columns());
  CsvWriter w(out, rundir::imu_columns());
  const double t0 = t.at("t").front();
  for (size_t i = 0; i < t.rows(); ++i) {
    std::vector<double> row;
    for (const std::string& c : rundir::imu_columns())
      row.push_back(t.at(c)[i]);
    row[0] = t0 + (row[0] - t0) * scale + offset;
    w.row(row);
  }
  w.commit();
  return out;
}

class NmeaImport : public ::testing::Test {
 protected:
  void SetUp() override {
    original_ = test::fresh_dir("original");
    test::SyntheticOptions so;
    so.duration = 60.0;
    so.sigma_accel = 0.01;
    so.sigma_gnss = 0.5;
    const test::AnalyticTrajectory traj;
    test::SyntheticRun(traj, oden_vessel(), so).write_run_dir(original_);
    // IMU files in UTC Unix seconds
    const VesselParams v = parse_vessel_toml(original_ / rundir::kVesselFile);
    for (size_t k = 0; k < v.imus.size(); ++k) {
      const Table t = read_table(original_ / v.imus[k].file, rundir::imu_columns());
      const fs::path f = original_ / fmt::format("utc_imu{}.csv", k + 1);
      CsvWriter w(f, rundir::imu_columns());
      for (size_t i = 0; i < t.rows(); ++i) {
        std::vector<double> row;
        for (const std::string& c : rundir::imu_columns())
          row.push_back(t.at(c)[i]);
        row[0] += kUtcStart;
        w.row(row);
      }
      w.commit();
      imus_.push_back(f);
    }
    std::ofstream(original_ / "import.toml") << "[shafts]\nmax_pitch_ratio = 1.2\n";
  }
  void TearDown() override { fs::remove_all(original_); }

  ImportRequest request(bool stamps, const std::string& name) {
    const fs::path log = original_ / (name + ".nmea");
    std::ofstream out(log);
    for (const std::string& l : as_nmea(original_, stamps))
      out << l << "\r\n";
    ImportRequest rq;
    rq.nmea_logs = {log};
    rq.imu_files = imus_;
    rq.vessel_file = original_ / rundir::kVesselFile;
    rq.run_dir = original_ / name;
    rq.config = parse_import_config(original_ / "import.toml");
    return rq;
  }

  fs::path original_;
  std::vector<fs::path> imus_;
};

// Every imported column against the original's (t = 0 is the first sample of any stream: the
// original's first GNSS fix, at 0 as its own t = 0).
void expect_same(const fs::path& a, const fs::path& b, const std::vector<std::string>& columns,
                 const std::vector<double>& tol, double t_tol) {
  const Table x = read_table(a, columns), y = read_table(b, columns);
  ASSERT_EQ(x.rows(), y.rows()) << b;
  for (size_t i = 0; i < x.rows(); ++i) {
    EXPECT_NEAR(y.at("t")[i], x.at("t")[i], t_tol) << b << " row " << i;
    for (size_t c = 1; c < columns.size(); ++c)
      EXPECT_NEAR(y.at(columns[c])[i], x.at(columns[c])[i], tol[c - 1])
          << b << " " << columns[c] << " row " << i;
  }
}

TEST_F(NmeaImport, LoggerStampedLogComesBackToTheFieldsRounding) {
  const ImportRequest rq = request(true, "stamped");
  const ImportSummary s = import_nmea(rq);
  for (const std::string& l : s.lines())
    fmt::print("{}\n", l);
  EXPECT_TRUE(s.logger_stamps);
  EXPECT_NEAR(s.utc_start, kUtcStart, 1e-6);
  EXPECT_EQ(rundir::read_utc_start(rq.run_dir / rundir::kUtcStartFile), s.utc_start);
  EXPECT_EQ(s.sentences.at("GGA"), 60);
  EXPECT_EQ(s.sentences.at("HDT"), 600);
  EXPECT_TRUE(s.skipped.empty());
  // stamps to the millisecond; 1e-7 minutes of arc (0.2 mm); NMEA's decimals
  expect_same(original_ / rundir::kGnssFile, rq.run_dir / rundir::kGnssFile,
              {"t", "lat", "lon", "alt"}, {2e-9, 5e-9, 5e-4}, 1e-3);
  expect_same(original_ / rundir::kHeadingFile, rq.run_dir / rundir::kHeadingFile, {"t", "heading"},
              {5e-5}, 1e-3);
  expect_same(original_ / rundir::kWindFile, rq.run_dir / rundir::kWindFile,
              {"t", "speed", "angle"}, {5e-5, 5e-4}, 1e-3);
  expect_same(original_ / rundir::kPropulsionFile, rq.run_dir / rundir::kPropulsionFile,
              rundir::propulsion_columns(), {5e-4, 5e-4, 1e-6, 1e-6, 5e-4, 5e-4}, 1e-3);
  const VesselParams v = parse_vessel_toml(original_ / rundir::kVesselFile);
  expect_same(original_ / v.imus[2].file, rq.run_dir / v.imus[2].file, rundir::imu_columns(),
              {1e-12, 1e-12, 1e-12, 1e-12, 1e-12, 1e-12}, 1e-6);

  // the estimate of the imported run is the original's, to the rounding
  for (const char* run : {"", "stamped"}) {
    const test::CliResult r =
        test::run_cli(fmt::format("estimate -q {}", (original_ / run).string()));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const Table e0 = read_table(original_ / rundir::kEstimateFile, {"t", "ice_X", "ice_N"});
  const Table e1 = read_table(rq.run_dir / rundir::kEstimateFile, {"t", "ice_X", "ice_N"});
  auto mean = [](const std::vector<double>& values) {
    double sum = 0.0;
    for (double x : values)
      sum += x;
    return sum / double(values.size());
  };
  fmt::print("mean ice X: original {:.1f} kN, imported {:.1f} kN\n", mean(e0.at("ice_X")) / 1e3,
             mean(e1.at("ice_X")) / 1e3);
  EXPECT_NEAR(mean(e1.at("ice_X")), mean(e0.at("ice_X")), 0.01 * std::abs(mean(e0.at("ice_X"))));
  // the imported run's estimates carry the UTC, causal and smoothed; the original's do not
  EXPECT_FALSE(read_table(original_ / rundir::kEstimateFile, {"t"}, {"utc"}).find("utc"));
  for (const char* how : {"", " --pipeline aided --smooth"}) {
    ASSERT_EQ(test::run_cli(fmt::format("estimate -q {}{}", rq.run_dir.string(), how)).status, 0);
    const Table u = read_table(rq.run_dir / rundir::kEstimateFile, {"t", "utc"});
    for (size_t i = 0; i < u.rows(); i += 97)
      EXPECT_NEAR(u.at("utc")[i] - u.at("t")[i], s.utc_start, 1e-6) << how << " row " << i;
  }
}

TEST_F(NmeaImport, UnstampedLogCrossesMidnightOnRmcDates) {
  const ImportRequest rq = request(false, "unstamped");
  const ImportSummary s = import_nmea(rq);
  for (const std::string& l : s.lines())
    fmt::print("{}\n", l);
  EXPECT_FALSE(s.logger_stamps);
  ASSERT_FALSE(s.notes.empty());
  // GGA and RMC's UTC are exact: the fixes come back at their times, across midnight
  expect_same(original_ / rundir::kGnssFile, rq.run_dir / rundir::kGnssFile,
              {"t", "lat", "lon", "alt"}, {2e-9, 5e-9, 5e-4}, 1e-3);
  // untimed headings fall between their fixes: within a second of their true time, increasing
  const Table h0 = read_table(original_ / rundir::kHeadingFile, rundir::heading_columns());
  const Table h1 = read_table(rq.run_dir / rundir::kHeadingFile, rundir::heading_columns());
  // the ten after the last fix (59.0–59.9 s) have no timed neighbour after them: dropped
  ASSERT_EQ(h1.rows(), h0.rows() - 10);
  for (size_t i = 0; i < h1.rows(); ++i) {
    EXPECT_NEAR(h1.at("t")[i], h0.at("t")[i], 1.0) << i;
    if (i > 0) {
      EXPECT_GT(h1.at("t")[i], h1.at("t")[i - 1]) << i;
    }
    EXPECT_NEAR(h1.at("heading")[i], h0.at("heading")[i], 5e-5) << i;
  }
  // across midnight: the fix after it is one second after the fix before it, not a day before
  EXPECT_NE(s.notes.front().find("midnight crossed at"), std::string::npos);
  // 10 headings, a wind, a rudder and two shafts after the last fix
  EXPECT_EQ(s.skipped.at("untimed (before the first or after the last timed sentence)"), 14);
}

TEST_F(NmeaImport, BadLogsAreRefusedOrCounted) {
  // counted: a bad checksum, an unknown sentence, a status V, a talker not configured
  ImportRequest rq = request(true, "counted");
  {
    std::ofstream out(rq.nmea_logs[0], std::ios::app);
    out << rundir::iso8601_utc(kUtcStart + 59.5) << " $HEHDT,274.07,T*03\n"
        << rundir::iso8601_utc(kUtcStart + 59.6) << " " << sentence("GPXXX,1") << "\n"
        << rundir::iso8601_utc(kUtcStart + 59.7) << " " << sentence("WIMWV,10.0,R,5.0,M,V") << "\n";
  }
  const ImportSummary s = import_nmea(rq);
  EXPECT_EQ(s.skipped.at("bad checksum"), 1);
  EXPECT_EQ(s.skipped.at("unknown sentence"), 1);
  EXPECT_EQ(s.skipped.at("status V (invalid)"), 1);

  // refused: an IMU logger at another rate, naming the file, both rates and the offset
  ImportRequest off = request(true, "off_rate");
  off.imu_files[1] = shifted_imu(imus_[1], 0.004, 1.01, original_ / "fast.csv");
  try {
    import_nmea(off);
    ADD_FAILURE() << "an IMU at 1 % another rate was imported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fast.csv: not on"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("99.01 Hz against 100.00 Hz"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(off.run_dir));
  EXPECT_FALSE(fs::exists(off.run_dir.string() + ".tmp"));

  // refused: no stamps and no date
  ImportRequest undated = request(false, "undated");
  {
    std::vector<std::string> keep;
    std::ifstream in(undated.nmea_logs[0]);
    for (std::string l; std::getline(in, l);)
      if (l.find("RMC") == std::string::npos) keep.push_back(l);
    in.close();
    std::ofstream out(undated.nmea_logs[0]);
    for (const std::string& l : keep)
      out << l << "\n";
  }
  try {
    import_nmea(undated);
    ADD_FAILURE() << "a log without dates was imported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no dated sentence"), std::string::npos) << e.what();
  }
}

// An IMU from a separate logger, its clock 4 ms late: resampled onto IMU 1's epochs (the first,
// before its first stamp, dropped); the estimate is the original's to 0.1 % (measured: −500.05
// and −500.09 kN, 0.008 %; the interpolation blends neighbouring samples' noise).
TEST_F(NmeaImport, ImuFromASeparateLoggerIsAligned) {
  ImportRequest rq = request(true, "aligned");
  rq.imu_files[1] = shifted_imu(imus_[1], 0.004, 1.0, original_ / "late.csv");
  const ImportSummary s = import_nmea(rq);
  ASSERT_FALSE(s.notes.empty());
  EXPECT_NE(s.notes.back().find("late.csv: aligned onto"), std::string::npos) << s.notes.back();
  EXPECT_NE(s.notes.back().find("median offset 0.004000 s); 1 epochs outside its span dropped"),
            std::string::npos)
      << s.notes.back();
  EXPECT_EQ(s.imu_epochs, 5999);
  for (const char* run : {"", "aligned"})
    ASSERT_EQ(test::run_cli(fmt::format("estimate -q {}", (original_ / run).string())).status, 0);
  auto mean_x = [](const fs::path& f) {
    const Table e = read_table(f, {"t", "ice_X"});
    double sum = 0.0;
    for (double x : e.at("ice_X"))
      sum += x;
    return sum / double(e.rows());
  };
  const double m0 = mean_x(original_ / rundir::kEstimateFile);
  const double m1 = mean_x(rq.run_dir / rundir::kEstimateFile);
  fmt::print("mean ice X: original {:.2f} kN, IMU 2 aligned {:.2f} kN\n", m0 / 1e3, m1 / 1e3);
  EXPECT_NEAR(m1, m0, 0.001 * std::abs(m0));
}

TEST_F(NmeaImport, CommandLine) {
  const ImportRequest rq = request(true, "cli");
  std::string args = fmt::format("import nmea {} --vessel {} -o {} --config {} --imu",
                                 rq.nmea_logs[0].string(), rq.vessel_file.string(),
                                 rq.run_dir.string(), (original_ / "import.toml").string());
  for (const fs::path& f : imus_)
    args += fmt::format(" {}", f.string());
  const test::CliResult r = test::run_cli(args);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("t = 0 at 2015-08-20T23:59:30.000Z"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sentences used: GGA 60, HDT 600"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(rq.run_dir / rundir::kGnssFile));
  // a config key that does not exist: refused naming it
  std::ofstream(original_ / "bad.toml") << "[shafts]\nstarbord = 1\n";
  const test::CliResult bad = test::run_cli(
      fmt::format("import nmea {} --vessel {} -o {} --config {} --imu {}", rq.nmea_logs[0].string(),
                  rq.vessel_file.string(), (original_ / "bad").string(),
                  (original_ / "bad.toml").string(), imus_[0].string()));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("starbord"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace iceload::ingest
