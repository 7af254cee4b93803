// Parsing of the run directory for reports.
#include "iceload/render/run_data.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"

namespace iceload::render {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kMotionColumns{"t", "roll", "pitch", "yaw", "u",
                                              "v", "w",    "p",     "q",   "r"};

// estimate.csv with the motion, the optional columns a report plots, and its ice DoFs.
Table read_estimate(const fs::path& est_file, std::vector<std::string>& dofs) {
  std::vector<std::string> optional{"ax",        "ay",        "az",        "alphax",
                                    "alphay",    "alphaz",    "roll_meas", "pitch_meas",
                                    "ax_uncomp", "ay_uncomp", "az_uncomp", "ax_meas",
                                    "ay_meas",   "az_meas",   "quality"};
  if (!fs::exists(est_file)) throw InputError(fmt::format("{}: file not found", est_file.string()));
  const std::vector<std::string> header = csv_header(est_file);
  for (int d = 0; d < 6; ++d) {
    if (std::find(header.begin(), header.end(), rundir::load_column("ice", d)) != header.end()) {
      dofs.push_back(rundir::kDofNames[static_cast<size_t>(d)]);
    }
    for (const char* comp : {"inertia", "prop", "hydro", "wind", "ice", "ice_sigma"}) {
      optional.push_back(rundir::load_column(comp, d));
    }
  }
  if (dofs.empty()) {
    throw InputError(
        fmt::format("{}: missing column 'ice_X' (no ice_* column at all)", est_file.string()));
  }
  return read_table(est_file, kMotionColumns, optional);
}

}  // namespace

RunData read_run(const fs::path& run_dir) {
  if (!fs::is_directory(run_dir)) {
    throw InputError(fmt::format("{}: not a run directory", run_dir.string()));
  }
  RunData run;
  run.dir = run_dir;
  run.estimate = read_estimate(run_dir / rundir::kEstimateFile, run.dofs);
  for (const char* name : rundir::kCompareNames) {
    const fs::path dir = run_dir / rundir::kCompareDir / name;
    if (!fs::exists(dir / rundir::kEstimateFile)) continue;
    ComparedRun c;
    c.name = name;
    c.estimate = read_estimate(dir / rundir::kEstimateFile, c.dofs);
    if (fs::exists(dir / rundir::kMetricsFile))
      c.metrics = read_metrics(dir / rundir::kMetricsFile);
    run.compared.push_back(std::move(c));
  }

  const fs::path truth_motion = run_dir / rundir::kTruthMotionFile;
  if (fs::exists(truth_motion)) {
    std::vector<std::string> req = kMotionColumns;
    for (const char* c : {"ax", "ay", "az"})
      req.emplace_back(c);
    run.motion = read_table(truth_motion, req, {"alphax", "alphay", "alphaz"});
  }
  const fs::path truth_loads = run_dir / rundir::kTruthLoadsFile;
  if (fs::exists(truth_loads)) {
    std::vector<std::string> req{"t"};
    std::vector<std::string> opt{"contacts"};
    for (const std::string& d : run.dofs)
      req.push_back("ice_" + d);
    for (int d = 0; d < 6; ++d) {
      for (const char* comp : {"prop", "hydro", "wind", "ice"})
        opt.push_back(rundir::load_column(comp, d));
    }
    run.loads = read_table(truth_loads, req, opt);
  }
  const fs::path metrics = run_dir / rundir::kMetricsFile;
  if (fs::exists(metrics)) run.metrics = read_metrics(metrics);
  run.has_scene = fs::exists(run_dir / rundir::kSceneDir / "hull_poses.csv");
  return run;
}

}  // namespace iceload::render
