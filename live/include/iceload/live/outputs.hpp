// What `iceload live` emits per estimate (docs/live.md, "Outputs"): the estimate as one JSON
// object (the JSON lines over UDP and the bridge page's events), as NMEA-style proprietary
// sentences, and the latency account.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "iceload/estimator/samples.hpp"

namespace iceload::live {

// The DoF names of estimate.csv's columns: X Y Z K M N.
inline constexpr std::array<const char*, 6> kDofNames = {"X", "Y", "Z", "K", "M", "N"};

// One line of JSON (no trailing newline), SI units, NaN as null; `utc_start` the Unix time of
// t = 0. The ice load of the estimated DoFs, its σ when `uncertainty`, the motion, the quality.
std::string estimate_json(const Estimate& e, const std::array<bool, 6>& dofs, bool uncertainty,
                          double utc_start);

// $PICEL,hhmmss.ss,X,Y,K,N,Q*HH  — the ice load, kN and kN·m to 0.1 (empty where the pipeline
//                                 does not estimate the DoF), Q the quality bits in hexadecimal;
// $PICES,hhmmss.ss,σX,σY,σK,σN*HH — its standard deviation (pipelines that report one).
// Both '\n'-terminated, each within NMEA's 82 characters for loads below 10⁸ kN.
std::string estimate_nmea(const Estimate& e, const std::array<bool, 6>& dofs, bool uncertainty,
                          double utc_start);

// Latencies in 10 µs bins up to 1 s (above: counted as over): flat memory however long the run.
class LatencyHistogram {
 public:
  void add(double seconds);
  long count() const { return count_; }
  double percentile(double p) const;  // s; NaN when empty
  double max() const { return max_; }

 private:
  static constexpr double kBin = 1e-5;
  std::vector<long> bins_ = std::vector<long>(100000, 0);
  long over_ = 0, count_ = 0;
  double max_ = 0.0;
};

}  // namespace iceload::live
