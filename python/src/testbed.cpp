// simulate, score, run: the testbed through the library functions that `iceload simulate`,
// `iceload score` and `iceload run` call (scenarios/cli/cmd_simulate.cpp, cmd_score.cpp,
// cmd_run.cpp), with their checks of the overrides. Without the simulator
// (ICELOAD_BUILD_SIMULATOR=OFF) each raises a RuntimeError saying so.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "iceload/rundir/error.hpp"

#ifdef ICELOAD_HAVE_SIMULATOR
#include "iceload/render/report.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/scenarios/closed_loop.hpp"
#include "iceload/scenarios/scenario.hpp"
#include "iceload/scenarios/scoring.hpp"
#include "iceload/simulator/run.hpp"
#endif

namespace py = pybind11;
namespace fs = std::filesystem;

namespace iceload::python {

namespace {

using Events = std::vector<std::pair<double, std::string>>;

#ifdef ICELOAD_HAVE_SIMULATOR

// The overrides as the commands check them (named by the Python argument).
void check_seed(std::optional<long> seed) {
  if (seed && *seed < 0) throw InputError(fmt::format("seed: must be non-negative, got {}", *seed));
}
void check_duration(std::optional<double> duration) {
  if (duration && (!(*duration >= 0.0) || *duration > 1e6))
    throw InputError(fmt::format("duration: must be within [0, 1e6] s, got {}", *duration));
}

std::vector<double> to_vector(const Vec6& v) {
  return {v.data(), v.data() + 6};
}

py::dict to_dict(const sim::RunSummary& s) {
  py::dict d;
  d["simulated"] = s.simulated;
  d["wall"] = s.wall;
  d["steps"] = s.steps;
  d["max_active_floes"] = s.max_active_floes;
  d["floes_spawned"] = s.field.spawned;
  d["generated_concentration"] = s.field.generated_concentration;
  d["mean_ice"] = to_vector(s.mean_ice);
  d["mean_hydro"] = to_vector(s.mean_hydro);
  d["mean_prop"] = to_vector(s.mean_prop);
  d["mean_wind"] = to_vector(s.mean_wind);
  d["mean_speed"] = s.mean_speed;
  return d;
}

// `iceload simulate SCENARIO -o OUT [--seed N] [--duration S] [--noise-free]`.
sim::RunSummary simulate(const std::string& scenario, const std::string& out,
                         std::optional<long> seed, std::optional<double> duration,
                         bool noise_free) {
  check_seed(seed);
  check_duration(duration);
  // The closed loop's scenario format, so that every library scenario simulates as it is.
  sim::SimOptions o = scenarios::parse_scenario(scenario).sim;
  if (seed) o.run.seed = static_cast<uint64_t>(*seed);
  if (duration) o.run.duration = *duration;
  if (noise_free) o.sensors.noise_free = true;
  return sim::run_simulation(o, out);
}

// `iceload score RUN_DIR [--scenario F] [--skip S]`: metrics.json written, its text returned.
std::string score(const std::string& run_dir, const std::optional<std::string>& scenario,
                  std::optional<double> skip) {
  const fs::path dir(run_dir);
  // The scoring options come from the run's scenario (its thickness range for eq. (46)).
  const fs::path scenario_file = scenario ? fs::path(*scenario) : dir / rundir::kScenarioFile;
  scenarios::ScoreOptions o;
  if (fs::exists(scenario_file)) o = scenarios::parse_scenario(scenario_file).score;
  if (skip) o.skip = *skip;
  const scenarios::Scores s = scenarios::score_run(dir, o);
  scenarios::write_metrics_json(s, dir / rundir::kMetricsFile);
  return rundir::metrics_json(s);
}

struct RunArgs {
  std::string scenario, out;
  std::optional<std::string> pipeline;
  bool smooth = false;
  std::optional<long> seed;
  std::optional<double> duration;
  bool report = false;
};

struct RunOutcome {
  scenarios::ClosedLoopResult result;
  std::string metrics;  // metrics.json's text
  Events events;
};

// `iceload run SCENARIO -o OUT [--pipeline P] [--smooth] [--seed N] [--duration S]
// [--no-report]`.
RunOutcome run(const RunArgs& a) {
  check_seed(a.seed);
  check_duration(a.duration);
  const fs::path file(a.scenario);
  scenarios::Scenario s = scenarios::parse_scenario(file);
  if (a.seed) s.sim.run.seed = static_cast<uint64_t>(*a.seed);
  if (a.duration) s.sim.run.duration = *a.duration;
  if (a.pipeline) {
    s.pipeline = pipeline_kind(*a.pipeline, "pipeline");
    make_pipeline(s.pipeline, s.told, s.estimator);  // an unusable layout: error
  }
  if (a.smooth) s.smooth = true;
  if (s.smooth && !make_pipeline(s.pipeline, s.told, s.estimator)->can_smooth()) {
    throw InputError(
        fmt::format("smooth: pipeline '{}' cannot smooth (aided can)", to_string(s.pipeline)));
  }
  s.score.pipeline = std::string(to_string(s.pipeline)) + (s.smooth ? " --smooth" : "");
  const fs::path dir(a.out);
  fs::create_directories(dir);
  fs::copy_file(file, dir / rundir::kScenarioFile, fs::copy_options::overwrite_existing);
  RunOutcome outcome;
  scenarios::ClosedLoopCallbacks cb;
  cb.event = [&](double t, const std::string& message) { outcome.events.emplace_back(t, message); };
  outcome.result = scenarios::run_closed_loop(s, dir, cb);
  if (a.report) render::write_report(dir);
  outcome.metrics = rundir::metrics_json(outcome.result.scores);
  return outcome;
}

#else

[[noreturn]] void no_simulator(const char* what) {
  throw std::runtime_error(
      fmt::format("iceload.{}: this build of iceload has no simulator (configured with "
                  "ICELOAD_BUILD_SIMULATOR=OFF)",
                  what));
}

#endif

}  // namespace

void bind_testbed(py::module_& m) {
#ifdef ICELOAD_HAVE_SIMULATOR
  m.def(
      "simulate",
      [](const std::string& scenario, const std::string& out, std::optional<long> seed,
         std::optional<double> duration, bool noise_free) {
        sim::RunSummary s;
        {
          py::gil_scoped_release unlocked;
          s = simulate(scenario, out, seed, duration, noise_free);
        }
        return to_dict(s);
      },
      py::arg("scenario"), py::arg("out"), py::arg("seed"), py::arg("duration"),
      py::arg("noise_free"));
  m.def(
      "score",
      [](const std::string& run_dir, const std::optional<std::string>& scenario,
         std::optional<double> skip) {
        py::gil_scoped_release unlocked;
        return score(run_dir, scenario, skip);
      },
      py::arg("run_dir"), py::arg("scenario"), py::arg("skip"));
  m.def(
      "run",
      [](std::string scenario, std::string out, std::optional<std::string> pipeline, bool smooth,
         std::optional<long> seed, std::optional<double> duration, bool report) {
        const RunArgs a{.scenario = std::move(scenario),
                        .out = std::move(out),
                        .pipeline = std::move(pipeline),
                        .smooth = smooth,
                        .seed = seed,
                        .duration = duration,
                        .report = report};
        RunOutcome o;
        {
          py::gil_scoped_release unlocked;
          o = run(a);
        }
        const scenarios::ClosedLoopResult& r = o.result;
        py::dict d;
        d["metrics"] = o.metrics;
        d["simulation"] = to_dict(r.simulation);
        d["estimate_wall"] = r.estimate_wall;
        if (r.calibration) {
          std::vector<std::vector<double>> deltas;
          for (const ImuCalibration& c : r.calibration->imu) {
            const Vec3 deg = c.delta * kRadToDeg;
            deltas.push_back({deg.x(), deg.y(), deg.z()});
          }
          d["calibration"] = deltas;
        } else {
          d["calibration"] = py::none();
        }
        d["identified"] = r.identified.has_value();
        py::list events;
        for (auto& [t, message] : o.events)
          events.append(py::make_tuple(t, message));
        d["events"] = events;
        return d;
      },
      py::arg("scenario"), py::arg("out"), py::arg("pipeline"), py::arg("smooth"), py::arg("seed"),
      py::arg("duration"), py::arg("report"));
#else
  m.def("simulate", [](py::args, py::kwargs) { no_simulator("simulate"); });
  m.def("score", [](py::args, py::kwargs) { no_simulator("score"); });
  m.def("run", [](py::args, py::kwargs) { no_simulator("run"); });
#endif
}

}  // namespace iceload::python
