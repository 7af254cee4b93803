#include "iceload/estimator/run_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>

#include "chained_stream.hpp"
#include "iceload/estimator/spool.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/npy.hpp"
#include "iceload/rundir/utc.hpp"

namespace iceload {

namespace {
// Rows of doubles of one width in an unlinked temporary file (spool.hpp): the causal pass of a
// smoothed estimate, read back (as often as the smoother needs) without parsing text, in blocks
// of about 1 MiB each way.
class RowSpool {
 public:
  explicit RowSpool(size_t columns)
      : n_(columns), block_rows_(std::max<size_t>(1, Spool<double>::kBlockBytes / 8 / columns)) {
    buffer_.reserve(block_rows_ * n_);
  }
  void write(std::span<const double> row) {
    buffer_.insert(buffer_.end(), row.begin(), row.end());
    if (buffer_.size() >= block_rows_ * n_) flush();
  }
  void close() { flush(); }
  Pipeline::RowReader reader() const {
    struct Cursor {
      std::vector<double> block;
      size_t at = 0;             // values of `block` used
      std::uint64_t offset = 0;  // bytes of the file read
    };
    auto cursor = std::make_shared<Cursor>();
    return [this, cursor](std::vector<double>& row) {
      Cursor& c = *cursor;
      if (c.at == c.block.size()) {
        if (c.offset >= bytes_) return false;
        const std::uint64_t bytes =
            std::min<std::uint64_t>(bytes_ - c.offset, block_rows_ * n_ * sizeof(double));
        c.block.resize(static_cast<size_t>(bytes / sizeof(double)));
        file_.read(c.block.data(), static_cast<size_t>(bytes), c.offset);
        c.offset += bytes;
        c.at = 0;
      }
      row.assign(c.block.begin() + static_cast<std::ptrdiff_t>(c.at),
                 c.block.begin() + static_cast<std::ptrdiff_t>(c.at + n_));
      c.at += n_;
      return true;
    };
  }

 private:
  void flush() {
    if (buffer_.empty()) return;
    file_.write(buffer_.data(), buffer_.size() * sizeof(double), bytes_);
    bytes_ += buffer_.size() * sizeof(double);
    buffer_.clear();
  }
  size_t n_, block_rows_;
  SpoolFile file_;
  std::vector<double> buffer_;  // rows not yet on the file
  std::uint64_t bytes_ = 0;     // on the file
};

// The estimate's file: estimate.csv, or the binary table when its name ends in .npy
// (rundir/npy.hpp; the CSV's columns, no comment line).
class EstimateOutput {
 public:
  EstimateOutput(const std::filesystem::path& out, const std::vector<std::string>& columns,
                 const std::string& comment) {
    if (out.extension() == std::filesystem::path(rundir::kEstimateNpyFile).extension()) {
      npy_.emplace(out, columns);
    } else {
      csv_.emplace(out, columns, comment, CsvWriterOptions{.background = true});
    }
  }
  void row(std::span<const double> values) {
    if (csv_) {
      csv_->row(values);
    } else {
      npy_->row(values);
    }
  }
  void commit() {
    if (csv_) {
      csv_->commit();
    } else {
      npy_->commit();
    }
  }

 private:
  std::optional<CsvWriter> csv_;
  std::optional<rundir::NpyWriter> npy_;
};
}  // namespace

GnssFix gnss_fix_of_row(std::span<const double> v, int fix_quality_index, int hdop_index) {
  GnssFix fix{v[0], v[1], v[2], v[3]};
  if (fix_quality_index >= 0) {
    // An empty (NaN) fix quality is not logged; one that is not a GGA indicator (a whole
    // number 0–9) counts as "no fix".
    const double q = v[static_cast<size_t>(fix_quality_index)];
    if (!std::isnan(q))
      fix.fix_quality = q >= 0.0 && q <= 9.0 && q == std::floor(q) ? static_cast<int>(q) : 0;
  }
  if (hdop_index >= 0) fix.hdop = v[static_cast<size_t>(hdop_index)];
  return fix;
}

HeadingSample heading_of_row(std::span<const double> v) {
  return {v[0], v[1] * kDegToRad};
}

WindSample wind_of_row(std::span<const double> v) {
  return {v[0], v[1], v[2] * kDegToRad};
}

PropulsionSample propulsion_of_row(std::span<const double> v) {
  PropulsionSample p;
  p.t = v[0];
  p.state.rpm = {v[1], v[2]};
  p.state.pd = {v[3], v[4]};
  p.state.rudder = {v[5] * kDegToRad, v[6] * kDegToRad};
  return p;
}

SpeedLogSample speed_log_of_row(std::span<const double> v) {
  return {v[0], Vec2(v[1], v[2])};
}

namespace {
// Each run directory's shift onto the first one's clock: its UTC start less the first's when
// every directory has sensors/utc_start.txt, 0 when none has (one clock); a mix is refused.
std::vector<double> clock_shifts(std::span<const std::filesystem::path> dirs) {
  std::vector<double> shifts(dirs.size(), 0.0);
  const std::filesystem::path first = dirs[0] / rundir::kUtcStartFile;
  const bool timed = std::filesystem::exists(first);
  for (size_t i = 1; i < dirs.size(); ++i) {
    const std::filesystem::path file = dirs[i] / rundir::kUtcStartFile;
    if (std::filesystem::exists(file) != timed) {
      throw InputError(fmt::format(
          "{}: no {}, but {} has one: run directories read as one log need one each, or none",
          (timed ? dirs[i] : dirs[0]).string(), rundir::kUtcStartFile,
          (timed ? dirs[0] : dirs[i]).string()));
    }
    if (timed) shifts[i] = rundir::utc_start_offset(first, file);
  }
  return shifts;
}

std::string joined(const std::vector<std::string>& v, std::string_view separator) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += separator;
    out += v[i];
  }
  return out;
}

// The optional columns of gnss.csv (rundir::gnss_quality_columns) that a header has.
std::vector<std::string> gnss_quality_columns_of(const std::filesystem::path& file) {
  std::vector<std::string> present;
  if (!std::filesystem::exists(file)) return present;
  const std::vector<std::string> header = csv_header(file);
  for (const std::string& c : rundir::gnss_quality_columns()) {
    if (std::find(header.begin(), header.end(), c) != header.end()) present.push_back(c);
  }
  return present;
}
}  // namespace

struct RunLog::Streams {
  std::vector<ChainedStream<CsvPrefetcher>> imu;  // parsed on their own threads
  ChainedStream<CsvReader> gnss, heading, wind, prop;
  int gnss_fix_quality = -1, gnss_hdop = -1;          // value index of gnss.csv's optional columns
  std::optional<ChainedStream<CsvReader>> speed_log;  // when vessel.toml has [speed_log]
};

RunLog::RunLog(const std::filesystem::path& run_dir, const VesselParams& vessel,
               RunLogOptions options)
    : RunLog(std::span<const std::filesystem::path>(&run_dir, 1), vessel, options) {}

RunLog::RunLog(std::span<const std::filesystem::path> run_dirs, const VesselParams& vessel,
               RunLogOptions options)
    : options_(options) {
  if (run_dirs.empty()) throw InputError("no run directory given");
  const std::vector<double> shifts = clock_shifts(run_dirs);
  auto files = [&](const std::filesystem::path& name) {
    std::vector<std::filesystem::path> f;
    for (const std::filesystem::path& dir : run_dirs)
      f.push_back(dir / name);
    return f;
  };
  auto chain = [&](const std::filesystem::path& name, std::vector<std::string> columns,
                   CsvOptions csv) {
    return ChainedStream<CsvReader>(files(name), shifts, std::move(columns), csv);
  };
  CsvOptions values;
  values.allow_nan = options_.nan_samples;
  // gnss.csv with those of its optional columns that the header has (the same in every file).
  const std::vector<std::filesystem::path> gnss_files = files(rundir::kGnssFile);
  const std::vector<std::string> quality = gnss_quality_columns_of(gnss_files[0]);
  for (size_t i = 1; i < gnss_files.size(); ++i) {
    const std::vector<std::string> other = gnss_quality_columns_of(gnss_files[i]);
    if (std::filesystem::exists(gnss_files[i]) && other != quality) {
      auto names = [](const std::vector<std::string>& v) {
        return v.empty() ? std::string("none") : joined(v, ",");
      };
      throw InputError(fmt::format(
          "{}:1: optional columns {}, but {} has {}: a log's gnss.csv files must have the same",
          gnss_files[i].string(), names(other), gnss_files[0].string(), names(quality)));
    }
  }
  std::vector<std::string> gnss_columns = rundir::gnss_columns();
  int fix_quality = -1, hdop = -1;
  for (const std::string& c : quality) {
    (c == "hdop" ? hdop : fix_quality) = static_cast<int>(gnss_columns.size());
    gnss_columns.push_back(c);
  }
  s_ = std::unique_ptr<Streams>(new Streams{
      {},
      chain(rundir::kGnssFile, gnss_columns, values),
      chain(rundir::kHeadingFile, rundir::heading_columns(), values),
      chain(rundir::kWindFile, rundir::wind_columns(), values),
      chain(rundir::kPropulsionFile, rundir::propulsion_columns(), values),
      fix_quality,
      hdop,
      std::nullopt,
  });
  s_->imu.reserve(vessel.imus.size());
  for (const ImuMount& m : vessel.imus) {
    CsvOptions csv;
    csv.allow_nan = options_.imu_faults;  // the time column must be finite all the same
    s_->imu.emplace_back(files(m.file), shifts, rundir::imu_columns(), csv);
  }
  if (vessel.speed_log.present)
    s_->speed_log.emplace(files(vessel.speed_log.file), shifts, rundir::speed_log_columns(),
                          values);
}

RunLog::~RunLog() = default;

RunLogStats RunLog::play(Pipeline& pipeline,
                         const std::function<void(const Estimate&)>& on_estimate,
                         const std::function<void(double)>& on_progress) {
  Streams& s = *s_;
  RunLogStats stats;
  bool gnss_ok = s.gnss.next(), heading_ok = s.heading.next(), wind_ok = s.wind.next(),
       prop_ok = s.prop.next();
  bool log_ok = s.speed_log && s.speed_log->next();
  ImuEpoch epoch;
  epoch.count = static_cast<int>(s.imu.size());
  Estimate estimate;
  double next_report = 0.0;
  long rows = 0;
  // Whether each IMU reader holds a row not yet used.
  std::vector<char> pending(s.imu.size(), 0);
  for (size_t k = 0; k < s.imu.size(); ++k)
    pending[k] = s.imu[k].next() ? 1 : 0;
  while (true) {
    // One epoch: the next row of every IMU file, at one time (with faults allowed: the rows
    // within the tolerance of the earliest pending one; the other IMUs have no sample).
    double t = std::numeric_limits<double>::infinity();
    size_t first = 0;
    bool any_end = false;
    for (size_t k = 0; k < s.imu.size(); ++k) {
      if (!pending[k]) {
        any_end = true;
        continue;
      }
      if (s.imu[k].time() < t) t = s.imu[k].time(), first = k;
    }
    if (!options_.imu_faults && any_end) break;
    if (!std::isfinite(t)) break;
    for (size_t k = 0; k < s.imu.size(); ++k) {
      const ChainedStream<CsvPrefetcher>& r = s.imu[k];
      const bool in_epoch = pending[k] && std::abs(r.time() - t) <= options_.imu_sync_tolerance;
      if (!in_epoch && !options_.imu_faults) {
        const ChainedStream<CsvPrefetcher>& ref = s.imu[k == 0 ? first : 0];
        throw InputError(fmt::format(
            "{}:{}: t = {} but {} has t = {} in the same row; IMU logs must share a clock "
            "(tolerance {} s)",
            r.path().string(), r.line(), r.time(), ref.path().string(), ref.time(),
            options_.imu_sync_tolerance));
      }
      epoch.valid[k] = in_epoch;
      if (!in_epoch) continue;
      const auto v = r.values();
      epoch.imu[k].f_s = Vec3(v[1], v[2], v[3]);
      epoch.imu[k].omega_s = Vec3(v[4], v[5], v[6]);
    }
    epoch.t = t;
    // Everything else up to and including t, oldest first.
    while (true) {
      double t_min = t;
      int which = -1;
      if (gnss_ok && s.gnss.time() <= t_min) t_min = s.gnss.time(), which = 0;
      if (heading_ok && s.heading.time() <= t_min) t_min = s.heading.time(), which = 1;
      if (wind_ok && s.wind.time() <= t_min) t_min = s.wind.time(), which = 2;
      if (prop_ok && s.prop.time() <= t_min) t_min = s.prop.time(), which = 3;
      if (log_ok && s.speed_log->time() <= t_min) t_min = s.speed_log->time(), which = 4;
      if (which < 0) break;
      if (which == 0) {
        pipeline.on_gnss(gnss_fix_of_row(s.gnss.values(), s.gnss_fix_quality, s.gnss_hdop));
        ++stats.gnss_fixes;
        gnss_ok = s.gnss.next();
      } else if (which == 1) {
        pipeline.on_heading(heading_of_row(s.heading.values()));
        ++stats.headings;
        heading_ok = s.heading.next();
      } else if (which == 2) {
        pipeline.on_wind(wind_of_row(s.wind.values()));
        ++stats.winds;
        wind_ok = s.wind.next();
      } else if (which == 4) {
        pipeline.on_speed_log(speed_log_of_row(s.speed_log->values()));
        ++stats.speed_logs;
        log_ok = s.speed_log->next();
      } else {
        pipeline.on_propulsion(propulsion_of_row(s.prop.values()));
        ++stats.propulsions;
        prop_ok = s.prop.next();
      }
    }
    if (stats.imu_epochs == 0) stats.t_first = t;
    stats.t_last = t;
    ++stats.imu_epochs;
    if (pipeline.on_imu(epoch, estimate)) {
      ++stats.estimates;
      on_estimate(estimate);
    }
    for (size_t k = 0; k < s.imu.size(); ++k) {
      if (epoch.valid[k]) pending[k] = s.imu[k].next() ? 1 : 0;
    }
    if (on_progress && (++rows & 1023) == 0) {
      const double fraction = s.imu[0].bytes_read() / s.imu[0].bytes();
      if (fraction >= next_report) {
        on_progress(fraction);
        next_report = fraction + 0.01;
      }
    }
  }
  if (on_progress) on_progress(1.0);
  return stats;
}

EstimateSummary estimate_run_directory(const std::filesystem::path& run_dir,
                                       const VesselParams& vessel, std::string_view pipeline_name,
                                       const PipelineOptions& options,
                                       const std::filesystem::path& out,
                                       const std::function<void(double)>& on_progress) {
  EstimateRequest request;
  request.pipeline = pipeline_kind(pipeline_name);
  request.options = options;
  request.on_progress = on_progress;
  return estimate_run_directory(run_dir, vessel, request, out);
}

EstimateSummary estimate_run_directory(const std::filesystem::path& run_dir,
                                       const VesselParams& vessel, const EstimateRequest& request,
                                       const std::filesystem::path& out) {
  return estimate_run_directory(std::span<const std::filesystem::path>(&run_dir, 1), vessel,
                                request, out);
}

EstimateSummary estimate_run_directory(std::span<const std::filesystem::path> run_dirs,
                                       const VesselParams& vessel, const EstimateRequest& request,
                                       const std::filesystem::path& out) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::unique_ptr<Pipeline> pipeline = make_pipeline(request.pipeline, vessel, request.options);
  if (request.smooth && !pipeline->can_smooth()) {
    throw InputError(
        fmt::format("pipeline '{}' cannot smooth (use --pipeline aided)", pipeline->name()));
  }
  if (request.smooth) pipeline->keep_history();
  if (request.on_event) pipeline->set_event_sink(request.on_event);
  RunLogOptions log_options;
  log_options.imu_faults = pipeline->tolerates_imu_faults();
  log_options.nan_samples = pipeline->tolerates_imu_faults();  // the ingestion guard's
  RunLog log(run_dirs, vessel, log_options);
  EstimateSummary summary;
  summary.pipeline = std::string(pipeline->name());
  summary.dofs = pipeline->estimated_dofs();
  summary.smoothed = request.smooth;
  const EstimateLayout layout{summary.dofs, pipeline->reports_uncertainty(),
                              rundir::read_utc_start(run_dirs[0] / rundir::kUtcStartFile)
                                  .value_or(std::numeric_limits<double>::quiet_NaN())};
  const std::vector<std::string> columns = estimate_columns(layout);
  const std::string comment = fmt::format("iceload estimate --pipeline {}{}", pipeline->name(),
                                          request.smooth ? " --smooth" : "");
  // The causal pass writes the output, or (smoothing) a binary spool that the RTS pass rewrites.
  std::optional<EstimateOutput> writer;
  std::optional<RowSpool> spool;
  if (request.smooth) {
    spool.emplace(columns.size());
  } else {
    writer.emplace(out, columns, comment);
  }
  std::vector<double> row;
  Vec6 ice_sum = Vec6::Zero();
  summary.stats = log.play(
      *pipeline,
      [&](const Estimate& e) {
        estimate_row(e, layout, row);
        if (spool) {
          spool->write(row);
        } else {
          writer->row(row);
        }
        for (int i = 0; i < 6; ++i) {
          if (summary.dofs[i]) ice_sum(i) += e.ice(i);
        }
      },
      request.on_progress);
  const RunLogStats& st = summary.stats;
  if (st.estimates == 0) {
    std::vector<std::string> dirs;
    for (const std::filesystem::path& dir : run_dirs)
      dirs.push_back(dir.string());
    throw InputError(fmt::format(
        "{}: no estimate was produced ({} IMU epochs, {} GNSS fixes, {} headings, {} wind, {} "
        "propulsion samples): the pipeline needs a heading, two GNSS fixes, wind and propulsion",
        joined(dirs, ", "), st.imu_epochs, st.gnss_fixes, st.headings, st.winds, st.propulsions));
  }
  if (writer) writer->commit();
  if (spool) {
    // The pipeline's smoothing pass rewrites the causal rows into the output.
    spool->close();
    EstimateOutput final_writer(out, columns, comment);
    auto open_causal = [&]() { return spool->reader(); };
    std::array<size_t, 6> ice_column{};
    for (int i = 0; i < 6; ++i) {
      const auto it = std::find(columns.begin(), columns.end(), rundir::load_column("ice", i));
      ice_column[i] = static_cast<size_t>(it - columns.begin());
    }
    ice_sum.setZero();
    long rows_written = 0;
    pipeline->smooth(open_causal, columns, [&](const std::vector<double>& smoothed) {
      final_writer.row(smoothed);
      for (int i = 0; i < 6; ++i) {
        if (summary.dofs[i]) ice_sum(i) += smoothed[ice_column[i]];
      }
      ++rows_written;
    });
    if (rows_written != st.estimates)
      throw std::logic_error("the smoother wrote a different number of rows");
    final_writer.commit();
  }
  pipeline->report_health();  // one line per kind of failed factorisation
  for (int i = 0; i < 6; ++i) {
    summary.mean_ice(i) = summary.dofs[i] ? ice_sum(i) / static_cast<double>(st.estimates)
                                          : std::numeric_limits<double>::quiet_NaN();
  }
  summary.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return summary;
}

std::vector<std::string> estimate_columns(const EstimateLayout& layout) {
  return rundir::estimate_columns(layout.dofs, layout.uncertainty, !std::isnan(layout.utc_start));
}

void estimate_row(const Estimate& e, const EstimateLayout& layout, std::vector<double>& row) {
  row.clear();
  row.push_back(e.t);
  if (!std::isnan(layout.utc_start)) row.push_back(layout.utc_start + e.t);
  for (const Vec3* v : {&e.p_n, &e.euler, &e.v_b, &e.omega_b, &e.a_b, &e.alpha_b}) {
    row.insert(row.end(), v->data(), v->data() + 3);
  }
  row.push_back(e.roll_pitch_meas.x());
  row.push_back(e.roll_pitch_meas.y());
  row.insert(row.end(), e.a_uncompensated.data(), e.a_uncompensated.data() + 3);
  row.insert(row.end(), e.a_meas.data(), e.a_meas.data() + 3);
  for (const Vec6* load : {&e.inertia, &e.prop, &e.hydro, &e.wind, &e.ice}) {
    for (int i = 0; i < 6; ++i) {
      if (layout.dofs[i]) row.push_back((*load)(i));
    }
  }
  if (layout.uncertainty) {
    for (int i = 0; i < 6; ++i) {
      if (layout.dofs[i]) row.push_back(e.ice_sigma(i));
    }
    for (int i = 0; i < 6; ++i) {
      if (layout.dofs[i]) row.push_back(e.ice_sigma_slow(i));
    }
    row.push_back(e.nis_gnss);
    row.push_back(e.nis_heading);
    row.push_back(e.nis_load);
    row.push_back(static_cast<double>(e.imus_used));
    row.push_back(e.current_n.x());
    row.push_back(e.current_n.y());
  }
  row.push_back(static_cast<double>(e.quality));
}

}  // namespace iceload
