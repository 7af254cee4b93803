// `iceload replay` (docs/live.md, "Replay"): a run directory played as the live streams — NMEA
// 0183 for GNSS, heading, wind, propulsion and the speed log, the IMU lines of wire.hpp — in
// real time, ×speed, or as fast as the receiver takes them. The run's t is put on a UTC clock
// (the run's sensors/utc_start.txt, else --utc-start, else 2000-01-01T00:00:00Z) and every line
// carries that time: the NMEA lines as a logger stamp (Unix s, 1 µs), the IMU lines in their t.
// `record_dir` gets exactly what was sent: nav.nmea (the lines, stamped) and imu<k>.csv (t in
// UTC Unix s), the inputs of `iceload import nmea`.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "iceload/estimator/vessel.hpp"
#include "iceload/live/wire.hpp"

namespace iceload::live {

struct ReplayOptions {
  double speed = 1.0;                // × real time
  bool max = false;                  // as fast as the receiver takes (TCP only)
  std::optional<double> utc_start;   // Unix s of t = 0 (overrides the run's)
  double duration = -1.0;            // s of the log to play (< 0: all)
  std::filesystem::path record_dir;  // empty: no record
  double connect_timeout = 10.0;     // s of retrying a TCP receiver that is not listening yet
};

struct ReplaySummary {
  long nmea_lines = 0, imu_lines = 0, sends = 0, dropped = 0;
  double log_seconds = 0.0, wall = 0.0;
  double utc_start = 0.0;
};

// The Unix time of t = 0 for a run directory: its utc_start.txt, else 2000-01-01T00:00:00Z.
double replay_utc_start(const std::filesystem::path& run_dir);

// Plays `run_dir` to `to`; `on_progress` (may be empty) gets the log time played, about every
// second of wall time.
ReplaySummary replay_run(const std::filesystem::path& run_dir, const VesselParams& vessel,
                         const Endpoint& to, const ReplayOptions& options,
                         const std::function<void(double)>& on_progress = {});

}  // namespace iceload::live
