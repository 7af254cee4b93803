// iceload budget RUN_DIR: the error budget of an estimate, term by term (scoring/budget.hpp).
#include <fmt/format.h>

#include "commands.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/scenarios/budget.hpp"
#include "iceload/scenarios/scenario.hpp"

namespace iceload::cli {

namespace {

struct BudgetArgs {
  std::string run_dir;
  std::string estimate;  // default RUN_DIR/estimate.csv
  std::string scenario;
  std::string
      vessel;  // default: RUN_DIR/vessel.identified.toml if the run has one, else vessel.toml
  double skip = -1.0;
  double cutoff = 0.2;
};

void budget(const BudgetArgs& a) {
  const std::filesystem::path dir(a.run_dir);
  const std::filesystem::path scenario_file =
      a.scenario.empty() ? dir / "scenario.toml" : std::filesystem::path(a.scenario);
  double skip = 60.0;
  if (std::filesystem::exists(scenario_file))
    skip = scenarios::parse_scenario(scenario_file).score.skip;
  if (a.skip >= 0.0) skip = a.skip;
  const std::filesystem::path estimate =
      a.estimate.empty() ? dir / rundir::kEstimateFile : std::filesystem::path(a.estimate);
  // The model the estimate was made with: a closed loop that identified its ship estimated with
  // the identified vessel.
  std::filesystem::path vessel = a.vessel;
  if (vessel.empty()) {
    vessel = std::filesystem::exists(dir / rundir::kIdentifiedVesselFile)
                 ? dir / rundir::kIdentifiedVesselFile
                 : dir / rundir::kVesselFile;
  }
  const VesselParams told = parse_vessel_toml(vessel);
  fmt::print(
      "{}", scenarios::format_budget(scenarios::error_budget(dir, told, estimate, skip, a.cutoff)));
}

}  // namespace

void add_budget_command(CLI::App& app) {
  auto a = std::make_shared<BudgetArgs>();
  CLI::App* cmd = app.add_subcommand(
      "budget",
      "Error budget of RUN_DIR's estimate: the told models on the true motion against the "
      "truth's loads, term by term, and what estimation adds");
  cmd->add_option("run_dir", a->run_dir, "Run directory (simulated: it has truth/)")->required();
  cmd->add_option("--estimate", a->estimate, "Estimate CSV (default RUN_DIR/estimate.csv)");
  cmd->add_option("--scenario", a->scenario, "Scenario file (default RUN_DIR/scenario.toml)");
  cmd->add_option("--vessel", a->vessel,
                  "The vessel the estimate was made with (default RUN_DIR/vessel.identified.toml "
                  "when the run identified its ship, else RUN_DIR/vessel.toml)");
  cmd->add_option("--skip", a->skip, "Seconds at the start left out");
  cmd->add_option("--cutoff", a->cutoff, "Low-pass cutoff of the RMS column, Hz")
      ->check(CLI::PositiveNumber);
  cmd->callback([a] { budget(*a); });
}

}  // namespace iceload::cli
