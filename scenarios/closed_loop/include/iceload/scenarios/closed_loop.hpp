// The closed loop: simulate → estimate → score, into one run directory.
//   RUN/sensors/, RUN/vessel.toml        what the estimator sees (vessel.toml as told)
//   RUN/truth/, RUN/truth/vessel.toml    what only the simulation knows
//   RUN/estimate.csv, RUN/metrics.json, RUN/scenario.toml (a copy of the input)
//   RUN/compare/                         other pipelines on the same log (compare.hpp)
#pragma once

#include <filesystem>
#include <functional>

#include <optional>

#include "iceload/estimator/calibration.hpp"
#include "iceload/estimator/run_log.hpp"
#include "iceload/scenarios/scenario.hpp"
#include "iceload/simulator/run.hpp"

namespace iceload::scenarios {

struct ClosedLoopResult {
  sim::RunSummary simulation;
  std::optional<CalibrationResult> calibration;
  VesselParams told;  // what the estimator was told: RUN/vessel.toml (calibrated)
  // [estimator] identify: the told vessel fitted to the open water (RUN/vessel.identified.toml),
  // which the run's estimate is made with.
  std::optional<VesselParams> identified;
  RunLogStats estimation;
  double estimate_wall = 0.0;  // s
  Scores scores;
};

// `stage(name)` is called as each stage starts; `progress(fraction)` within a stage.
struct ClosedLoopCallbacks {
  std::function<void(const std::string&)> stage;
  std::function<void(double)> progress;
  std::function<void(double t, const std::string&)> event;  // the pipeline's events
};

// Runs the scenario into `run_dir` (created; files of a previous run there are replaced).
ClosedLoopResult run_closed_loop(const Scenario& scenario, const std::filesystem::path& run_dir,
                                 const ClosedLoopCallbacks& callbacks = {});

// Estimates RUN_DIR with a pipeline and writes RUN_DIR/estimate.csv (temp + rename).
RunLogStats estimate_run(const std::filesystem::path& run_dir, const VesselParams& vessel,
                         const std::string& pipeline, const PipelineOptions& options,
                         const std::function<void(double)>& progress = {});

}  // namespace iceload::scenarios
