// How well the open water was found (docs/identification.md, "Finding open water"): the ice-free
// seconds of a detection against the truth's contact count (truth/loads.csv `contacts`). A second
// is truly ice-free when no truth row inside it has a contact.
#pragma once

#include <filesystem>
#include <vector>

namespace iceload::scenarios {

struct IceFreeScore {
  double seconds = 0.0;            // seconds scored (those the detection and the truth both cover)
  double true_ice_free = 0.0;      // seconds the truth has no contact in
  double detected_ice_free = 0.0;  // seconds the detection calls ice-free
  double both = 0.0;               // seconds both call ice-free
  double precision() const { return detected_ice_free > 0.0 ? both / detected_ice_free : 1.0; }
  double recall() const { return true_ice_free > 0.0 ? both / true_ice_free : 1.0; }
};

// `second_t[i]` is the start of second i, `ice_free[i]` the detection's call for it.
IceFreeScore score_ice_free(const std::filesystem::path& run_dir,
                            const std::vector<double>& second_t, const std::vector<bool>& ice_free);

}  // namespace iceload::scenarios
