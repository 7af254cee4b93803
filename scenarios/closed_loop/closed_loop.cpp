#include "iceload/scenarios/closed_loop.hpp"

#include <fmt/format.h>

#include "iceload/identification/identify.hpp"
#include "iceload/rundir/atomic.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/metrics.hpp"
#include "iceload/scenarios/ice_free_score.hpp"

namespace iceload::scenarios {

namespace fs = std::filesystem;

RunLogStats estimate_run(const fs::path& run_dir, const VesselParams& vessel,
                         const std::string& pipeline, const PipelineOptions& options,
                         const std::function<void(double)>& progress) {
  return estimate_run_directory(run_dir, vessel, pipeline, options, run_dir / rundir::kEstimateFile,
                                progress)
      .stats;
}

ClosedLoopResult run_closed_loop(const Scenario& s, const fs::path& run_dir,
                                 const ClosedLoopCallbacks& cb) {
  auto stage = [&](const char* name) {
    if (cb.stage) cb.stage(name);
  };
  fs::create_directories(run_dir);
  // Stale results of an earlier run must not be mistaken for this one's.
  for (const char* f : {rundir::kEstimateFile, rundir::kMetricsFile, rundir::kIdentifiedVesselFile,
                        rundir::kIdentificationFile})
    fs::remove(run_dir / f);
  fs::remove_all(run_dir / rundir::kCompareDir);
  ClosedLoopResult r;

  stage("simulate");
  r.simulation = sim::run_simulation(s.sim, run_dir, [&](double t, double duration) {
    if (cb.progress) cb.progress(t / duration);
  });
  // The estimator is told `s.told`; the simulator wrote the truth's own description beside it.
  VesselParams told = s.told;
  if (s.calibration != CalibrationMethod::none) {
    // The paper's first step: align the IMUs from the log itself (§4.2.1).
    stage("calibrate");
    const CalibrationAccumulator acc =
        accumulate_run(run_dir, told, CalibrationOptions{}, s.calibration_from, s.calibration_to);
    r.calibration = calibrate(acc, s.calibration);
    told = apply_calibration(told, *r.calibration);
  }
  rundir::write_file_atomic(run_dir / rundir::kVesselFile, vessel_to_toml(told));
  std::optional<IceFreeScore> ice_free;
  double fit_seconds = 0.0;
  if (s.identify) {
    // The ship learnt from the log's open water (the estimator's own data: sensors + vessel.toml).
    stage("identify");
    const identification::OpenWaterLog log =
        identification::record_open_water_log(run_dir, told, s.estimator);
    identification::IdentifyOptions options;
    const identification::IceFreeDetection found =
        identification::detect_ice_free(log, options.ice_free);
    options.windows = found.windows;
    const identification::Identification id = identification::identify({log}, told, options);
    ice_free = score_ice_free(run_dir, found.second_t, found.ice_free,
                              log.t.front() + options.ice_free.settle);
    fit_seconds = id.seconds;
    r.identified = id.vessel;
    rundir::write_file_atomic(run_dir / rundir::kIdentifiedVesselFile, vessel_to_toml(id.vessel));
    rundir::write_file_atomic(run_dir / rundir::kIdentificationFile,
                              identification::format_identification(id));
  }
  r.told = told;

  stage("estimate");
  EstimateRequest request;
  request.pipeline = s.pipeline;
  request.options = s.estimator;
  request.smooth = s.smooth;
  request.on_progress = cb.progress;
  request.on_event = cb.event;
  const EstimateSummary est = estimate_run_directory(run_dir, r.identified ? *r.identified : told,
                                                     request, run_dir / rundir::kEstimateFile);
  r.estimation = est.stats;
  r.estimate_wall = est.wall;

  stage("score");
  r.scores = score_run(run_dir, s.score);
  if (ice_free) {
    r.scores.identification = {true,
                               ice_free->precision(),
                               ice_free->recall(),
                               ice_free->true_ice_free,
                               ice_free->detected_ice_free,
                               fit_seconds};
  }
  rundir::write_metrics(r.scores, run_dir / rundir::kMetricsFile);
  return r;
}

}  // namespace iceload::scenarios
