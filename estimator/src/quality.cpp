#include "iceload/estimator/quality.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace iceload {

std::string quality_name(int bit) {
  if (bit >= kQualityImuExcludedShift && bit < kQualityImuExcludedShift + 8)
    return fmt::format("IMU {} excluded", bit - kQualityImuExcludedShift + 1);
  switch (1u << bit) {
    case kQualityNumerical:
      return "numerical fault (a factorisation failed)";
    case kQualitySmootherFallback:
      return "smoother fallback to the causal row";
    case kQualityGnssOutage:
      return "GNSS outage";
    case kQualityGnssRejected:
      return "GNSS fix rejected by the innovation gate";
    case kQualityGnssReset:
      return "position re-initialised at the GNSS fixes";
    case kQualityHeadingMissing:
      return "heading missing";
    case kQualityHeadingRejected:
      return "heading rejected by the innovation gate";
    case kQualitySampleDropped:
      return "sample dropped";
    case kQualitySaturation:
      return "accelerometer saturation";
    case kQualityPropulsionStale:
      return "propulsion stale";
    case kQualityWindStale:
      return "wind stale";
    case kQualityImuEpochSkipped:
      return "IMU epoch skipped";
    default:
      return fmt::format("quality bit {}", bit);
  }
}

void QualityLog::add(double t, std::uint32_t quality) {
  ++rows_;
  t_last_ = t;
  if (quality == 0) return;
  ++degraded_;
  for (int bit = 0; bit < 32; ++bit) {
    if (!(quality & (1u << bit))) continue;
    Entry& e = entries_[static_cast<size_t>(bit)];
    ++e.rows;
    if (!e.ranges.empty() && t - e.ranges.back().t_last <= gap_) {
      e.ranges.back().t_last = t;
    } else {
      e.ranges.push_back({t, t});
    }
  }
}

std::vector<std::string> QualityLog::summary(int max_ranges) const {
  std::vector<std::string> lines;
  for (int bit = 0; bit < 32; ++bit) {
    const Entry& e = entries_[static_cast<size_t>(bit)];
    if (e.rows == 0) continue;
    std::string ranges;
    const int n = static_cast<int>(e.ranges.size());
    for (int i = 0; i < std::min(n, max_ranges); ++i) {
      const Range& r = e.ranges[static_cast<size_t>(i)];
      ranges += fmt::format("{}{:.2f}–{:.2f} s", i ? ", " : "", r.t_first, r.t_last);
    }
    if (n > max_ranges) ranges += fmt::format(" and {} more", n - max_ranges);
    lines.push_back(fmt::format("{}: {} row{} ({:.3g} %) in {} range{}: {}", quality_name(bit),
                                e.rows, e.rows == 1 ? "" : "s",
                                100.0 * static_cast<double>(e.rows) / static_cast<double>(rows_), n,
                                n == 1 ? "" : "s", ranges));
  }
  return lines;
}

void DropLog::add(std::string_view what, double t) {
  for (Entry& e : entries_) {
    if (e.what != what) continue;
    ++e.count;
    e.t_last = t;
    return;
  }
  entries_.push_back({std::string(what), 1, t, t});
}

bool DropLog::first(std::string_view what) const {
  return std::none_of(entries_.begin(), entries_.end(),
                      [&](const Entry& e) { return e.what == what; });
}

long DropLog::total() const {
  long n = 0;
  for (const Entry& e : entries_)
    n += e.count;
  return n;
}

std::vector<std::string> DropLog::summary() const {
  std::vector<std::string> lines;
  for (const Entry& e : entries_)
    lines.push_back(fmt::format("dropped {} sample{}: {} (t = {:.2f} s to {:.2f} s)", e.count,
                                e.count == 1 ? "" : "s", e.what, e.t_first, e.t_last));
  return lines;
}

}  // namespace iceload
