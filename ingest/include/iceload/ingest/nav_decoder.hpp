// NMEA sentences → the run directory's streams (docs/nmea.md, "What each sentence becomes"):
// one definition of the conversion, shared by `iceload import nmea` (offline, over a whole log)
// and `iceload live` (a sentence at a time). A sentence with its time (Unix s) goes in; rows of
// gnss, heading, wind, propulsion or speed-log in the run directory's columns and units (t in
// Unix s first) come out, through a sink. Counts of what was used and skipped, by reason.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "iceload/ingest/nmea_import.hpp"
#include "iceload/nmea/sentence.hpp"

namespace iceload::ingest {

// The streams of a run directory that NMEA feeds, in the order offline replay breaks ties at
// one time (run_log.cpp: the speed log first, then propulsion, wind, heading, GNSS).
enum class NavStream { gnss, heading, wind, propulsion, speed_log };
const char* to_string(NavStream stream);

class NavSink {
 public:
  virtual ~NavSink() = default;
  // A new row (t first); false when it is not later than the stream's last row.
  virtual bool add(NavStream stream, std::vector<double> row) = 0;
  // A row of several sentences of one time (the RPM of each shaft): it replaces the stream's
  // last row when that has the same time, else as add().
  virtual bool set(NavStream stream, std::vector<double> row) = 0;
};

// Whether IMPORT.toml's [talkers] accept the sentence's talker for its type; the skip reason
// when not.
bool talker_accepted(const ImportConfig& config, const nmea::Sentence& s);
std::string talker_refused(const nmea::Sentence& s);

class NavDecoder {
 public:
  // `rudder_absent`: the log has no RSA at all, so the rudders are 0° (import sees the whole log;
  // live is told). `speed_log`: vessel.toml has a [speed_log], so VBW is used.
  NavDecoder(const ImportConfig& config, bool speed_log, bool rudder_absent);

  // One sentence at time t_unix: its rows to `sink`, and the counts.
  void add(double t_unix, const nmea::Sentence& s, NavSink& sink);

  std::map<std::string, long> used;     // sentences read and used, by type
  std::map<std::string, long> skipped;  // by reason

 private:
  const ImportConfig& config_;
  bool speed_log_;
  double rpm_stbd_, rpm_port_, pd_stbd_, pd_port_, rudder_stbd_, rudder_port_;
};

}  // namespace iceload::ingest
