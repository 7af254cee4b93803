// `iceload live` as a library call (docs/live.md): listeners → one bounded queue → the
// LiveEstimator on the calling thread → the outputs (CSV, NMEA and JSON over UDP, the bridge
// page). Runs until SIGINT or SIGTERM, or the request's idle or duration limit.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "iceload/live/bridge.hpp"
#include "iceload/live/live_estimator.hpp"
#include "iceload/live/wire.hpp"

namespace iceload::live {

struct LiveRequest {
  std::vector<Endpoint> listen;
  VesselParams vessel;
  std::string vessel_name;  // for the page
  PipelineKind pipeline = PipelineKind::paper;
  PipelineOptions options;
  LiveOptions live;
  std::filesystem::path csv_out;  // estimate.csv's columns; empty: none
  std::optional<Endpoint> nmea_out, json_out;
  std::optional<BridgeOptions> http;
  double idle_exit = -1.0;     // s without a line, once lines came: stop (< 0: never)
  double duration = -1.0;      // s of wall time: stop (< 0: never)
  size_t queue_lines = 65536;  // the input queue's bound
  bool stop_on_signal = true;  // SIGINT / SIGTERM end the run cleanly
  // Called once the listeners and the page are bound, with their ports (for port 0; the page's
  // −1 without --http).
  std::function<void(const std::vector<int>& ports, int http_port)> on_listening;
  // About once a second: one line of progress for the terminal.
  std::function<void(const std::string& line)> on_progress;
};

struct LiveSummary {
  LiveStats stats;
  double latency_p50 = 0.0, latency_p99 = 0.0, latency_max = 0.0;  // s, ready → output
  long latency_count = 0;
  long queue_dropped = 0;  // UDP lines the full queue could not take
  size_t queue_high_water = 0;
  long nmea_out_dropped = 0, json_out_dropped = 0, page_dropped = 0;
  double rss_start_mib = 0.0, rss_end_mib = 0.0, rss_max_mib = 0.0;  // after the first second
  double wall = 0.0;
  std::vector<std::string> lines() const;  // the printed account
};

LiveSummary run_live(const LiveRequest& request);

// The status JSON of the bridge page (live/bridge.hpp) at wall time `now`; `rates` the lines
// per second of the IMU and the five NMEA streams (NavStream order) over the last interval.
std::string status_json(const LiveRequest& request, const LiveStats& stats, double uptime,
                        double now, const std::array<double, 6>& rates, double p50, double p99,
                        long output_dropped);

}  // namespace iceload::live
