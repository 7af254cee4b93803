// The replay of a run directory (estimator/run_log.hpp): the input is the sensor files, in the
// order imu1..imu4, gnss, heading, wind, propulsion and (optional) speed_log, separated by lines
// "%%", played into a pipeline that only checks the merge's promises, with and without IMU
// faults allowed: epochs in increasing time, every other sample after the previous epoch and
// not after the next, finite readings where they must be.
#include <array>
#include <cmath>

#include "checking_pipeline.hpp"
#include "fuzz_support.hpp"
#include "iceload/estimator/run_log.hpp"
#include "iceload/rundir/layout.hpp"

using namespace iceload;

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
      fuzz::CheckingPipeline pipeline(faults, !faults);
      RunLogOptions options;
      options.imu_faults = faults;
      RunLog log(dir.path(), vessel, options);
      log.play(pipeline, [](const Estimate&) {});
    });
  }
  return 0;
}
