#include "iceload/live/live_estimator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>

#include "iceload/estimator/quality.hpp"
#include "iceload/estimator/run_log.hpp"
#include "iceload/live/wire.hpp"
#include "iceload/nmea/sentence.hpp"

namespace iceload::live {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kOffsetWindow = 10.0;  // s of IMU lines behind the clock mapping

// Offline replay breaks ties at one time in this order (run_log.cpp): the speed log first.
int tie_order(ingest::NavStream s) {
  switch (s) {
    case ingest::NavStream::speed_log:
      return 0;
    case ingest::NavStream::propulsion:
      return 1;
    case ingest::NavStream::wind:
      return 2;
    case ingest::NavStream::heading:
      return 3;
    case ingest::NavStream::gnss:
      return 4;
  }
  return 5;
}

struct NavRow {
  ingest::NavStream stream;
  std::vector<double> row;  // t in Unix s first
};
using NavBuffer = std::multimap<std::pair<double, int>, NavRow>;

struct PendingEpoch {
  double t = 0.0;  // IMU 1's t (Unix s), else the first line's
  int count = 0;
  std::array<std::optional<ImuSample>, kMaxImus> imu;
  double first_arrival = 0.0;  // wall s: its first line's arrival
};

struct Source {
  double latest_t = -kInf;  // the latest time it has delivered (Unix s)
  double last_arrival = 0.0;
  bool closed = false;
};
}  // namespace

struct LiveEstimator::Impl : ingest::NavSink {
  Impl(const VesselParams& vessel, const LiveOptions& o, LiveStats& s, EstimateSink out)
      : options(o),
        config(o.config),
        decoder(config, vessel.speed_log.present, o.rudder_absent),
        imus(static_cast<int>(vessel.imus.size())),
        stats(s),
        sink(std::move(out)) {
    last_seq.fill(-1);
  }

  LiveOptions options;
  ingest::ImportConfig config;
  ingest::NavDecoder decoder;
  int imus;
  LiveStats& stats;
  EstimateSink sink;
  Pipeline* pipeline = nullptr;

  NavBuffer nav;
  std::array<double, 5> nav_last{-kInf, -kInf, -kInf, -kInf, -kInf};
  std::array<std::optional<NavBuffer::iterator>, 5> nav_back;  // each stream's last held row
  std::map<double, PendingEpoch> epochs;
  std::map<int, Source> sources;
  std::array<long long, kMaxImus> last_seq{};
  std::deque<std::pair<double, double>> offsets;  // (arrival, t − arrival), values decreasing
  double released = -kInf;                        // t of the last released epoch (Unix s)
  double t0 = 0.0;
  bool late_since_last_estimate = false;
  double now = 0.0;  // the arrival of the line being handled

  // NavSink: a decoded row, held until its epoch is released.
  bool add(ingest::NavStream s, std::vector<double> row) override { return hold(s, row, false); }
  bool set(ingest::NavStream s, std::vector<double> row) override { return hold(s, row, true); }

  bool hold(ingest::NavStream s, std::vector<double>& row, bool replace) {
    const size_t i = static_cast<size_t>(s);
    StreamCounts& c = stats.nav[i];
    const double t = row[0];
    if (t <= released) {
      ++c.late;
      late_since_last_estimate = true;
      return false;
    }
    if (replace && nav_back[i] && (*nav_back[i])->first.first == t) {
      (*nav_back[i])->second.row = std::move(row);
      return true;
    }
    if (!(t > nav_last[i])) {
      ++c.out_of_order;
      return false;
    }
    nav_last[i] = t;
    ++c.received;
    c.last_arrival = now;
    nav_back[i] = nav.emplace(std::pair{t, tie_order(s)}, NavRow{s, std::move(row)});
    return true;
  }

  void on_imu_line(const ImuLine& line, Source& src) {
    StreamCounts& c = stats.imu;
    const int k = line.imu - 1;
    if (k >= imus) {
      ++stats.imu_malformed;
      return;
    }
    long long& last = last_seq[static_cast<size_t>(k)];
    const auto seq = static_cast<long long>(line.seq);
    if (last >= 0 && seq <= last) {
      ++c.out_of_order;
      return;
    }
    if (last >= 0 && seq > last + 1) stats.imu_lost += seq - last - 1;
    last = seq;
    ++c.received;
    c.last_arrival = now;
    // the clock mapping: the largest t − arrival over the window
    const double lead = line.t - now;
    while (!offsets.empty() && offsets.back().second <= lead)
      offsets.pop_back();
    offsets.emplace_back(now, lead);
    while (offsets.front().first < now - kOffsetWindow)
      offsets.pop_front();
    src.latest_t = std::max(src.latest_t, line.t);
    if (line.t <= released + options.imu_sync_tolerance) {
      ++c.late;
      late_since_last_estimate = true;
      return;
    }
    // the epoch this line belongs to, or a new one
    auto it = epochs.lower_bound(line.t - options.imu_sync_tolerance);
    if (it == epochs.end() || it->first > line.t + options.imu_sync_tolerance) {
      it = epochs.emplace(line.t, PendingEpoch{}).first;
      it->second.t = line.t;
      it->second.first_arrival = now;
    }
    PendingEpoch& e = it->second;
    auto& slot = e.imu[static_cast<size_t>(k)];
    if (!slot) ++e.count;
    slot = ImuSample{Vec3(line.values[0], line.values[1], line.values[2]),
                     Vec3(line.values[3], line.values[4], line.values[5])};
    if (k == 0) e.t = line.t;  // IMU 1 sets the epoch's time, as offline
  }

  void on_nmea_line(const std::string& text, Source& src) {
    const nmea::Line l = nmea::parse_line(text);
    if (l.parsed.drop == nmea::Drop::empty) return;
    if (!l.parsed.sentence) {
      ++stats.nmea_skipped[std::string(nmea::to_string(l.parsed.drop))];
      return;
    }
    double t = 0.0;
    if (l.stamp_unix) {
      t = *l.stamp_unix;
    } else if (!offsets.empty()) {
      t = now + offsets.front().second;
    } else {
      ++stats.nmea_unstamped_early;
      return;
    }
    const nmea::Sentence& s = *l.parsed.sentence;
    if (!ingest::talker_accepted(config, s)) {
      ++stats.nmea_skipped[ingest::talker_refused(s)];
      return;
    }
    src.latest_t = std::max(src.latest_t, t);
    decoder.add(t, s, *this);
    if (!decoder.skipped.empty()) {
      for (const auto& [why, n] : decoder.skipped)
        stats.nmea_skipped[why] += n;
      decoder.skipped.clear();
    }
  }

  // Whether every live source has delivered a line later than t.
  bool sources_past(double t) const {
    for (const auto& [id, s] : sources) {
      if (s.closed || now - s.last_arrival > options.source_timeout) continue;
      if (!(s.latest_t > t)) return false;
    }
    return true;
  }

  // Releases the held epochs that are ready at `now`, oldest first.
  void release_ready() {
    while (!epochs.empty()) {
      PendingEpoch& e = epochs.begin()->second;
      const double deadline = e.first_arrival + options.alignment_wait;
      if (sources_past(e.t + options.imu_sync_tolerance)) {
        release(now);  // the line (or the moment) that showed nothing earlier can come
      } else if (now >= deadline) {
        release(deadline);
      } else {
        break;
      }
    }
  }

  void release(double ready) {
    const PendingEpoch e = epochs.begin()->second;
    epochs.erase(epochs.begin());
    if (!stats.started) {
      t0 = e.t;
      if (!nav.empty()) t0 = std::min(t0, nav.begin()->first.first);
      stats.t0_unix = t0;
      stats.started = true;
    }
    // every row up to and including the epoch's t, oldest first
    while (!nav.empty() && nav.begin()->first.first <= e.t) {
      NavRow& r = nav.begin()->second;
      const size_t i = static_cast<size_t>(r.stream);
      if (nav_back[i] && *nav_back[i] == nav.begin()) nav_back[i].reset();
      r.row[0] -= t0;
      stats.nav[i].last_t = r.row[0];
      switch (r.stream) {
        case ingest::NavStream::gnss:
          pipeline->on_gnss(gnss_fix_of_row(r.row, 4, 5));
          break;
        case ingest::NavStream::heading:
          pipeline->on_heading(heading_of_row(r.row));
          break;
        case ingest::NavStream::wind:
          pipeline->on_wind(wind_of_row(r.row));
          break;
        case ingest::NavStream::propulsion:
          pipeline->on_propulsion(propulsion_of_row(r.row));
          break;
        case ingest::NavStream::speed_log:
          pipeline->on_speed_log(speed_log_of_row(r.row));
          break;
      }
      nav.erase(nav.begin());
    }
    ImuEpoch epoch;
    epoch.t = e.t - t0;
    epoch.count = imus;
    for (int k = 0; k < imus; ++k) {
      const auto& s = e.imu[static_cast<size_t>(k)];
      epoch.valid[static_cast<size_t>(k)] = s.has_value();
      if (s) epoch.imu[static_cast<size_t>(k)] = *s;
    }
    released = e.t;
    ++stats.epochs;
    stats.imu.last_t = epoch.t;
    if (e.count < imus) ++stats.epochs_incomplete;
    Estimate estimate;
    if (pipeline->on_imu(epoch, estimate)) {
      if (late_since_last_estimate) estimate.quality |= kQualitySampleDropped;
      late_since_last_estimate = false;
      ++stats.estimates;
      sink(estimate, ready);
    }
  }
};

LiveEstimator::LiveEstimator(const VesselParams& vessel, PipelineKind kind,
                             const PipelineOptions& options, const LiveOptions& live,
                             EstimateSink sink)
    : impl_(std::make_unique<Impl>(vessel, live, stats_, std::move(sink))),
      pipeline_(make_pipeline(kind, vessel, options)) {
  impl_->pipeline = pipeline_.get();
}

LiveEstimator::LiveEstimator(const VesselParams& vessel, std::unique_ptr<Pipeline> pipeline,
                             const LiveOptions& live, EstimateSink sink)
    : impl_(std::make_unique<Impl>(vessel, live, stats_, std::move(sink))),
      pipeline_(std::move(pipeline)) {
  impl_->pipeline = pipeline_.get();
}

LiveEstimator::~LiveEstimator() = default;

void LiveEstimator::on_line(const InLine& line) {
  Impl& m = *impl_;
  m.now = line.arrival;
  Source& src = m.sources[line.source];
  src.last_arrival = line.arrival;
  if (line.closed) {
    src.closed = true;
  } else {
    ++stats_.lines;
    if (is_imu_line(line.text)) {
      if (const auto imu = parse_imu_line(line.text)) {
        m.on_imu_line(*imu, src);
      } else {
        ++stats_.imu_malformed;
      }
    } else {
      m.on_nmea_line(line.text, src);
    }
  }
  m.release_ready();
}

void LiveEstimator::on_time(double now) {
  impl_->now = std::max(impl_->now, now);
  impl_->release_ready();
}

void LiveEstimator::finish() {
  Impl& m = *impl_;
  for (auto& [id, s] : m.sources)
    s.closed = true;
  m.release_ready();
}

double LiveEstimator::next_deadline() const {
  if (impl_->epochs.empty()) return kInf;
  return impl_->epochs.begin()->second.first_arrival + impl_->options.alignment_wait;
}

}  // namespace iceload::live
