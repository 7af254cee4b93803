// Numerical health of the estimator. Every factorisation a filter makes (the Cholesky factor of
// a covariance for sigma points, of an innovation covariance S = H P Hᵀ + R for an update, the
// 2 × 2 inverse of the load smoother) is checked. A failed one is handled alike everywhere:
//   - the step that needed it is skipped before anything is changed: the state keeps its value
//     and the covariance stays the one before the step, i.e. the last good covariance (the one
//     left by the last step that completed); a later step starts again from there;
//   - the smoothers use gain zero for the node that failed (the row keeps its filtered value);
//   - the estimate row of the epoch (or, for a failure between IMU epochs, the next row) is
//     flagged in the `quality` column (kQualityNumerical, kQualitySmootherFallback: quality.hpp);
//   - the failures are counted per kind and reported once per kind at the end of a run, with
//     the count and the times of the first and the last (no flood on stderr).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "iceload/estimator/quality.hpp"

namespace iceload {

// Failures counted by kind (a filter and a factorisation), for one line per kind.
class HealthLog {
 public:
  struct Entry {
    std::string kind;
    long count = 0;
    double t_first = 0.0, t_last = 0.0;
  };
  // Adds `count` failures of `kind` at time t (allocates only on a kind's first failure).
  void record(std::string_view kind, double t, long count = 1);
  const std::vector<Entry>& entries() const { return entries_; }
  long total() const;
  // One line per kind: "<kind>: factorisation failed N times (t = a … b s); <fallback>".
  std::vector<std::string> summary() const;

 private:
  std::vector<Entry> entries_;
};

}  // namespace iceload
