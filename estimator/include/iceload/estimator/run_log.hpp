// Offline replay of a run directory (design.md, "The run directory"): the sensor CSVs are read
// row by row and merged by time into the streaming calls of a Pipeline. Memory is flat in log
// length. Samples of other streams at time t reach the pipeline before the IMU epoch at t.
// Several run directories of consecutive logs are one log (README, "Several run directories as
// one log"): each stream's files read in turn, on the first directory's clock.
#pragma once

#include <limits>

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "iceload/estimator/pipeline.hpp"
#include "iceload/rundir/csv.hpp"

namespace iceload {

// One row of a run directory's stream, in its file's columns and units (t first), as the
// pipelines' sample: the one conversion, shared by the offline replay and `iceload live`. For
// gnss.csv, the value index of its optional fix_quality and hdop columns (−1: absent).
GnssFix gnss_fix_of_row(std::span<const double> v, int fix_quality_index, int hdop_index);
HeadingSample heading_of_row(std::span<const double> v);
WindSample wind_of_row(std::span<const double> v);
PropulsionSample propulsion_of_row(std::span<const double> v);
SpeedLogSample speed_log_of_row(std::span<const double> v);

struct RunLogOptions {
  double imu_sync_tolerance = 1.0e-3;  // s: the k-th rows of all IMU files must agree this well
  // Let IMU streams have gaps, end early or read NaN (for pipelines that drop failed IMUs): an
  // epoch is then every IMU row within the tolerance of the earliest pending one, the others
  // marked not valid. Otherwise any of these is an InputError naming file and line.
  bool imu_faults = false;
  // Let the value columns of the other streams read NaN too (the ingestion guard drops those
  // samples, counted and flagged); the time column must be finite all the same.
  bool nan_samples = false;
};

struct RunLogStats {
  double t_first = 0.0, t_last = 0.0;
  long imu_epochs = 0, gnss_fixes = 0, headings = 0, winds = 0, propulsions = 0, estimates = 0;
  long speed_logs = 0;
};

class RunLog {
 public:
  // Opens every sensor file named by the vessel description; InputError on a missing file or
  // column (naming both).
  RunLog(const std::filesystem::path& run_dir, const VesselParams& vessel,
         RunLogOptions options = {});
  // Run directories of consecutive logs as one log (README, "Several run directories as one
  // log"): times shifted onto the first one's clock by their utc_start.txt; InputError on a mix
  // of with and without, or a file not starting after the previous one's last (naming both).
  RunLog(std::span<const std::filesystem::path> run_dirs, const VesselParams& vessel,
         RunLogOptions options = {});
  ~RunLog();

  // Feeds the whole log to `pipeline`; `on_estimate` receives every estimate; `on_progress`
  // (may be empty) receives the fraction of the IMU log consumed, about every 1 %.
  RunLogStats play(Pipeline& pipeline, const std::function<void(const Estimate&)>& on_estimate,
                   const std::function<void(double)>& on_progress = {});

 private:
  struct Streams;
  std::unique_ptr<Streams> s_;
  RunLogOptions options_;
};

// The offline estimate of a run directory: replay every sensor log through the named pipeline
// and write `out` (estimate.csv; temporary + rename, so a failure leaves nothing). InputError
// when the log produces no estimate at all.
struct EstimateSummary {
  RunLogStats stats;
  std::string pipeline;
  std::array<bool, 6> dofs{};
  bool smoothed = false;
  Vec6 mean_ice = Vec6::Zero();  // over the estimates, per DoF (NaN where not estimated)
  double wall = 0.0;             // s
};
//
// With `smooth` (pipelines with a load filter only), the causal pass keeps the load filter's
// history and an RTS pass replaces the ice load and its standard deviation in every row: the
// causal rows go to a temporary file first, so memory holds only the filter's history.
struct EstimateRequest {
  PipelineKind pipeline = PipelineKind::paper;
  PipelineOptions options;
  bool smooth = false;
  std::function<void(double)> on_progress;                     // fraction of the log
  std::function<void(double t, const std::string&)> on_event;  // pipeline events
};
EstimateSummary estimate_run_directory(const std::filesystem::path& run_dir,
                                       const VesselParams& vessel, const EstimateRequest& request,
                                       const std::filesystem::path& out);
// The same of run directories of consecutive logs, read as one (RunLog); the `utc` column is
// the first directory's UTC start + t.
EstimateSummary estimate_run_directory(std::span<const std::filesystem::path> run_dirs,
                                       const VesselParams& vessel, const EstimateRequest& request,
                                       const std::filesystem::path& out);
// The causal estimate with the default request but for pipeline, options and progress.
EstimateSummary estimate_run_directory(const std::filesystem::path& run_dir,
                                       const VesselParams& vessel, std::string_view pipeline,
                                       const PipelineOptions& options,
                                       const std::filesystem::path& out,
                                       const std::function<void(double)>& on_progress = {});

// The columns of estimate.csv for a pipeline's DoFs (with the uncertainty columns ice_sigma_*,
// nis_* and imus for pipelines that report them; the list is rundir::estimate_columns), and one
// row of it, in that order.
struct EstimateLayout {
  std::array<bool, 6> dofs{};
  bool uncertainty = false;
  // The UTC (Unix s) of t = 0 when the run directory has sensors/utc_start.txt (an imported
  // ship's log): a `utc` column after `t`. NaN: none.
  double utc_start = std::numeric_limits<double>::quiet_NaN();
};
std::vector<std::string> estimate_columns(const EstimateLayout& layout);
void estimate_row(const Estimate& e, const EstimateLayout& layout, std::vector<double>& row);

}  // namespace iceload
