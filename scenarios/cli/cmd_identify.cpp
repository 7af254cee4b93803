// iceload identify RUN_DIR...: the told open-water model fitted to the logs' ice-free water
// (iceload/identification/identify.hpp); writes a vessel.toml both pipelines read.
#include <fmt/format.h>

#include <filesystem>

#include "commands.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/model_parameters.hpp"
#include "iceload/identification/identify.hpp"
#include "iceload/rundir/atomic.hpp"
#include "iceload/rundir/layout.hpp"

namespace iceload::cli {

namespace {

struct IdentifyArgs {
  std::vector<std::string> run_dirs;
  std::vector<double> from, to;
  std::vector<std::string> fix;
  std::string vessel_file, options_file, output;
  double min_open_water = 120.0;
  double max_sigma = 0.9;
  bool quiet = false;
};

void run_identify(const IdentifyArgs& a) {
  if (a.from.size() != a.to.size())
    throw InputError(fmt::format("identify: {} --from and {} --to: give them in pairs",
                                 a.from.size(), a.to.size()));
  identification::IdentifyOptions o;
  for (size_t k = 0; k < a.from.size(); ++k) {
    if (!(a.to[k] > a.from[k]))
      throw InputError(fmt::format("identify: window {} (--from {} --to {}) is empty", k + 1,
                                   a.from[k], a.to[k]));
    o.windows.push_back({a.from[k], a.to[k]});
  }
  o.fixed = a.fix;
  o.min_open_water = a.min_open_water;
  o.max_relative_sigma = a.max_sigma;
  const std::filesystem::path first(a.run_dirs.front());
  const std::filesystem::path vessel_path =
      a.vessel_file.empty() ? first / rundir::kVesselFile : std::filesystem::path(a.vessel_file);
  if (!std::filesystem::exists(vessel_path))
    throw InputError(fmt::format("{}: file not found", vessel_path.string()));
  const VesselParams told = parse_vessel_toml(vessel_path);
  for (const std::string& key : o.fixed)
    if (!model_parameter_info(key))
      throw InputError(fmt::format("--fix: unknown parameter '{}'", key));
  const PipelineOptions options =
      a.options_file.empty() ? PipelineOptions{} : parse_pipeline_options(a.options_file);
  std::vector<identification::OpenWaterLog> logs;
  for (const std::string& dir : a.run_dirs) {
    if (!std::filesystem::is_directory(dir))
      throw InputError(fmt::format("{}: not a run directory", dir));
    // Each log with its own sensors (vessel.toml of its run directory), the told model the same.
    VesselParams v = parse_vessel_toml(std::filesystem::path(dir) / rundir::kVesselFile);
    VesselParams model = told;
    model.imus = v.imus;
    model.gnss = v.gnss;
    logs.push_back(identification::record_open_water_log(dir, model, options));
  }
  const identification::Identification id = identification::identify(logs, told, o);
  const std::filesystem::path out =
      a.output.empty() ? first / rundir::kIdentifiedVesselFile : std::filesystem::path(a.output);
  rundir::write_file_atomic(out, vessel_to_toml(id.vessel));
  if (!a.quiet) fmt::print("{}", identification::format_identification(id));
  if (!a.quiet) fmt::print("\nwrote {}\n", out.string());
}

}  // namespace

void add_identify_command(CLI::App& app) {
  auto a = std::make_shared<IdentifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Fit the told open-water model (resistance, thrust deduction, wake, sway and yaw damping, "
      "rudder lift) to the logs' ice-free water; writes a vessel.toml with its covariance");
  cmd->add_option("run_dirs", a->run_dirs, "Run directories of one ship (pooled)")->required();
  cmd->add_option("--from", a->from, "Start of an open-water window, s (repeat with --to)");
  cmd->add_option("--to", a->to, "End of an open-water window, s");
  cmd->add_option("--fix", a->fix, "Hold a parameter at its told value (vessel.toml key)");
  cmd->add_option("--vessel", a->vessel_file, "Told vessel (default RUN_DIR/vessel.toml)");
  cmd->add_option("--options", a->options_file, "Estimator options TOML");
  cmd->add_option("--min-open-water", a->min_open_water, "Seconds of open water needed")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-sigma", a->max_sigma,
                  "Hold a parameter whose posterior σ exceeds this many prior σ (default 0.9)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("-o,--output", a->output,
                  "Identified vessel.toml (default RUN_DIR/vessel.identified.toml)");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing");
  cmd->callback([a] { run_identify(*a); });
}

}  // namespace iceload::cli
