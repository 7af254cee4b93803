// iceload: the command line of the ice-load estimation testbed.
#include <fmt/format.h>

#include <exception>

#include "commands.hpp"
#include "iceload/estimator/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "iceload: estimate a ship's global ice load from IMUs, GNSS, heading, wind and "
      "propulsion logs, and test the estimate against simulated truth"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "iceload 0.1.0");
  iceload::cli::add_estimate_command(app);
  iceload::cli::add_calibrate_command(app);
  iceload::cli::add_report_command(app);
  iceload::cli::add_identify_command(app);
  iceload::cli::add_import_command(app);
  iceload::cli::add_live_command(app);
  iceload::cli::add_replay_command(app);
#ifdef ICELOAD_HAVE_SIMULATOR
  iceload::cli::add_simulate_command(app);
  iceload::cli::add_run_command(app);
  iceload::cli::add_score_command(app);
  iceload::cli::add_budget_command(app);
  iceload::cli::add_ship_command(app);
  iceload::cli::add_sweep_command(app);
  iceload::cli::add_design_command(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const iceload::InputError& e) {
    fmt::print(stderr, "iceload: error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "iceload: internal error: {}\n", e.what());
    return 2;
  }
  return 0;
}
