#include "iceload/ingest/nmea_import.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

#include "iceload/estimator/toml_reader.hpp"
#include "iceload/ingest/nav_decoder.hpp"
#include "iceload/nmea/sentence.hpp"
#include "iceload/rundir/atomic.hpp"
#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/utc.hpp"

namespace iceload::ingest {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One sentence of the logs, where it was, and its UTC once the time base is known.
struct Record {
  size_t file = 0;
  int line = 0;
  std::optional<double> stamp;  // logger stamp, Unix s
  nmea::Sentence sentence;
  double t_unix = kNaN;
};

// The UTC of the day a sentence carries, if any.
double utc_of(const nmea::Sentence& s) {
  if (const auto* g = std::get_if<nmea::Gga>(&s.data)) return g->utc;
  if (const auto* r = std::get_if<nmea::Rmc>(&s.data)) return r->utc;
  if (const auto* z = std::get_if<nmea::Zda>(&s.data)) return z->utc;
  if (const auto* g = std::get_if<nmea::Gst>(&s.data)) return g->utc;
  return kNaN;
}
std::optional<nmea::Date> date_of(const nmea::Sentence& s) {
  if (const auto* r = std::get_if<nmea::Rmc>(&s.data)) return r->date;
  if (const auto* z = std::get_if<nmea::Zda>(&s.data)) return z->date;
  return std::nullopt;
}

// Reads every line of every log: the sentences kept, the rest counted by reason.
std::vector<Record> read_logs(const ImportRequest& rq, ImportSummary& sum) {
  std::vector<Record> out;
  for (size_t f = 0; f < rq.nmea_logs.size(); ++f) {
    std::ifstream in(rq.nmea_logs[f], std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot read", rq.nmea_logs[f].string()));
    std::string text;
    int line_no = 0;
    while (std::getline(in, text)) {
      ++line_no;
      nmea::Line l = nmea::parse_line(text);
      if (l.parsed.drop == nmea::Drop::empty) continue;
      if (!l.parsed.sentence) {
        ++sum.skipped[std::string(nmea::to_string(l.parsed.drop))];
        continue;
      }
      if (!talker_accepted(rq.config, *l.parsed.sentence)) {
        ++sum.skipped[talker_refused(*l.parsed.sentence)];
        continue;
      }
      out.push_back({f, line_no, l.stamp_unix, std::move(*l.parsed.sentence), kNaN});
    }
  }
  return out;
}

std::string where(const ImportRequest& rq, const Record& r) {
  return fmt::format("{}:{}", rq.nmea_logs[r.file].string(), r.line);
}

// The time base: logger stamps, or the sentences' UTC and date (the header's rules). Records
// left without a time (before any timed one, or in a log with neither) are removed and counted.
void assign_times(const ImportRequest& rq, std::vector<Record>& recs, ImportSummary& sum) {
  sum.logger_stamps =
      std::any_of(recs.begin(), recs.end(), [](const Record& r) { return r.stamp.has_value(); });
  if (sum.logger_stamps) {
    for (Record& r : recs)
      if (r.stamp) r.t_unix = *r.stamp;
  } else {
    // the first dated sentence anchors the day; forward and backward from it, a fall (rise,
    // backward) of the UTC by more than 12 h is a midnight
    const auto first = std::find_if(recs.begin(), recs.end(), [](const Record& r) {
      return date_of(r.sentence).has_value() && !std::isnan(utc_of(r.sentence));
    });
    if (first == recs.end()) {
      throw InputError(fmt::format(
          "{}: no logger stamps and no dated sentence (RMC with a date, or ZDA): the log's days "
          "are unknown",
          rq.nmea_logs.front().string()));
    }
    const size_t i0 = static_cast<size_t>(first - recs.begin());
    const double day0 = nmea::unix_time(*date_of(first->sentence), 0.0);
    auto walk = [&](long step) {
      double day = day0, last_utc = utc_of(recs[i0].sentence);
      for (long i = static_cast<long>(i0); i >= 0 && i < static_cast<long>(recs.size());
           i += step) {
        Record& r = recs[static_cast<size_t>(i)];
        const double utc = utc_of(r.sentence);
        if (std::isnan(utc)) continue;
        if (const auto d = date_of(r.sentence)) {
          day = nmea::unix_time(*d, 0.0);  // a date is the truth for its own line
        } else if (step > 0 && utc < last_utc - 43200.0) {
          day += 86400.0;
          sum.notes.push_back(fmt::format("midnight crossed at {}", where(rq, r)));
        } else if (step < 0 && utc > last_utc + 43200.0) {
          day -= 86400.0;
        }
        last_utc = utc;
        r.t_unix = day + utc;
      }
    };
    walk(+1);
    walk(-1);
  }
  // untimed records between timed neighbours, in proportion to their index
  long prev = -1;
  for (size_t i = 0; i <= recs.size(); ++i) {
    if (i < recs.size() && std::isnan(recs[i].t_unix)) continue;
    if (prev >= 0 && i < recs.size()) {
      const double t0 = recs[static_cast<size_t>(prev)].t_unix, t1 = recs[i].t_unix;
      for (size_t k = static_cast<size_t>(prev) + 1; k < i; ++k) {
        const double a = static_cast<double>(k - static_cast<size_t>(prev)) /
                         static_cast<double>(i - static_cast<size_t>(prev));
        recs[k].t_unix = t0 + a * (t1 - t0);
      }
    }
    if (i < recs.size()) prev = static_cast<long>(i);
  }
  const auto untimed =
      std::count_if(recs.begin(), recs.end(), [](const Record& r) { return std::isnan(r.t_unix); });
  if (untimed > 0)
    sum.skipped["untimed (before the first or after the last timed sentence)"] += untimed;
  recs.erase(std::remove_if(recs.begin(), recs.end(),
                            [](const Record& r) { return std::isnan(r.t_unix); }),
             recs.end());
}

// One IMU file: rows of t (Unix s) and the six readings.
struct ImuLog {
  std::vector<std::array<double, 7>> rows;
};
ImuLog read_imu(const fs::path& file) {
  ImuLog log;
  CsvReader r(file, rundir::imu_columns());
  while (r.next()) {
    std::array<double, 7> row{};
    for (size_t k = 0; k < 7; ++k)
      row[k] = r.value(k);
    log.rows.push_back(row);
  }
  if (log.rows.empty()) throw InputError(fmt::format("{}: no IMU rows", file.string()));
  return log;
}

// A stream's rows: a row is kept when later than the stream's last (else counted out of order).
struct Stream {
  explicit Stream(std::string n) : name(std::move(n)) {}
  std::string name;
  double last = -std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> rows;  // t (Unix s) first
  bool add(std::vector<double> row, ImportSummary& sum) {
    if (!(row[0] > last)) {
      ++sum.skipped[fmt::format("{}: time not after the previous ({})", name, "out of order")];
      return false;
    }
    last = row[0];
    rows.push_back(std::move(row));
    return true;
  }
  bool set(std::vector<double> row, ImportSummary& sum) {
    if (!rows.empty() && row[0] == last) {
      rows.back() = std::move(row);
      return true;
    }
    return add(std::move(row), sum);
  }
};

// The five streams, as the decoder's sink.
struct Streams final : NavSink {
  explicit Streams(ImportSummary& s) : sum(s) {}
  ImportSummary& sum;
  Stream gnss{"gnss"}, heading{"heading"}, wind{"wind"}, prop{"propulsion"}, log{"speed_log"};
  Stream& of(NavStream s) {
    switch (s) {
      case NavStream::gnss:
        return gnss;
      case NavStream::heading:
        return heading;
      case NavStream::wind:
        return wind;
      case NavStream::propulsion:
        return prop;
      case NavStream::speed_log:
        break;
    }
    return log;
  }
  bool add(NavStream s, std::vector<double> row) override { return of(s).add(std::move(row), sum); }
  bool set(NavStream s, std::vector<double> row) override { return of(s).set(std::move(row), sum); }
};

// The median interval of an IMU log's epochs, s.
double median_period(const ImuLog& log) {
  std::vector<double> dt;
  for (size_t i = 1; i < log.rows.size(); i += std::max<size_t>(1, log.rows.size() / 2000))
    dt.push_back(log.rows[i][0] - log.rows[i - 1][0]);
  if (dt.empty()) return kNaN;
  std::nth_element(dt.begin(), dt.begin() + long(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

// Every IMU on IMU 1's epochs. An IMU within sync_tolerance of them is taken as it is; one from a
// separate logger at the same rate (within 0.1 %) is resampled onto them by linear interpolation
// of its readings between its two neighbouring epochs (its readings are interval means: the
// interpolation shifts each mean by the offset, an error of order offset² × the reading's second
// derivative). IMU 1's epochs that an IMU cannot reach (outside its span, or in a gap of more than
// 1.5 intervals) are dropped for all. A different rate is refused with both rates and the offset.
void align_imus(const ImportRequest& rq, std::vector<ImuLog>& imus, ImportSummary& sum) {
  const ImuLog& ref = imus[0];
  const double period = median_period(ref);
  const size_t n = ref.rows.size();
  std::vector<char> keep(n, 1);
  std::vector<std::vector<std::array<double, 7>>> aligned(imus.size());
  aligned[0] = ref.rows;
  for (size_t k = 1; k < imus.size(); ++k) {
    const ImuLog& log = imus[k];
    const double tol = rq.config.imu_sync_tolerance;
    bool same = log.rows.size() == n;
    for (size_t i = 0; same && i < n; ++i)
      same = std::abs(log.rows[i][0] - ref.rows[i][0]) <= tol;
    if (same) {
      aligned[k] = log.rows;
      continue;
    }
    const double pk = median_period(log);
    // the offset: each reference epoch against IMU k's nearest, sampled
    std::vector<double> offsets;
    size_t j = 0;
    for (size_t i = 0; i < n; i += std::max<size_t>(1, n / 1000)) {
      while (j + 1 < log.rows.size() && log.rows[j + 1][0] <= ref.rows[i][0])
        ++j;
      const double before = log.rows[j][0] - ref.rows[i][0];
      const double after = j + 1 < log.rows.size() ? log.rows[j + 1][0] - ref.rows[i][0] : before;
      offsets.push_back(std::abs(after) < std::abs(before) ? after : before);
    }
    std::nth_element(offsets.begin(), offsets.begin() + long(offsets.size() / 2), offsets.end());
    const double median = offsets[offsets.size() / 2];
    if (!(std::abs(pk - period) <= 1e-3 * period)) {
      throw InputError(fmt::format(
          "{}: not on {}'s epoch grid and not at its rate ({:.2f} Hz against {:.2f} Hz, median "
          "offset {:.6f} s): cannot be aligned",
          rq.imu_files[k].string(), rq.imu_files[0].string(), 1.0 / pk, 1.0 / period, median));
    }
    aligned[k].resize(n);
    j = 0;
    long dropped = 0;
    for (size_t i = 0; i < n; ++i) {
      const double t = ref.rows[i][0];
      while (j + 1 < log.rows.size() && log.rows[j + 1][0] < t)
        ++j;
      if (j + 1 >= log.rows.size() || log.rows[j][0] > t ||
          log.rows[j + 1][0] - log.rows[j][0] > 1.5 * period) {
        keep[i] = 0;
        ++dropped;
        continue;
      }
      const auto& a = log.rows[j];
      const auto& b = log.rows[j + 1];
      const double w = (t - a[0]) / (b[0] - a[0]);
      for (size_t c = 0; c < 7; ++c)
        aligned[k][i][c] = a[c] + w * (b[c] - a[c]);
    }
    sum.notes.push_back(fmt::format(
        "{}: aligned onto {}'s epochs by linear interpolation (median offset {:.6f} s){}",
        rq.imu_files[k].string(), rq.imu_files[0].string(), median,
        dropped ? fmt::format("; {} epochs outside its span dropped", dropped) : ""));
  }
  for (size_t k = 0; k < imus.size(); ++k) {
    ImuLog out;
    for (size_t i = 0; i < n; ++i) {
      if (!keep[i]) continue;
      out.rows.push_back(aligned[k][i]);
      out.rows.back()[0] = ref.rows[i][0];
    }
    imus[k] = std::move(out);
  }
  if (imus[0].rows.empty()) throw InputError("import nmea: the IMU files share no time span");
}

}  // namespace

ImportConfig parse_import_config(const fs::path& file) {
  const toml::table root = parse_toml_file(file.string());
  TomlTable t(root, file.string(), "");
  ImportConfig c;
  {
    TomlTable talkers = t.table("talkers");
    for (const char* type : {"GGA", "RMC", "VTG", "HDT", "THS", "MWV", "RPM", "RSA", "ZDA", "GST",
                             "ROT", "VBW", "VHW"}) {
      std::vector<std::string> list;
      talkers.read(type, list);
      if (!list.empty()) c.talkers[type] = list;
    }
    talkers.finish();
  }
  {
    TomlTable s = t.table("shafts");
    s.read("starboard", c.shaft_starboard, 0, 99);
    s.read("port", c.shaft_port, 0, 99);
    if (c.shaft_starboard == c.shaft_port) s.fail("port", "the same number as starboard");
    std::string sh = c.starboard_right_handed ? "right" : "left",
                ph = c.port_right_handed ? "right" : "left";
    s.read("starboard_handedness", sh);
    s.read("port_handedness", ph);
    for (const auto& [key, v] :
         {std::pair{"starboard_handedness", &sh}, {"port_handedness", &ph}}) {
      if (*v != "right" && *v != "left") s.fail(key, "expected \"right\" or \"left\"");
    }
    c.starboard_right_handed = sh == "right";
    c.port_right_handed = ph == "right";
    s.read("max_pitch_ratio", c.max_pitch_ratio, 0.01, 10.0);
    s.finish();
  }
  {
    TomlTable r = t.table("rudder");
    r.read("scale", c.rudder_scale, 1e-6, 1e6);
    r.finish();
  }
  {
    TomlTable i = t.table("imu");
    i.read("sync_tolerance", c.imu_sync_tolerance, 1e-9, 1.0);
    i.finish();
  }
  t.finish();
  return c;
}

ImportSummary import_nmea(const ImportRequest& rq) {
  ImportSummary sum;
  if (rq.nmea_logs.empty()) throw InputError("import nmea: no NMEA log given");
  const VesselParams vessel = parse_vessel_toml(rq.vessel_file);
  if (rq.imu_files.size() != vessel.imus.size()) {
    throw InputError(fmt::format("{}: {} IMUs in [[imu]], {} IMU files given (--imu)",
                                 rq.vessel_file.string(), vessel.imus.size(), rq.imu_files.size()));
  }

  // read: the NMEA logs and their time base, then the IMUs on one grid
  std::vector<Record> recs = read_logs(rq, sum);
  assign_times(rq, recs, sum);
  std::vector<ImuLog> imus;
  for (const fs::path& f : rq.imu_files)
    imus.push_back(read_imu(f));
  align_imus(rq, imus, sum);

  // streams in the run directory's units, Unix time
  const bool any_rsa = std::any_of(recs.begin(), recs.end(), [](const Record& r) {
    return std::holds_alternative<nmea::Rsa>(r.sentence.data);
  });
  if (!any_rsa) sum.notes.push_back("no RSA sentence: the rudders are written as 0°");
  NavDecoder decoder(rq.config, vessel.speed_log.present, !any_rsa);
  Streams streams(sum);
  for (const Record& r : recs)
    decoder.add(r.t_unix, r.sentence, streams);
  for (const auto& [k, n] : decoder.used)
    sum.sentences[k] += n;
  for (const auto& [k, n] : decoder.skipped)
    sum.skipped[k] += n;
  const Stream &gnss = streams.gnss, &heading = streams.heading, &wind = streams.wind,
               &prop = streams.prop, &log = streams.log;
  if (gnss.rows.empty())
    throw InputError(fmt::format("{}: no GGA fix", rq.nmea_logs.front().string()));
  if (heading.rows.empty())
    throw InputError(fmt::format("{}: no heading (HDT or THS)", rq.nmea_logs.front().string()));
  if (wind.rows.empty())
    throw InputError(fmt::format("{}: no relative wind (MWV R)", rq.nmea_logs.front().string()));
  if (prop.rows.empty())
    throw InputError(fmt::format("{}: no propulsion (RPM of both shafts {} and {})",
                                 rq.nmea_logs.front().string(), rq.config.shaft_starboard,
                                 rq.config.shaft_port));

  // t = 0 at the first sample of any stream
  double t0 = imus[0].rows.front()[0];
  for (const Stream* s : {&gnss, &heading, &wind, &prop, &log})
    if (!s->rows.empty()) t0 = std::min(t0, s->rows.front()[0]);
  sum.utc_start = t0;

  // write: everything into RUN.tmp, renamed at the end
  rundir::AtomicDir dir(rq.run_dir);
  const fs::path& tmp = dir.tmp_path();
  fs::create_directories(tmp / rundir::kSensorsDir);
  const std::string comment =
      fmt::format("iceload import nmea; t = 0 at {} (Unix {:.6f})", rundir::iso8601_utc(t0), t0);
  auto write = [&](const char* file, std::vector<std::string> columns, const Stream& s) {
    CsvWriter w(tmp / file, columns, comment);
    for (std::vector<double> row : s.rows) {
      row[0] -= t0;
      w.row(row);
    }
    w.commit();
  };
  std::vector<std::string> gnss_columns = rundir::gnss_columns();
  for (const std::string& c : rundir::gnss_quality_columns())
    gnss_columns.push_back(c);
  write(rundir::kGnssFile, gnss_columns, gnss);
  write(rundir::kHeadingFile, rundir::heading_columns(), heading);
  write(rundir::kWindFile, rundir::wind_columns(), wind);
  write(rundir::kPropulsionFile, rundir::propulsion_columns(), prop);
  if (vessel.speed_log.present) {
    if (log.rows.empty())
      throw InputError(fmt::format("{}: [speed_log] but no VBW with water speeds in the logs",
                                   rq.vessel_file.string()));
    CsvWriter w(tmp / vessel.speed_log.file, rundir::speed_log_columns(), comment);
    for (std::vector<double> row : log.rows) {
      row[0] -= t0;
      w.row(row);
    }
    w.commit();
  }
  for (size_t k = 0; k < imus.size(); ++k) {
    fs::create_directories((tmp / vessel.imus[k].file).parent_path());
    CsvWriter w(tmp / vessel.imus[k].file, rundir::imu_columns(), comment);
    // every IMU on IMU 1's epochs (within sync_tolerance of them, checked above)
    for (size_t i = 0; i < imus[k].rows.size(); ++i) {
      std::array<double, 7> row = imus[k].rows[i];
      row[0] = imus[0].rows[i][0] - t0;
      w.row(row);
    }
    w.commit();
  }
  {
    std::ofstream v(tmp / rundir::kVesselFile);
    v << vessel_to_toml(vessel);
    if (!v) throw InputError(fmt::format("{}: write failed", (tmp / rundir::kVesselFile).string()));
  }
  rundir::write_utc_start(tmp / rundir::kUtcStartFile, t0);
  dir.commit();

  sum.gnss = long(gnss.rows.size()), sum.headings = long(heading.rows.size());
  sum.winds = long(wind.rows.size()), sum.propulsions = long(prop.rows.size());
  sum.speed_logs = long(log.rows.size()), sum.imu_epochs = long(imus[0].rows.size());
  sum.duration = imus[0].rows.back()[0] - t0;
  return sum;
}

std::vector<std::string> ImportSummary::lines() const {
  std::vector<std::string> out;
  out.push_back(fmt::format("t = 0 at {} (Unix {:.3f}); {:.1f} s; time base: {}",
                            rundir::iso8601_utc(utc_start), utc_start, duration,
                            logger_stamps ? "logger stamps" : "GGA/RMC/ZDA UTC and date"));
  std::string used;
  for (const auto& [type, n] : sentences)
    used += fmt::format("{}{} {}", used.empty() ? "" : ", ", type, n);
  out.push_back("sentences used: " + used);
  out.push_back(
      fmt::format("written: {} IMU epochs, {} GNSS fixes, {} headings, {} winds, {} "
                  "propulsion rows, {} speed-log rows",
                  imu_epochs, gnss, headings, winds, propulsions, speed_logs));
  for (const auto& [why, n] : skipped)
    out.push_back(fmt::format("skipped {}: {}", n, why));
  for (const std::string& n : notes)
    out.push_back(n);
  return out;
}

}  // namespace iceload::ingest
