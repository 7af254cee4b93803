// The innovation gate of a measurement stream (GNSS fixes, headings): an update whose normalised
// innovation squared exceeds the χ² quantile at the false-alarm probability `p_false` is not
// applied and is counted; `reset_after` rejections in a row are taken as a true jump (the state
// has drifted, e.g. over an outage) and the caller restarts that part of the state at the
// measurement instead of rejecting for ever.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "iceload/estimator/imu_fault_detector.hpp"

namespace iceload {

struct GateOptions {
  double p_gnss = 1e-6;          // false-alarm probability of one GNSS fix (3 dof)
  double p_heading = 1e-6;       // of one heading (1 dof)
  int gnss_reset_after = 5;      // GNSS rejections in a row that re-initialise the position
  int heading_reset_after = 10;  // heading rejections in a row that re-initialise the heading
  // A fix's σ is the filter's σ_gnss at this HDOP; a fix reporting a larger HDOP is weighted
  // with σ_gnss · HDOP / hdop_nominal (position error ≈ HDOP × range error; Kaplan & Hegarty,
  // "Understanding GPS", §7.3). A smaller HDOP is not trusted beyond σ_gnss.
  double hdop_nominal = 1.0;
};

// The factor on σ_gnss for a fix of this HDOP (NaN: not in the log, factor 1).
inline double gnss_sigma_scale(double hdop, double hdop_nominal) {
  return std::isfinite(hdop) ? std::max(1.0, hdop / hdop_nominal) : 1.0;
}

class InnovationGate {
 public:
  enum class Verdict { accepted, rejected, reset, skipped };
  InnovationGate(int dof, double p_false, int reset_after)
      : threshold_(chi2_quantile_upper(dof, p_false)), reset_after_(reset_after) {}
  double threshold() const { return threshold_; }
  // The verdict on one update's NIS (NaN: the update was skipped for a failed factorisation).
  Verdict judge(double nis) {
    if (std::isnan(nis)) return Verdict::skipped;
    if (nis <= threshold_) {
      in_a_row_ = 0;
      return Verdict::accepted;
    }
    ++rejected_;
    if (++in_a_row_ < reset_after_) return Verdict::rejected;
    in_a_row_ = 0;
    ++resets_;
    return Verdict::reset;
  }
  long rejected() const { return rejected_; }
  long resets() const { return resets_; }
  // What to tell of the verdict just given on stream `what` ("GNSS fix", "heading"): every
  // reset, and the first rejection and each power of ten; nullopt for the rest.
  std::optional<std::string> message(std::string_view what, Verdict verdict) const;

 private:
  double threshold_;
  int reset_after_;
  int in_a_row_ = 0;
  long rejected_ = 0, resets_ = 0;
};

}  // namespace iceload
