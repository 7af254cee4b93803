// The estimator side of `iceload live` (docs/live.md, "Time"): lines in, with their arrival time
// and source; estimates out, in the order and with the inputs the offline replay of the same
// data would give. No sockets and no clock of its own (the caller passes the time), so the
// alignment is tested without a network.
//
// The time base is the IMU clock (the IMU lines' t, Unix s). An NMEA line's time is its logger
// stamp when it has one, else its arrival mapped onto the IMU clock: arrival + the largest
// (t_imu − arrival) of the IMU lines of the last 10 s (the IMU lines of least delay). Its rows go
// through the same decoder as `iceload import nmea` (ingest/nav_decoder.hpp).
//
// An IMU epoch (every IMU's line within imu_sync_tolerance of one t) is released to the
// pipeline, after every row of the other streams at or before its t (ties broken as offline):
//   - as soon as every live source (one per TCP connection or UDP sender, heard within
//     source_timeout) has delivered a line later than t: nothing earlier can still come;
//   - else `alignment_wait` after its first line arrived: the bound on the wait.
// An epoch released with IMUs missing is incomplete: those IMUs are marked not valid (the paper
// pipeline skips the epoch and flags the next row; the aided pipeline solves without them).
// A row or IMU line that arrives for a time already released is late: dropped, counted, and the
// next estimate is flagged (kQualitySampleDropped). t = 0 is the earliest time held when the
// first epoch is released.
#pragma once

#include <array>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "iceload/estimator/pipeline.hpp"
#include "iceload/ingest/nav_decoder.hpp"
#include "iceload/live/net.hpp"

namespace iceload::live {

struct LiveOptions {
  double alignment_wait = 0.2;       // s of wall time (documented bound on the wait)
  double source_timeout = 2.0;       // s: a source silent this long holds no epoch back
  double imu_sync_tolerance = 1e-3;  // s, as offline (RunLogOptions)
  ingest::ImportConfig config;       // talkers, shafts, scales (IMPORT.toml)
  bool rudder_absent = false;        // no RSA on this ship: rudders 0° (import sees the log)
};

// Counts for the status and the end-of-run account.
struct StreamCounts {
  long received = 0, late = 0, out_of_order = 0;
  double last_arrival = -1.0;  // wall s (now_seconds)
  double last_t = 0.0;         // s, relative to t = 0
};
struct LiveStats {
  std::array<StreamCounts, 5> nav;  // by NavStream
  StreamCounts imu;                 // IMU lines
  long imu_lost = 0;                // gaps in the IMUs' sequence numbers
  long epochs = 0, epochs_incomplete = 0, estimates = 0;
  long lines = 0, imu_malformed = 0;
  std::map<std::string, long> nmea_skipped;  // by reason (bad checksum, unknown sentence, ...)
  long nmea_unstamped_early = 0;             // unstamped before the IMU clock was known
  double t0_unix = 0.0;                      // Unix s of t = 0 (once started)
  bool started = false;
};

class LiveEstimator {
 public:
  // `ready` is the wall time the epoch could first be released (its last IMU line's arrival or
  // the line that released it; the deadline when the wait released it): latency is measured
  // from it.
  using EstimateSink = std::function<void(const Estimate&, double ready)>;

  LiveEstimator(const VesselParams& vessel, PipelineKind kind, const PipelineOptions& options,
                const LiveOptions& live, EstimateSink sink);
  // With a pipeline of the caller's (tests: one that records what it is given).
  LiveEstimator(const VesselParams& vessel, std::unique_ptr<Pipeline> pipeline,
                const LiveOptions& live, EstimateSink sink);
  ~LiveEstimator();

  // One line (NMEA or IMU) or a source's end; then whatever it makes ready is released.
  void on_line(const InLine& line);
  // Releases the epochs whose wait has run out by wall time `now`.
  void on_time(double now);
  // End of input: every held epoch released, in order.
  void finish();
  // The wall time at which on_time() next has something to do (infinity: nothing held).
  double next_deadline() const;

  const LiveStats& stats() const { return stats_; }
  const Pipeline& pipeline() const { return *pipeline_; }
  std::array<bool, 6> dofs() const { return pipeline_->estimated_dofs(); }
  bool reports_uncertainty() const { return pipeline_->reports_uncertainty(); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<Pipeline> pipeline_;
  LiveStats stats_;
};

}  // namespace iceload::live
