// The closed-loop scenario file (TOML): the simulation (the simulator's tables: [run],
// [autopilot], [wind], [ice], [sensors], [hull]), the truth ship ([vessel]), what the estimator
// is told and how it runs ([estimator]), and how it is scored ([score]). Every key has a default,
// so an empty file is a valid scenario. Errors name the file, the line and the key.
// Schema: docs/scenarios.md.
#pragma once

#include <filesystem>
#include <string>

#include "iceload/estimator/calibration.hpp"
#include "iceload/estimator/pipeline.hpp"
#include "iceload/scenarios/scoring.hpp"
#include "iceload/simulator/options.hpp"

namespace iceload::scenarios {

struct Scenario {
  std::string name;  // [scenario] name, or the file's stem
  std::string description;
  sim::SimOptions sim;  // the truth: simulation, ship, sensors
  PipelineKind pipeline = PipelineKind::paper;
  bool smooth = false;          // RTS smoothing over the whole log (pipelines that can: aided)
  PipelineOptions estimator;    // filter tuning
  VesselParams told;            // what the estimator is told (the truth + [estimator.vessel])
  bool model_mismatch = false;  // [estimator.vessel] changed anything
  // IMU misalignment calibration before estimating (paper §4.2.1): grid (the paper's),
  // closed-form or none, over [calibration_from, calibration_to] s of the log.
  CalibrationMethod calibration = CalibrationMethod::grid;
  double calibration_from = 0.0, calibration_to = 1e12;
  // Open-water identification before estimating ([estimator] identify = "open-water"): the told
  // model fitted to the log's ice-free water (iceload identify), then the estimate with it.
  bool identify = false;
  ScoreOptions score;
};

Scenario parse_scenario(const std::filesystem::path& file);
Scenario parse_scenario_text(std::string_view text, const std::string& source_name,
                             const std::filesystem::path& base_dir = {});

}  // namespace iceload::scenarios
