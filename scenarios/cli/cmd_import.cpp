// iceload import nmea LOG... --imu FILE... --vessel VESSEL.toml -o RUN_DIR [--config IMPORT.toml]:
// a run directory from a ship's logged NMEA 0183 and IMU files (ingest/nmea_import.hpp,
// docs/nmea.md); prints what was read and what was skipped.
#include <fmt/format.h>

#include <string>
#include <vector>

#include "commands.hpp"
#include "iceload/ingest/nmea_import.hpp"

namespace iceload::cli {

void add_import_command(CLI::App& app) {
  CLI::App* import = app.add_subcommand("import", "Build a run directory from a real ship's logs");
  import->require_subcommand(1);
  CLI::App* nmea = import->add_subcommand(
      "nmea", "From logged NMEA 0183 (logger-stamped or not) and IMU files (t in UTC Unix s)");
  struct Args {
    std::vector<std::string> logs, imus;
    std::string vessel, output, config;
  };
  auto args = std::make_shared<Args>();
  nmea->add_option("logs", args->logs, "NMEA 0183 log files, read in this order")->required();
  nmea->add_option(
          "--imu", args->imus,
          "IMU files in vessel.toml's [[imu]] order (t,fx,fy,fz,wx,wy,wz; t in UTC Unix s)")
      ->required();
  nmea->add_option("--vessel", args->vessel, "Vessel description (vessel.toml)")->required();
  nmea->add_option("-o,--output", args->output, "Run directory to write")->required();
  nmea->add_option("--config", args->config,
                   "IMPORT.toml: talkers, shafts and handedness, pitch and rudder scales");
  nmea->callback([args] {
    ingest::ImportRequest rq;
    for (const std::string& l : args->logs)
      rq.nmea_logs.emplace_back(l);
    for (const std::string& f : args->imus)
      rq.imu_files.emplace_back(f);
    rq.vessel_file = args->vessel;
    rq.run_dir = args->output;
    if (!args->config.empty()) rq.config = ingest::parse_import_config(args->config);
    const ingest::ImportSummary s = ingest::import_nmea(rq);
    for (const std::string& line : s.lines())
      fmt::print("{}\n", line);
    fmt::print("run directory: {}\n", args->output);
  });
}

}  // namespace iceload::cli
