// A whole simulation run: steps the World and writes the run directory of design.md —
// sensors/*.csv, vessel.toml (what the estimator is told) and truth/*.csv. Every file is written
// to a temporary and renamed into place only when the run completes, so a failed run leaves no
// half-written output.
#pragma once

#include <filesystem>
#include <functional>

#include "iceload/simulator/world.hpp"

namespace iceload::sim {

struct RunSummary {
  double simulated = 0.0;  // s
  double wall = 0.0;       // s
  long steps = 0;
  FieldStats field;
  Vec6 mean_ice = Vec6::Zero(), mean_hydro = Vec6::Zero(), mean_prop = Vec6::Zero(),
       mean_wind = Vec6::Zero();
  double mean_speed = 0.0;  // m/s surge
  int max_active_floes = 0;
};

// `progress(t, duration)` is called about once per simulated second.
using ProgressFn = std::function<void(double, double)>;

RunSummary run_simulation(const SimOptions& options, const std::filesystem::path& run_dir,
                          const ProgressFn& progress = {});

// The vessel description written to vessel.toml, what an operator knows: the ship's particulars
// and the paper's nominal coefficients of `[vessel]`, the GNSS origin, the IMU files with NOMINAL
// installation angles (the misalignments stay unknown), and [seakeeping]. With the independent
// truth the lever arms are as surveyed (true + `truth.survey_sigma` noise) and [seakeeping] has
// the stability booklet's values (GM_T, IMO's roll period, nominal damping), not the hull's;
// with `truth.model = estimator` the true lever arms and the hull's own roll model.
VesselParams told_vessel(const SimOptions& options);

// truth/vessel.toml: the ship as built (true lever arms, the hull's mass properties and roll
// model); its hydrodynamic coefficients are the told ones (the independent physics: ship.toml).
VesselParams true_vessel(const SimOptions& options);

}  // namespace iceload::sim
