// The replay of a run directory (estimator/run_log.hpp): the input is the sensor files, in the
// order imu1..imu4, gnss, heading, wind, propulsion and (optional) speed_log, separated by lines
// "%%", played into a pipeline that only checks the merge's promises, with and without IMU
// faults allowed: epochs in increasing time, every other sample after the previous epoch and
// not after the next, finite readings where they must be.
#include <array>
#include <cmath>

#include "fuzz_support.hpp"
#include "iceload/estimator/run_log.hpp"
#include "iceload/rundir/layout.hpp"

namespace {

using namespace iceload;

class CheckingPipeline : public Pipeline {
 public:
  explicit CheckingPipeline(bool faults) : faults_(faults) {}
  PipelineKind kind() const override { return PipelineKind::aided; }
  std::array<bool, 6> estimated_dofs() const override { return {}; }
  void on_gnss(const GnssFix& f) override { sample(f.t); }
  void on_heading(const HeadingSample& s) override { sample(s.t); }
  void on_wind(const WindSample& s) override { sample(s.t); }
  void on_propulsion(const PropulsionSample& s) override { sample(s.t); }
  void on_speed_log(const SpeedLogSample& s) override { sample(s.t); }
  bool tolerates_imu_faults() const override { return faults_; }
  bool on_imu(const ImuEpoch& e, Estimate& out) override {
    // the epoch's promises
    if (!(e.t > last_epoch_)) fuzz::finding("IMU epochs do not increase");
    if (pending_sample_ > e.t) fuzz::finding("a sample later than the epoch it precedes");
    int valid = 0;
    for (int k = 0; k < e.count; ++k) {
      if (!e.valid[k]) continue;
      ++valid;
      const bool finite = e.imu[k].f_s.allFinite() && e.imu[k].omega_s.allFinite();
      if (!finite && !faults_) fuzz::finding("a non-finite IMU reading without faults allowed");
    }
    if (valid == 0 || (!faults_ && valid != e.count)) fuzz::finding("an epoch of missing IMUs");
    last_epoch_ = e.t;
    pending_sample_ = -INFINITY;
    out.t = e.t;
    return true;
  }

 private:
  void sample(double t) {
    if (!std::isfinite(t) || t <= last_epoch_) fuzz::finding("a sample before its epoch");
    pending_sample_ = std::max(pending_sample_, t);
  }
  bool faults_;
  double last_epoch_ = -INFINITY, pending_sample_ = -INFINITY;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string_view> parts = fuzz::split_parts(fuzz::as_text(data, size));
  const fuzz::ScratchDir dir;
  VesselParams vessel = oden_vessel();
  vessel.imus.resize(4);
  std::vector<std::string> files;
  for (int k = 0; k < 4; ++k) {
    vessel.imus[static_cast<size_t>(k)].file = rundir::imu_file(k + 1);
    files.push_back(rundir::imu_file(k + 1));
  }
  for (const char* f : {rundir::kGnssFile, rundir::kHeadingFile, rundir::kWindFile,
                        rundir::kPropulsionFile, rundir::kSpeedLogFile})
    files.emplace_back(f);
  vessel.speed_log.present = parts.size() > 8;
  vessel.speed_log.file = rundir::kSpeedLogFile;
  for (size_t i = 0; i < parts.size() && i < files.size(); ++i)
    dir.write(files[i], parts[i]);
  // the merge, strict and with IMU faults allowed
  for (const bool faults : {false, true}) {
    fuzz::refusal_is_fine([&] {
      CheckingPipeline pipeline(faults);
      RunLogOptions options;
      options.imu_faults = faults;
      RunLog log(dir.path(), vessel, options);
      log.play(pipeline, [](const Estimate&) {});
    });
  }
  return 0;
}
