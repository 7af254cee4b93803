// The quality of each estimate row: the `quality` column of estimate.csv, a bit field (0 = a
// healthy row), and the end-of-run account of every fault class. A sample that is not plausible
// is dropped, a sensor that does not fit is excluded, and the row says so; nothing is silent.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace iceload {

// Bits of the `quality` column (README, "estimate.csv"). A bit is set on a row when its
// condition held at that epoch, or (events: dropped, rejected) happened since the last row.
enum Quality : std::uint32_t {
  // A filter factorisation failed: that step was skipped, the filter kept its last good
  // covariance (health.hpp).
  kQualityNumerical = 1u << 0,
  // Smoothed rows: an RTS factorisation failed at this node; the row keeps its causal value.
  kQualitySmootherFallback = 1u << 1,
  // No GNSS fix accepted for longer than [limits] gnss_timeout: the position is dead reckoned.
  kQualityGnssOutage = 1u << 2,
  // A GNSS fix was rejected by the innovation gate (NIS above the χ² threshold).
  kQualityGnssRejected = 1u << 3,
  // The position was re-initialised at the fixes after a run of rejections (a true jump).
  kQualityGnssReset = 1u << 4,
  // No heading accepted for longer than [limits] heading_timeout.
  kQualityHeadingMissing = 1u << 5,
  // A heading was rejected by the innovation gate.
  kQualityHeadingRejected = 1u << 6,
  // A sample of some stream was dropped: not finite or outside its plausibility limits.
  kQualitySampleDropped = 1u << 7,
  // An accelerometer read at its range (clipping): that IMU's sample was not used.
  kQualitySaturation = 1u << 8,
  // The propulsion, or the wind, reading is older than its timeout (the last one is used).
  kQualityPropulsionStale = 1u << 9,
  kQualityWindStale = 1u << 10,
  // The paper pipeline: an IMU epoch with a missing or dropped IMU sample was skipped.
  kQualityImuEpochSkipped = 1u << 11,
  // IMU k (0-based) excluded from this row's solution by the fault detection: bit 16 + k.
  kQualityImuExcluded0 = 1u << 16,
};

inline constexpr int kQualityImuExcludedShift = 16;
inline constexpr std::uint32_t quality_imu_excluded(int k) {
  return 1u << (kQualityImuExcludedShift + k);
}

// The name of a fault class as the summary prints it, e.g. "GNSS outage", "IMU 2 excluded".
std::string quality_name(int bit);

// Rows per quality bit, with the time ranges over which the bit was set (rows closer than
// `gap` seconds join one range), for the end-of-run summary.
class QualityLog {
 public:
  explicit QualityLog(double gap = 1.0) : gap_(gap) {}
  void add(double t, std::uint32_t quality);
  struct Range {
    double t_first = 0.0, t_last = 0.0;
  };
  struct Entry {
    long rows = 0;
    std::vector<Range> ranges;
  };
  const Entry& entry(int bit) const { return entries_[static_cast<size_t>(bit)]; }
  long rows() const { return rows_; }
  long degraded_rows() const { return degraded_; }
  double t_last() const { return t_last_; }  // time of the last row added
  // One line per bit that was ever set: "<name>: N rows (x %) in M ranges: a–b s, …".
  std::vector<std::string> summary(int max_ranges = 4) const;

 private:
  double gap_;
  long rows_ = 0, degraded_ = 0;
  double t_last_ = 0.0;
  std::array<Entry, 32> entries_;
};

// Samples dropped per stream and reason ("IMU 2: specific force beyond 200 m/s²"), counted with
// their first and last time; one line each at the end of a run.
class DropLog {
 public:
  void add(std::string_view what, double t);
  struct Entry {
    std::string what;
    long count = 0;
    double t_first = 0.0, t_last = 0.0;
  };
  const std::vector<Entry>& entries() const { return entries_; }
  long total() const;
  // Whether `what` was never seen before (the first drop of a kind is told at once).
  bool first(std::string_view what) const;
  std::vector<std::string> summary() const;

 private:
  std::vector<Entry> entries_;
};

}  // namespace iceload
