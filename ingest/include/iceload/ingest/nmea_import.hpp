// `iceload import nmea`: a run directory from a ship's logged NMEA 0183 and its IMU files
// (docs/nmea.md, "Import"). The data flow:
//   NMEA lines → sentences (nmea/sentence.hpp) → a UTC time per sentence (the time base)
//   → streams (gnss, heading, wind, propulsion, speed log) in SI → the run directory, t from 0.
// The time base is the logger stamp where the log has one; otherwise the UTC of GGA/RMC/ZDA/GST
// with the date of RMC/ZDA, a rollover at midnight when the UTC falls back by more than 12 h, and
// every untimed sentence (HDT, MWV, RPM, ...) placed between its timed neighbours in proportion
// to its line. IMU files carry UTC Unix seconds in `t`; one from a separate logger (not on IMU
// 1's epochs) is resampled onto them when it has IMU 1's rate, refused otherwise.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "iceload/estimator/vessel.hpp"

namespace iceload::ingest {

// IMPORT.toml (docs/nmea.md): what the NMEA alone does not say.
struct ImportConfig {
  // Talkers accepted per sentence type ("GGA" → {"GP", "GN"}); a type not listed: any talker.
  std::map<std::string, std::vector<std::string>> talkers;
  // RPM sentence numbers of the shafts (nmea.md: odd starboard, even port) and whether each
  // propeller is right-handed (turns clockwise, seen from astern, going ahead: NMEA's positive
  // rpm is then ahead); iceload's rpm is positive ahead.
  int shaft_starboard = 1, shaft_port = 2;
  bool starboard_right_handed = true, port_right_handed = false;  // outward turning
  double max_pitch_ratio = 1.0;                                   // P/D at 100 % pitch
  double rudder_scale = 1.0;                                      // degrees per RSA unit
  // IMU files whose epochs differ by more than this from IMU 1's are not on one grid (s).
  double imu_sync_tolerance = 1e-3;
};
ImportConfig parse_import_config(const std::filesystem::path& file);

struct ImportRequest {
  std::vector<std::filesystem::path> nmea_logs;  // read in this order
  std::vector<std::filesystem::path> imu_files;  // in vessel.toml's [[imu]] order
  std::filesystem::path vessel_file;
  std::filesystem::path run_dir;  // written atomically (RUN.tmp renamed at the end)
  ImportConfig config;
};

// What was read and what was skipped, and why.
struct ImportSummary {
  double utc_start = 0.0;  // Unix s of t = 0
  double duration = 0.0;   // s
  bool logger_stamps = false;
  std::map<std::string, long> sentences;  // read and used, by type
  std::map<std::string, long> skipped;    // by reason ("bad checksum", "MWV not relative", ...)
  long gnss = 0, headings = 0, winds = 0, propulsions = 0, speed_logs = 0, imu_epochs = 0;
  std::vector<std::string> notes;          // e.g. "midnight crossed at line 1234 of nav.nmea"
  std::vector<std::string> lines() const;  // the printed account
};

// Throws InputError naming file and line (or the IMU file and the measured offset) when the
// logs cannot make a run directory; nothing is then written.
ImportSummary import_nmea(const ImportRequest& request);

}  // namespace iceload::ingest
