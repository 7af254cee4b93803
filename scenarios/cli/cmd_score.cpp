// iceload score RUN_DIR: score an existing estimate against the run's truth (metrics.json).
#include <fmt/format.h>

#include "commands.hpp"
#include "iceload/identification/identify.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/scenarios/ice_free_score.hpp"
#include "iceload/scenarios/scenario.hpp"

namespace iceload::cli {

namespace {

struct ScoreArgs {
  std::string run_dir;
  std::string scenario;
  double skip = -1.0;
  bool ice_free = false;
};

// The open water `iceload identify` would find in the log, against the truth's contacts.
void score_ice_free(const std::filesystem::path& dir) {
  const VesselParams told = parse_vessel_toml(dir / rundir::kVesselFile);
  const identification::OpenWaterLog log = identification::record_open_water_log(dir, told);
  const identification::IceFreeOptions o;
  const identification::IceFreeDetection d = identification::detect_ice_free(log, o);
  const scenarios::IceFreeScore s =
      scenarios::score_ice_free(dir, d.second_t, d.ice_free, log.t.front() + o.settle);
  fmt::print(
      "ice-free seconds: {:.0f} true, {:.0f} found, {:.0f} both, of {:.0f}: precision {:.3f}, "
      "recall {:.3f}; open water (runs of 30 s or more): {:.0f} s, recall {:.3f}; {} window(s) "
      "(scored after the first {:g} s)\n",
      s.true_ice_free, s.detected_ice_free, s.both, s.seconds, s.precision(), s.recall(),
      s.true_open_water, s.open_water_recall(), d.windows.size(), o.settle);
}

void score(const ScoreArgs& a) {
  const std::filesystem::path dir(a.run_dir);
  if (a.ice_free) return score_ice_free(dir);
  // The scoring options come from the run's scenario (its thickness range for eq. (46)).
  const std::filesystem::path scenario_file =
      a.scenario.empty() ? dir / "scenario.toml" : std::filesystem::path(a.scenario);
  scenarios::ScoreOptions o;
  if (std::filesystem::exists(scenario_file)) o = scenarios::parse_scenario(scenario_file).score;
  if (a.skip >= 0.0) o.skip = a.skip;
  const scenarios::Scores s = scenarios::score_run(dir, o);
  scenarios::write_metrics_json(s, dir / "metrics.json");
  fmt::print("{}", scenarios::format_scores(s));
}

}  // namespace

void add_score_command(CLI::App& app) {
  auto a = std::make_shared<ScoreArgs>();
  CLI::App* cmd = app.add_subcommand(
      "score", "Score RUN_DIR/estimate.csv against RUN_DIR/truth; writes RUN_DIR/metrics.json");
  cmd->add_option("run_dir", a->run_dir, "Run directory")->required();
  cmd->add_option("--scenario", a->scenario, "Scenario file (default RUN_DIR/scenario.toml)");
  cmd->add_option("--skip", a->skip, "Seconds at the start left out of the score");
  cmd->add_flag("--ice-free", a->ice_free,
                "Score the open water iceload identify finds against the truth's contacts "
                "instead (writes nothing)");
  cmd->callback([a] { score(*a); });
}

}  // namespace iceload::cli
