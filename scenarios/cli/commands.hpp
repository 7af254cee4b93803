// Each subcommand of `iceload` registers itself on the app; the callback runs it.
// A command reports user-input errors by throwing iceload::InputError; main() prints the message
// and exits with status 1.
#pragma once

#include <CLI/CLI.hpp>

namespace iceload::cli {

void add_estimate_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_identify_command(CLI::App& app);
void add_import_command(CLI::App& app);
void add_live_command(CLI::App& app);
void add_replay_command(CLI::App& app);
#ifdef ICELOAD_HAVE_SIMULATOR
void add_simulate_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_score_command(CLI::App& app);
void add_budget_command(CLI::App& app);
void add_ship_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_design_command(CLI::App& app);
#endif

}  // namespace iceload::cli
