// Scoring an estimate against the truth of a simulated run — the same for every pipeline.
// Per DoF: means and the relative error of the mean; after the same zero-phase low-pass applied
// to both (cutoffs below), RMSE, RMSE over the truth's standard deviation, and correlation.
// Motion: roll, pitch and heading, velocity and acceleration errors. And the paper's own check,
// the mean surge ice load against eq. (46) over the scenario's ice thickness range.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "iceload/estimator/load_models.hpp"
#include "iceload/estimator/lowpass.hpp"
#include "iceload/rundir/metrics.hpp"

namespace iceload::scenarios {

struct ScoreOptions {
  double skip = 60.0;                                 // s at the start left out (filter start-up)
  std::vector<double> cutoffs_hz = {0.05, 0.2, 1.0};  // zero-phase low-pass cutoffs
  double consistency_cutoff_hz = 1.0;                 // for the NEES of ice_sigma_*
  double mean_window = 100.0;                         // s, for the NEES of means
  ManagedIceParams managed_ice;                       // eq. (46) parameters (paper §5.4)
  std::array<double, 3> thickness = {0.7, 0.9, 1.2};  // m: low, mean, high for eq. (46)
  double beam = 31.2, length = 94.0;                  // m, eq. (46)
  std::string scenario, pipeline;                     // labels for metrics.json
};

// The scores are metrics.json's one type (iceload/rundir/metrics.hpp), under scoring's names.
using BandScore = rundir::BandMetrics;
using ConsistencyScore = rundir::ConsistencyMetrics;
using DofScore = rundir::DofMetrics;
using MotionScore = rundir::MotionMetrics;
using PalmerCroasdaleCheck = rundir::PalmerCroasdaleMetrics;
using Scores = rundir::Metrics;

// Reads RUN_DIR/estimate.csv, truth/motion.csv and truth/loads.csv, every column by name;
// InputError on a missing file or column (naming both).
Scores score_run(const std::filesystem::path& run_dir, const ScoreOptions& options);
// The same for another estimate of the run (e.g. RUN_DIR/compare/aided/estimate.csv).
Scores score_estimate(const std::filesystem::path& run_dir,
                      const std::filesystem::path& estimate_csv, const ScoreOptions& options);

// metrics.json (rundir::write_metrics: written to a temporary and renamed into place).
inline void write_metrics_json(const Scores& scores, const std::filesystem::path& file) {
  rundir::write_metrics(scores, file);
}
// The summary table printed by `iceload run` and `iceload score`.
std::string format_scores(const Scores& scores);

// The zero-phase low-pass (iceload::lowpass_zero_phase, estimator/lowpass.hpp) is the one the
// report plots with.

}  // namespace iceload::scenarios
