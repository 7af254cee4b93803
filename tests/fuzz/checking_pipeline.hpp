// The pipeline the merging fuzz targets play into (fuzz_run_log.cpp, fuzz_live.cpp): it checks
// only what a merge promises — epochs in increasing time, every other sample after the previous
// epoch and not after the next, at least one IMU per epoch (all of them unless IMU faults are
// allowed), finite readings where they must be — and reports a broken promise as a finding.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "fuzz_support.hpp"
#include "iceload/estimator/pipeline.hpp"

namespace iceload::fuzz {

class CheckingPipeline : public Pipeline {
 public:
  // `faults`: IMUs may be missing from an epoch; `finite_valid`: an IMU marked valid must read
  // finite values (the live receiver's promise; the replay's only without faults).
  CheckingPipeline(bool faults, bool finite_valid) : faults_(faults), finite_valid_(finite_valid) {}
  PipelineKind kind() const override { return PipelineKind::aided; }
  std::array<bool, 6> estimated_dofs() const override { return {}; }
  void on_gnss(const GnssFix& f) override { sample(f.t); }
  void on_heading(const HeadingSample& s) override { sample(s.t); }
  void on_wind(const WindSample& s) override { sample(s.t); }
  void on_propulsion(const PropulsionSample& s) override { sample(s.t); }
  void on_speed_log(const SpeedLogSample& s) override { sample(s.t); }
  bool tolerates_imu_faults() const override { return faults_; }
  bool on_imu(const ImuEpoch& e, Estimate& out) override {
    if (!std::isfinite(e.t) || !(e.t > last_epoch_)) finding("IMU epochs do not increase");
    if (pending_sample_ > e.t) finding("a sample later than the epoch it precedes");
    int valid = 0;
    for (int k = 0; k < e.count; ++k) {
      if (!e.valid[k]) continue;
      ++valid;
      const bool finite = e.imu[k].f_s.allFinite() && e.imu[k].omega_s.allFinite();
      if (!finite && finite_valid_) finding("a non-finite reading of a valid IMU");
    }
    if (valid == 0 || (!faults_ && valid != e.count)) finding("an epoch of missing IMUs");
    last_epoch_ = e.t;
    pending_sample_ = -INFINITY;
    out.t = e.t;
    return true;
  }

 private:
  void sample(double t) {
    if (!std::isfinite(t) || t <= last_epoch_) finding("a sample before its epoch");
    pending_sample_ = std::max(pending_sample_, t);
  }
  bool faults_, finite_valid_;
  double last_epoch_ = -INFINITY, pending_sample_ = -INFINITY;
};

}  // namespace iceload::fuzz
