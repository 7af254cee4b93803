#include "iceload/live/live_run.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

#include "iceload/estimator/run_log.hpp"
#include "iceload/live/net.hpp"
#include "iceload/live/outputs.hpp"
#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/utc.hpp"

namespace iceload::live {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double rss_mib() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0;
}

std::string num(double v) {
  return std::isfinite(v) ? fmt::format("{:.6g}", v) : "null";
}

// SIGINT and SIGTERM held for sigtimedwait on this thread (and blocked in the threads it
// starts); the previous mask restored at the end.
class SignalWatch {
 public:
  explicit SignalWatch(bool on) : on_(on) {
    if (!on_) return;
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~SignalWatch() {
    if (on_) pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  bool raised() {
    if (!on_) return false;
    timespec zero{0, 0};
    return sigtimedwait(&set_, nullptr, &zero) > 0;
  }

 private:
  bool on_;
  sigset_t set_{}, old_{};
};
}  // namespace

std::string status_json(const LiveRequest& rq, const LiveStats& st, double uptime, double now,
                        const std::array<double, 6>& rates, double p50, double p99,
                        long output_dropped) {
  auto stream = [&](const StreamCounts& c, long lost, double rate) {
    return fmt::format("{{\"received\":{},\"lost\":{},\"late\":{},\"rate_hz\":{},\"age_s\":{}}}",
                       c.received, lost, c.late, num(rate),
                       c.last_arrival < 0.0 ? "null" : num(now - c.last_arrival));
  };
  // the IMU rate per IMU: samples per second of each
  const double imus = std::max<double>(1.0, double(rq.vessel.imus.size()));
  std::string streams = "\"imu\":" + stream(st.imu, st.imu_lost, rates[0] / imus);
  for (int s = 0; s < 5; ++s) {
    if (s == int(ingest::NavStream::speed_log) && !rq.vessel.speed_log.present) continue;
    streams += fmt::format(",\"{}\":{}", ingest::to_string(ingest::NavStream(s)),
                           stream(st.nav[size_t(s)], 0, rates[size_t(s) + 1]));
  }
  std::string alarms;
  if (rq.http)
    for (const auto& [dof, v] : rq.http->alarms)
      alarms += fmt::format("{}\"{}\":{}", alarms.empty() ? "" : ",", dof, num(v));
  long skipped = 0;
  for (const auto& [why, n] : st.nmea_skipped)
    skipped += n;
  return fmt::format(
      "{{\"type\":\"status\",\"vessel\":\"{}\",\"pipeline\":\"{}\",\"uptime_s\":{},"
      "\"streams\":{{{}}},\"epochs\":{{\"processed\":{},\"skipped_incomplete\":{},"
      "\"late_samples\":{}}},\"nmea_skipped\":{},\"latency_ms\":{{\"p50\":{},\"p99\":{}}},"
      "\"output_dropped\":{},\"alarms\":{{{}}}}}",
      rq.vessel_name, to_string(rq.pipeline), num(uptime), streams, st.epochs, st.epochs_incomplete,
      st.imu.late + st.nav[0].late + st.nav[1].late + st.nav[2].late + st.nav[3].late +
          st.nav[4].late,
      skipped, num(p50 * 1e3), num(p99 * 1e3), output_dropped, alarms);
}

LiveSummary run_live(const LiveRequest& rq) {
  LiveSummary sum;
  SignalWatch signals(rq.stop_on_signal);  // before any thread starts
  const double wall0 = now_seconds();

  // the outputs, then the estimator writing to them
  std::optional<Bridge> bridge;
  if (rq.http) bridge.emplace(*rq.http);
  std::optional<Sender> nmea_out, json_out;
  if (rq.nmea_out) nmea_out.emplace(*rq.nmea_out, false);
  if (rq.json_out) json_out.emplace(*rq.json_out, false);
  std::optional<CsvWriter> csv;
  EstimateLayout layout;
  std::vector<double> row;
  LatencyHistogram latency;
  double next_page_t = -kInf;
  std::unique_ptr<LiveEstimator> est;
  auto on_estimate = [&](const Estimate& e, double ready) {
    const LiveStats& st = est->stats();
    if (!csv && !rq.csv_out.empty()) {
      layout = EstimateLayout{est->dofs(), est->reports_uncertainty(), st.t0_unix};
      csv.emplace(rq.csv_out, estimate_columns(layout),
                  fmt::format("iceload live --pipeline {}; t = 0 at {}", to_string(rq.pipeline),
                              rundir::iso8601_utc(st.t0_unix)));
    }
    if (csv) {
      estimate_row(e, layout, row);
      csv->row(row);
    }
    if (nmea_out)
      nmea_out->send(estimate_nmea(e, est->dofs(), est->reports_uncertainty(), st.t0_unix));
    const bool page = bridge && e.t >= next_page_t;
    if (json_out || page) {
      std::string json = estimate_json(e, est->dofs(), est->reports_uncertainty(), st.t0_unix);
      if (page) {
        next_page_t = e.t + 0.1;  // the page at 10 Hz at most
        bridge->publish(json);
      }
      if (json_out) json_out->send(json + "\n");
    }
    latency.add(now_seconds() - ready);
  };
  est = std::make_unique<LiveEstimator>(rq.vessel, rq.pipeline, rq.options, rq.live, on_estimate);

  // the listeners
  LineQueue queue(rq.queue_lines);
  std::atomic<int> next_source{1};
  std::vector<std::unique_ptr<Listener>> listeners;
  std::vector<int> ports;
  for (const Endpoint& e : rq.listen) {
    listeners.push_back(std::make_unique<Listener>(e, queue, next_source));
    ports.push_back(listeners.back()->port());
  }
  if (rq.on_listening) rq.on_listening(ports, bridge ? bridge->port() : -1);

  std::vector<InLine> batch;
  double last_line = -1.0, next_status = wall0 + 1.0, rss_at = wall0 + 1.0;
  std::array<long, 6> prev{};
  double prev_wall = wall0;
  while (true) {
    const double now = now_seconds();
    if (signals.raised()) break;
    if (rq.duration >= 0.0 && now - wall0 >= rq.duration) break;
    if (rq.idle_exit >= 0.0 && last_line >= 0.0 && now - last_line >= rq.idle_exit) break;
    // wait for lines until the next release deadline or status
    const double until = std::min({est->next_deadline(), next_status, now + 0.1});
    const auto deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(std::max(0.0, until - now)));
    batch.clear();
    queue.pop(batch, 4096, deadline);
    for (const InLine& line : batch) {
      est->on_line(line);
      last_line = now_seconds();
    }
    if (batch.empty()) est->on_time(now_seconds());
    // once a second: the status, the CSV flushed, the memory
    const double t = now_seconds();
    if (t >= next_status) {
      const LiveStats& st = est->stats();
      std::array<long, 6> counts{st.imu.received};
      for (size_t s = 0; s < 5; ++s)
        counts[s + 1] = st.nav[s].received;
      std::array<double, 6> rates{};
      for (size_t s = 0; s < 6; ++s)
        rates[s] = double(counts[s] - prev[s]) / std::max(1e-9, t - prev_wall);
      prev = counts, prev_wall = t;
      const long out_dropped = (nmea_out ? nmea_out->dropped() : 0) +
                               (json_out ? json_out->dropped() : 0) +
                               (bridge ? bridge->dropped() : 0);
      if (bridge)
        bridge->set_status(status_json(rq, st, t - wall0, t, rates, latency.percentile(50),
                                       latency.percentile(99), out_dropped));
      if (csv) csv->flush();
      if (rq.on_progress)
        rq.on_progress(fmt::format(
            "t = {:.1f} s: {} epochs, {} estimates, {} IMU lines lost, "
            "p99 latency {:.2f} ms",
            st.imu.last_t, st.epochs, st.estimates, st.imu_lost, latency.percentile(99) * 1e3));
      next_status = t + 1.0;
    }
    if (t >= rss_at) {
      const double rss = rss_mib();
      if (sum.rss_start_mib == 0.0) sum.rss_start_mib = rss;
      sum.rss_max_mib = std::max(sum.rss_max_mib, rss);
      rss_at = t + 1.0;
    }
  }
  // the end: the queue closed (a reader waiting on a full queue returns), the listeners
  // stopped, what is queued handled, every held epoch released
  queue.close();
  listeners.clear();
  while (true) {
    batch.clear();
    if (!queue.pop(batch, 4096, Clock::now())) break;
    if (batch.empty()) break;
    for (const InLine& line : batch)
      est->on_line(line);
  }
  est->finish();
  if (csv) csv->commit();
  sum.stats = est->stats();
  sum.latency_p50 = latency.percentile(50);
  sum.latency_p99 = latency.percentile(99);
  sum.latency_max = latency.max();
  sum.latency_count = latency.count();
  sum.queue_dropped = queue.dropped();
  sum.queue_high_water = queue.high_water();
  sum.nmea_out_dropped = nmea_out ? nmea_out->dropped() : 0;
  sum.json_out_dropped = json_out ? json_out->dropped() : 0;
  sum.page_dropped = bridge ? bridge->dropped() : 0;
  sum.rss_end_mib = rss_mib();
  sum.rss_max_mib = std::max(sum.rss_max_mib, sum.rss_end_mib);
  if (sum.rss_start_mib == 0.0) sum.rss_start_mib = sum.rss_end_mib;
  sum.wall = now_seconds() - wall0;
  return sum;
}

std::vector<std::string> LiveSummary::lines() const {
  const LiveStats& s = stats;
  std::vector<std::string> out;
  out.push_back(
      fmt::format("{} lines: {} IMU lines ({} lost by sequence number, {} late, {} "
                  "malformed), {} epochs ({} incomplete), {} estimates",
                  s.lines, s.imu.received, s.imu_lost, s.imu.late, s.imu_malformed, s.epochs,
                  s.epochs_incomplete, s.estimates));
  std::string nav;
  for (size_t i = 0; i < 5; ++i) {
    const StreamCounts& c = s.nav[i];
    if (c.received == 0 && c.late == 0) continue;
    nav +=
        fmt::format("{}{} {}{}", nav.empty() ? "" : ", ", ingest::to_string(ingest::NavStream(i)),
                    c.received, c.late ? fmt::format(" ({} late)", c.late) : "");
  }
  out.push_back("rows: " + (nav.empty() ? std::string("none") : nav));
  for (const auto& [why, n] : s.nmea_skipped)
    out.push_back(fmt::format("NMEA skipped {}: {}", n, why));
  if (s.nmea_unstamped_early)
    out.push_back(fmt::format("NMEA skipped {}: unstamped, before the first IMU line",
                              s.nmea_unstamped_early));
  if (s.started)
    out.push_back(
        fmt::format("t = 0 at {} (Unix {:.6f})", rundir::iso8601_utc(s.t0_unix), s.t0_unix));
  out.push_back(fmt::format(
      "latency (ready to output, {} estimates): p50 {:.3f} ms, p99 {:.3f} ms, max {:.3f} ms",
      latency_count, latency_p50 * 1e3, latency_p99 * 1e3, latency_max * 1e3));
  out.push_back(fmt::format("input queue: {} lines dropped (UDP, queue full), high water {}",
                            queue_dropped, queue_high_water));
  out.push_back(fmt::format("outputs dropped: NMEA {}, JSON {}, page {}", nmea_out_dropped,
                            json_out_dropped, page_dropped));
  out.push_back(fmt::format("memory: {:.1f} MiB after 1 s, {:.1f} MiB at the end, {:.1f} MiB max",
                            rss_start_mib, rss_end_mib, rss_max_mib));
  out.push_back(fmt::format("wall {:.1f} s", wall));
  return out;
}

}  // namespace iceload::live
