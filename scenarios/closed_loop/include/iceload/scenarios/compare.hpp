// `iceload run --compare`: the same simulated log estimated by the paper pipeline, the aided
// pipeline and the aided smoother, each kept apart with its score:
//   RUN/compare/<name>/estimate.csv, RUN/compare/<name>/metrics.json   (name: paper, aided,
//   smoothed)
// The run's own estimate.csv and metrics.json (the scenario's pipeline) are left as they are.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "iceload/scenarios/closed_loop.hpp"

namespace iceload::scenarios {

struct ComparedEstimate {
  std::string name;  // folder under RUN/compare/
  PipelineKind pipeline = PipelineKind::paper;
  bool smooth = false;
  Scores scores;
  double wall = 0.0;  // s, the estimation (0 when the run's own estimate was reused)
};

// The estimates, in the order they are made and printed; the identified ones only when the
// closed loop identified its ship.
struct ComparedPipeline {
  const char* name;
  PipelineKind pipeline;
  bool smooth;
  bool identified;  // told the identified vessel (vessel.identified.toml)
};
// The names are rundir::kCompareNames, in the same order.
inline constexpr ComparedPipeline kComparedPipelines[] = {
    {"paper", PipelineKind::paper, false, false},
    {"aided", PipelineKind::aided, false, false},
    {"smoothed", PipelineKind::aided, true, false},
    {"paper_identified", PipelineKind::paper, false, true},
    {"aided_identified", PipelineKind::aided, false, true},
    {"smoothed_identified", PipelineKind::aided, true, true}};

// Estimates `run_dir` (a finished closed loop of `scenario`) with each of kComparedPipelines,
// told `told` (the closed loop's calibrated vessel, ClosedLoopResult::told) and the scenario's
// [estimator] options, and scores each with the scenario's scoring options. Where the run's own
// pipeline is one of them, its estimate.csv is copied instead of estimated again (the estimate is
// deterministic). Replaces RUN/compare/.
// `identified`: the identified vessel (ClosedLoopResult::identified), or none.
std::vector<ComparedEstimate> compare_pipelines(const Scenario& scenario,
                                                const std::filesystem::path& run_dir,
                                                const VesselParams& told,
                                                const std::optional<VesselParams>& identified,
                                                const ClosedLoopCallbacks& callbacks = {});

// One table: per DoF the mean error (kN or kN·m, and % of the true mean) and per low-pass band
// NRMSE / correlation, the estimates side by side ("–" where one does not estimate the DoF).
std::string format_comparison(const std::vector<ComparedEstimate>& compared);

}  // namespace iceload::scenarios
