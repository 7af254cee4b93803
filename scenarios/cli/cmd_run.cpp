// iceload run SCENARIO: simulate → estimate → score (→ report), the testbed's closed loop.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "commands.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/render/report.hpp"
#include "iceload/scenarios/closed_loop.hpp"
#include "iceload/scenarios/compare.hpp"
#include "progress.hpp"

namespace iceload::cli {

namespace {

struct RunArgs {
  std::string scenario;
  std::string out;
  long seed = -1;
  double duration = -1.0;
  bool quiet = false;
  bool no_report = false;
  bool animate = false;
  std::string pipeline;
  bool smooth = false;
  bool compare = false;
};

void run(const RunArgs& a) {
  const std::filesystem::path file(a.scenario);
  scenarios::Scenario s = scenarios::parse_scenario(file);
  if (a.seed >= 0) s.sim.run.seed = static_cast<uint64_t>(a.seed);
  if (a.duration > 0.0) s.sim.run.duration = a.duration;
  if (!a.pipeline.empty()) {
    s.pipeline = pipeline_kind(a.pipeline, "--pipeline");  // the name parsed once, here
    make_pipeline(s.pipeline, s.told, s.estimator);        // an unusable layout: error
  }
  if (a.smooth) s.smooth = true;
  if (s.smooth && !make_pipeline(s.pipeline, s.told, s.estimator)->can_smooth()) {
    throw InputError(
        fmt::format("--smooth: pipeline '{}' cannot smooth (aided can)", to_string(s.pipeline)));
  }
  s.score.pipeline = std::string(to_string(s.pipeline)) + (s.smooth ? " --smooth" : "");
  const std::filesystem::path dir =
      a.out.empty() ? std::filesystem::path("runs") / s.name : std::filesystem::path(a.out);
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(file, dir / "scenario.toml",
                             std::filesystem::copy_options::overwrite_existing);

  std::unique_ptr<ProgressBar> bar;
  scenarios::ClosedLoopCallbacks cb;
  cb.stage = [&](const std::string& name) {
    bar.reset();
    if (!a.quiet) bar = std::make_unique<ProgressBar>(fmt::format("{:<9}", name));
  };
  cb.progress = [&](double f) {
    if (bar) bar->update(f);
  };
  long events = 0;
  cb.event = [&](double t, const std::string& message) {
    if (a.quiet || ++events > 100) return;
    if (bar) bar->clear();
    fmt::print(stderr, "t = {:.2f} s: {}\n", t, message);
  };
  const scenarios::ClosedLoopResult r = scenarios::run_closed_loop(s, dir, cb);
  // The three pipelines on the same log, before the report (which overlays them).
  std::vector<scenarios::ComparedEstimate> compared;
  if (a.compare) compared = scenarios::compare_pipelines(s, dir, r.told, r.identified, cb);
  bar.reset();
  if (!a.no_report) {
    if (!a.quiet) fmt::print(stderr, "report ...\n");
    render::ReportOptions ro;
    ro.animate = a.animate;
    render::write_report(dir, ro);
  }
  if (a.quiet) return;
  fmt::print(
      "simulated {:.0f} s in {:.1f} s ({:.1f}x real time), up to {} floes; estimated in "
      "{:.2f} s\n",
      r.simulation.simulated, r.simulation.wall,
      r.simulation.simulated / std::max(r.simulation.wall, 1e-9), r.simulation.max_active_floes,
      r.estimate_wall);
  if (s.sim.ice.enabled) {
    fmt::print("ice concentration: asked {:.2f}, generated {:.2f}\n", s.sim.ice.concentration,
               r.simulation.field.generated_concentration);
  }
  if (r.calibration) {
    fmt::print("calibration ({}):", to_string(r.calibration->method));
    for (size_t k = 0; k < r.calibration->imu.size(); ++k) {
      const Vec3 d = r.calibration->imu[k].delta * kRadToDeg;
      fmt::print(" IMU{} ({:+.2f}, {:+.2f}, {:+.2f})°", k + 1, d.x(), d.y(), d.z());
    }
    fmt::print("\n");
  }
  fmt::print("{}", scenarios::format_scores(r.scores));
  if (a.compare) fmt::print("{}", scenarios::format_comparison(compared));
  if (s.model_mismatch) fmt::print("model mismatch: the estimator was told [estimator.vessel]\n");
  fmt::print("results: {}/ (metrics.json, estimate.csv, truth/, sensors/{}{})\n", dir.string(),
             a.compare ? ", compare/" : "", a.no_report ? "" : ", report/index.html");
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Closed loop: simulate SCENARIO, estimate, score against the truth (metrics.json)");
  cmd->add_option("scenario", a->scenario, "Scenario file (TOML, docs/scenarios.md)")->required();
  cmd->add_option("-o,--output", a->out, "Run directory (default runs/<scenario name>)");
  cmd->add_option("--seed", a->seed, "Override [run] seed");
  cmd->add_option("--duration", a->duration, "Override [run] duration, s");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress and no summary");
  cmd->add_flag("--no-report", a->no_report, "Skip the HTML report");
  cmd->add_flag("--animate", a->animate, "Also render an animation into the report");
  cmd->add_option("--pipeline", a->pipeline, "Override [estimator] pipeline");
  cmd->add_flag("--smooth", a->smooth, "Override [estimator] smooth: RTS-smoothed estimate");
  cmd->add_flag("--compare", a->compare,
                "Also estimate the log with paper, aided and aided --smooth into RUN/compare/ "
                "and print them side by side");
  cmd->callback([a] { run(*a); });
}

}  // namespace iceload::cli
