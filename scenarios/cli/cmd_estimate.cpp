// iceload estimate RUN_DIR...: replay a run directory's sensor logs (or those of several run
// directories of consecutive logs, as one) through a pipeline and write RUN_DIR/estimate.csv
// (the first one's).
#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/pipeline.hpp"
#include "iceload/estimator/run_log.hpp"
#include "progress.hpp"

namespace iceload::cli {

namespace {

struct EstimateArgs {
  std::vector<std::string> run_dirs;
  std::string pipeline = "paper";
  std::string options_file;
  std::string vessel_file;
  std::string output;
  bool quiet = false;
  bool progress = false;
  bool smooth = false;
};

void run_estimate(const EstimateArgs& args) {
  const std::vector<std::filesystem::path> run_dirs(args.run_dirs.begin(), args.run_dirs.end());
  for (const std::filesystem::path& dir : run_dirs) {
    if (!std::filesystem::is_directory(dir))
      throw InputError(fmt::format("{}: not a run directory", dir.string()));
  }
  const std::filesystem::path& run_dir = run_dirs.front();
  const std::filesystem::path vessel_path =
      args.vessel_file.empty() ? run_dir / "vessel.toml" : std::filesystem::path(args.vessel_file);
  if (!std::filesystem::exists(vessel_path)) {
    throw InputError(fmt::format("{}: file not found", vessel_path.string()));
  }
  const VesselParams vessel = parse_vessel_toml(vessel_path);
  const PipelineOptions options =
      args.options_file.empty() ? PipelineOptions{} : parse_pipeline_options(args.options_file);
  const std::filesystem::path out_path =
      args.output.empty() ? run_dir / "estimate.csv" : std::filesystem::path(args.output);
  ProgressBar bar("estimate", args.progress || (!args.quiet && isatty(fileno(stderr))));
  EstimateRequest request;
  request.pipeline = pipeline_kind(args.pipeline, "--pipeline");  // the name parsed once, here
  request.options = options;
  request.smooth = args.smooth;
  request.on_progress = [&](double f) { bar.update(f); };
  long events = 0;
  request.on_event = [&](double t, const std::string& message) {
    ++events;
    if (events <= 100) {
      bar.clear();
      fmt::print(stderr, "t = {:.2f} s: {}\n", t, message);
    } else if (events == 101) {
      fmt::print(stderr, "(further events not shown)\n");
    }
  };
  const EstimateSummary summary = estimate_run_directory(run_dirs, vessel, request, out_path);
  bar.finish();
  const RunLogStats& stats = summary.stats;
  const std::array<bool, 6>& dofs = summary.dofs;

  if (args.quiet) return;
  const double duration = stats.t_last - stats.t_first;
  const double wall = summary.wall;
  fmt::print("pipeline      {}{}\n", summary.pipeline, summary.smoothed ? " (smoothed)" : "");
  if (run_dirs.size() > 1)
    fmt::print("runs          {} run directories as one log, {} to {}\n", run_dirs.size(),
               run_dirs.front().string(), run_dirs.back().string());
  fmt::print(
      "log           {:.1f} s, {} IMU epochs x {} IMUs, {} GNSS, {} heading, {} wind, {} "
      "propulsion\n",
      duration, stats.imu_epochs, vessel.imus.size(), stats.gnss_fixes, stats.headings, stats.winds,
      stats.propulsions);
  fmt::print("estimates     {} rows -> {}\n", stats.estimates, out_path.string());
  fmt::print("speed         {:.2f} s wall, {:.0f}x real time\n", wall,
             wall > 0.0 ? duration / wall : 0.0);
  constexpr std::array<const char*, 6> names = {"surge X", "sway Y",  "heave Z",
                                                "roll K",  "pitch M", "yaw N"};
  constexpr std::array<const char*, 6> units = {"kN", "kN", "kN", "kN m", "kN m", "kN m"};
  for (int i = 0; i < 6; ++i) {
    if (!dofs[i]) continue;
    fmt::print("mean ice load {:<8} {:12.2f} {}\n", names[i], summary.mean_ice(i) / 1e3, units[i]);
  }
}

}  // namespace

void add_estimate_command(CLI::App& app) {
  auto args = std::make_shared<EstimateArgs>();
  CLI::App* cmd =
      app.add_subcommand("estimate",
                         "Estimate motion and loads from RUN_DIR/sensors and RUN_DIR/vessel.toml; "
                         "writes RUN_DIR/estimate.csv. Several RUN_DIRs of consecutive logs are "
                         "read as one log (the first one's vessel.toml and estimate.csv)");
  cmd->add_option("run_dir", args->run_dirs,
                  "Run directory (sensors/*.csv, vessel.toml), or several of consecutive logs: "
                  "with sensors/utc_start.txt in each, times on the first one's clock")
      ->required();
  cmd->add_option("--pipeline", args->pipeline,
                  fmt::format("Estimation pipeline ({})", fmt::join(pipeline_names(), ", ")))
      ->capture_default_str();
  cmd->add_option("--options", args->options_file, "Estimator options TOML (filter tuning)");
  cmd->add_option("--vessel", args->vessel_file,
                  "Vessel description (default the first RUN_DIR/vessel.toml)");
  cmd->add_option("-o,--output", args->output,
                  "Output CSV (default the first RUN_DIR/estimate.csv)");
  cmd->add_flag("--smooth", args->smooth,
                "Rauch-Tung-Striebel pass over the whole log: the smoothed ice load and its "
                "standard deviation (pipelines with a load filter: aided)");
  cmd->add_flag("-q,--quiet", args->quiet, "No summary and no progress bar");
  cmd->add_flag("--progress", args->progress, "Show the progress bar even when not on a terminal");
  cmd->callback([args] { run_estimate(*args); });
}

}  // namespace iceload::cli
