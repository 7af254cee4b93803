// metrics.json: the scores of an estimate against the truth (scenarios/scoring computes them),
// as ONE type with its writer and its reader. The writer's bytes are the file's format (2-space
// indented JSON, keys in the order below, a NaN written as null); read_metrics(write_metrics(m))
// gives m back and writing it again gives the same bytes.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace iceload::rundir {

struct BandMetrics {
  double cutoff_hz = 0.0;  // the key in the file, formatted "{:g}" ("0.05", "1")
  double rmse = 0.0;       // N or N·m
  double nrmse = 0.0;      // RMSE / std(truth), both low-passed
  double corr = 0.0;       // Pearson correlation of the low-passed series
};

// Honesty of the reported uncertainty (pipelines that write ice_sigma_*): the estimate and the
// truth low-passed at the consistency cutoff, their difference normalised by ice_sigma.
struct ConsistencyMetrics {
  bool available = false;   // the "consistency" block is written (and was read) only when true
  double cutoff_hz = 0.0;   // "cutoff_hz"
  double nees = 0.0;        // "nees": mean of (error / σ)²: 1 if σ is right, < 1 conservative
  double coverage = 0.0;    // "coverage_2sigma": fraction with |error| ≤ 2σ (0.954 if Gaussian)
  double mean_sigma = 0.0;  // "mean_sigma", N or N·m
  // The σ of the mean over windows of `mean_window` s (ice_sigma_slow_* held fully correlated,
  // the rest averaging over 1 s): "nees_of_means" of (mean error / σ of the mean)² over the
  // "windows" whole windows of the scored part. Written when windows > 0.
  double mean_window = 0.0;    // "mean_window_s"
  long windows = 0;            // "windows"
  double nees_of_means = 0.0;  // "nees_of_means"
};

struct DofMetrics {
  std::string dof;  // X, Y, Z, K, M or N
  double mean_true = 0.0, mean_est = 0.0, mean_rel_error = 0.0;
  std::vector<BandMetrics> bands;
  ConsistencyMetrics consistency;
};

struct MotionMetrics {
  double roll_deg_rmse = 0.0, pitch_deg_rmse = 0.0, heading_deg_rmse = 0.0;
  double velocity_rmse = 0.0;   // m/s, |v_b error|
  double accel_rmse = 0.0;      // m/s², |a_b error| at the log rate
  double accel_rmse_1hz = 0.0;  // m/s², both low-passed at 1 Hz
  double pitch_deg_max = 0.0;   // largest |pitch error|, deg
};
// The motion block's (key, value) pairs in file order.
std::vector<std::pair<const char*, double>> motion_fields(const MotionMetrics& m);

struct PalmerCroasdaleMetrics {
  std::array<double, 3> thickness{};  // m: low, mean, high
  std::array<double, 3> load{};       // N, eq. (46) (a resistance: positive)
  double mean_est_surge = 0.0;        // N, −mean(ice_X) of the estimate (resistance positive)
  double mean_true_surge = 0.0;       // N, −mean(ice_X) of the truth
};

// The open-water identification of a closed loop ([estimator] identify): the ice-free seconds
// found against the truth's contacts ("identification" block; written when available).
struct IdentificationMetrics {
  bool available = false;
  double precision = 0.0, recall = 0.0;                 // of the ice-free seconds
  double true_ice_free = 0.0, detected_ice_free = 0.0;  // s
  double fit_seconds = 0.0;                             // s of open water the fit used
};

struct Metrics {
  std::string scenario, pipeline;
  double duration = 0.0, skip = 0.0;  // s
  long samples = 0;
  std::vector<DofMetrics> dofs;  // in X Y Z K M N order
  MotionMetrics motion;
  PalmerCroasdaleMetrics palmer_croasdale;
  IdentificationMetrics identification;
};

// The file's text, and the file itself (atomically: rundir/atomic.hpp).
std::string metrics_json(const Metrics& m);
void write_metrics(const Metrics& m, const std::filesystem::path& file);

// Reads metrics.json leniently (reports read hand-made and older files): InputError when the
// file cannot be opened or is not JSON; a number that is absent, null or not a number reads as
// NaN (a three-element array as three NaN), a string as empty, samples as 0, an absent
// consistency block as available = false; DoFs other than the six are ignored.
Metrics read_metrics(const std::filesystem::path& file);
// The same from the file's text, `source_name` standing for the file in messages.
Metrics parse_metrics_text(std::string_view contents, const std::string& source_name);

}  // namespace iceload::rundir
