// How well the open water was found (docs/identification.md, "Finding open water"): the ice-free
// seconds of a detection against the truth's contact count (truth/loads.csv `contacts`). A second
// is truly ice-free when no truth row inside it has a contact, and truly open water when it lies
// in a run of at least `min_run` truly ice-free seconds (what identification can use; the
// isolated gaps between floes in pack ice are ice-free seconds but not open water).
#pragma once

#include <filesystem>
#include <vector>

namespace iceload::scenarios {

struct IceFreeScore {
  double seconds = 0.0;            // seconds scored (those the detection and the truth both cover)
  double true_ice_free = 0.0;      // seconds the truth has no contact in
  double detected_ice_free = 0.0;  // seconds the detection calls ice-free
  double both = 0.0;               // seconds both call ice-free
  double true_open_water = 0.0;    // truly ice-free seconds in runs of at least min_run
  double both_open_water = 0.0;    // of those, found
  // Of the seconds found, the truly ice-free share; of the truly ice-free (or open-water)
  // seconds, the share found.
  double precision() const { return detected_ice_free > 0.0 ? both / detected_ice_free : 1.0; }
  double recall() const { return true_ice_free > 0.0 ? both / true_ice_free : 1.0; }
  double open_water_recall() const {
    return true_open_water > 0.0 ? both_open_water / true_open_water : 1.0;
  }
};

// `second_t[i]` is the start of second i, `ice_free[i]` the detection's call for it. Seconds
// before `from` (s; the detector's settling time after the log's start) are not scored.
IceFreeScore score_ice_free(const std::filesystem::path& run_dir,
                            const std::vector<double>& second_t, const std::vector<bool>& ice_free,
                            double from = 0.0, double min_run = 30.0);

}  // namespace iceload::scenarios
