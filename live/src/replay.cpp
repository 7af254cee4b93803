#include "iceload/live/replay.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include "iceload/ingest/nmea_import.hpp"
#include "iceload/live/net.hpp"
#include "iceload/nmea/format.hpp"
#include "iceload/rundir/atomic.hpp"
#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/utc.hpp"

namespace iceload::live {

namespace fs = std::filesystem;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDefaultUtcStart = 946684800.0;  // 2000-01-01T00:00:00Z
constexpr size_t kBatchBytes = 32768;             // per send() when nothing waits

double seconds_of_day(double unix_s) {
  return unix_s - 86400.0 * std::floor(unix_s / 86400.0);
}

// The run directory's streams, each a CSV reader with its next row pending.
struct Input {
  std::unique_ptr<CsvReader> reader;
  bool ok = false;
  enum Kind { gnss, heading, wind, propulsion, speed_log, imu } kind = gnss;
  int imu_number = 0;  // 1-based, for IMU files
  long seq = 0;
  int fix_quality = -1, hdop = -1;  // gnss.csv's optional columns (value index)
};
}  // namespace

double replay_utc_start(const fs::path& run_dir) {
  return rundir::read_utc_start(run_dir / rundir::kUtcStartFile).value_or(kDefaultUtcStart);
}

ReplaySummary replay_run(const fs::path& run_dir, const VesselParams& vessel, const Endpoint& to,
                         const ReplayOptions& options,
                         const std::function<void(double)>& on_progress) {
  if (options.max && to.kind != Endpoint::Kind::tcp)
    throw InputError(fmt::format("--max needs a TCP receiver (tcp://HOST:PORT), not {}", to.url));
  if (!(options.speed > 0.0))
    throw InputError(fmt::format("--speed {}: must be positive", options.speed));
  ReplaySummary sum;
  sum.utc_start = options.utc_start.value_or(replay_utc_start(run_dir));
  const ingest::ImportConfig config;  // the import's defaults: shafts 1 (stbd) and 2, P/D 1.0

  // open every stream (values may be NaN: a faulty log is played as it is)
  CsvOptions csv;
  csv.allow_nan = true;
  std::vector<Input> in;
  auto open = [&](const fs::path& file, std::vector<std::string> columns, Input::Kind kind,
                  int imu = 0) {
    if (!fs::exists(file)) throw InputError(fmt::format("{}: file not found", file.string()));
    Input i;
    if (kind == Input::gnss) {
      const std::vector<std::string> header = csv_header(file);
      for (const std::string& c : rundir::gnss_quality_columns()) {
        if (std::find(header.begin(), header.end(), c) == header.end()) continue;
        (c == "hdop" ? i.hdop : i.fix_quality) = static_cast<int>(columns.size());
        columns.push_back(c);
      }
    }
    i.reader = std::make_unique<CsvReader>(file, columns, csv);
    i.kind = kind;
    i.imu_number = imu;
    i.ok = i.reader->next();
    in.push_back(std::move(i));
  };
  open(run_dir / rundir::kGnssFile, rundir::gnss_columns(), Input::gnss);
  open(run_dir / rundir::kHeadingFile, rundir::heading_columns(), Input::heading);
  open(run_dir / rundir::kWindFile, rundir::wind_columns(), Input::wind);
  open(run_dir / rundir::kPropulsionFile, rundir::propulsion_columns(), Input::propulsion);
  if (vessel.speed_log.present)
    open(run_dir / vessel.speed_log.file, rundir::speed_log_columns(), Input::speed_log);
  for (size_t k = 0; k < vessel.imus.size(); ++k)
    open(run_dir / vessel.imus[k].file, rundir::imu_columns(), Input::imu, int(k) + 1);

  // the record: what is sent, as it is sent
  std::optional<rundir::AtomicDir> record;
  std::optional<std::ofstream> nav;
  std::vector<std::unique_ptr<CsvWriter>> imu_files;
  if (!options.record_dir.empty()) {
    record.emplace(options.record_dir);
    nav.emplace(record->tmp_path() / "nav.nmea", std::ios::binary);
    for (size_t k = 0; k < vessel.imus.size(); ++k)
      imu_files.push_back(std::make_unique<CsvWriter>(
          record->tmp_path() / fmt::format("imu{}.csv", k + 1), rundir::imu_columns(),
          fmt::format("iceload replay {}: IMU {}, t in UTC Unix s", run_dir.string(), k + 1)));
  }

  Sender sender(to, true, options.connect_timeout);
  const auto wall0 = Clock::now();
  double t_first = kInf, last_progress = 0.0, last_zda = -kInf;
  std::string batch;
  double batch_due = -kInf;
  auto flush = [&] {
    if (batch.empty()) return;
    if (!options.max) {
      const auto due = wall0 + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(batch_due));
      std::this_thread::sleep_until(due);
    }
    if (!sender.send(batch)) ++sum.dropped;
    ++sum.sends;
    batch.clear();
  };
  auto nmea_line = [&](double t_unix, const std::string& sentence) {
    const std::string line = format_stamp(t_unix) + " " + sentence + "\n";
    batch += line;
    if (nav) *nav << line;
    ++sum.nmea_lines;
  };

  try {
    while (true) {
      // the earliest pending row; at one time the NMEA streams before the IMUs
      Input* next = nullptr;
      for (Input& i : in)
        if (i.ok && (!next || i.reader->time() < next->reader->time())) next = &i;
      if (!next) break;
      const double t = next->reader->time();
      if (t_first == kInf) t_first = t;
      if (options.duration >= 0.0 && t - t_first > options.duration) break;
      const double due = (t - t_first) / options.speed;
      // a new time: what is batched goes first (when it is due, or when the batch is large)
      if (!batch.empty() && (due != batch_due || (options.max && batch.size() > kBatchBytes)))
        flush();
      batch_due = due;
      const double t_unix = round_stamp(sum.utc_start + t);
      const auto v = next->reader->values();
      switch (next->kind) {
        case Input::gnss: {
          nmea::Gga g;
          g.utc = seconds_of_day(t_unix);
          g.lat_deg = v[1], g.lon_deg = v[2], g.alt_msl = v[3], g.geoid_separation = 0.0;
          g.quality = next->fix_quality >= 0 && std::isfinite(v[size_t(next->fix_quality)])
                          ? static_cast<int>(v[size_t(next->fix_quality)])
                          : 1;
          if (next->hdop >= 0) g.hdop = v[size_t(next->hdop)];
          nmea_line(t_unix, nmea::format_gga("GP", g));
          if (std::floor(t_unix) != last_zda) {
            last_zda = std::floor(t_unix);
            nmea_line(t_unix,
                      nmea::format_zda("GP", nmea::civil_date(t_unix), seconds_of_day(t_unix)));
          }
          break;
        }
        case Input::heading:
          nmea_line(t_unix, nmea::format_hdt("HE", v[1]));
          break;
        case Input::wind:
          nmea_line(t_unix, nmea::format_mwv("WI", v[2], v[1]));
          break;
        case Input::propulsion: {
          // rpm_port, rpm_stbd, pd_port, pd_stbd, rudder_port, rudder_stbd; iceload's rpm is
          // positive ahead, NMEA's clockwise: a left-handed (port, outward turning) screw's sign
          // flips (ImportConfig)
          const double stbd_sign = config.starboard_right_handed ? 1.0 : -1.0;
          const double port_sign = config.port_right_handed ? 1.0 : -1.0;
          nmea_line(t_unix,
                    nmea::format_rsa("RC", v[6] / config.rudder_scale, v[5] / config.rudder_scale));
          nmea_line(t_unix, nmea::format_rpm("RC", config.shaft_starboard, stbd_sign * v[2],
                                             100.0 * v[4] / config.max_pitch_ratio));
          nmea_line(t_unix, nmea::format_rpm("RC", config.shaft_port, port_sign * v[1],
                                             100.0 * v[3] / config.max_pitch_ratio));
          break;
        }
        case Input::speed_log:
          nmea_line(t_unix, nmea::format_vbw("VD", v[1], v[2]));
          break;
        case Input::imu: {
          ImuLine line;
          line.imu = next->imu_number;
          line.seq = static_cast<std::uint64_t>(next->seq++);
          line.t = t_unix;
          for (size_t c = 0; c < 6; ++c)
            line.values[c] = v[1 + c];
          batch += format_imu_line(line) + "\n";
          ++sum.imu_lines;
          if (!imu_files.empty()) {
            std::array<double, 7> row{t_unix};
            std::copy(line.values.begin(), line.values.end(), row.begin() + 1);
            imu_files[size_t(next->imu_number - 1)]->row(row);
          }
          break;
        }
      }
      sum.log_seconds = t - t_first;
      next->ok = next->reader->next();
      if (on_progress) {
        const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
        if (wall - last_progress >= 1.0) {
          last_progress = wall;
          on_progress(sum.log_seconds);
        }
      }
    }
    flush();
  } catch (...) {
    // what was sent before the failure is still a true record of it
    if (record) {
      nav->close();
      for (auto& f : imu_files)
        f->commit();
      record->commit();
    }
    throw;
  }
  if (record) {
    nav->close();
    if (!*nav) throw InputError(fmt::format("{}: write failed", options.record_dir.string()));
    for (auto& f : imu_files)
      f->commit();
    record->commit();
  }
  sum.dropped = sender.dropped();
  sum.wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  return sum;
}

}  // namespace iceload::live
