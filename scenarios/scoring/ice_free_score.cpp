#include "iceload/scenarios/ice_free_score.hpp"

#include <algorithm>
#include <cmath>

#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/table.hpp"

namespace iceload::scenarios {

IceFreeScore score_ice_free(const std::filesystem::path& run_dir,
                            const std::vector<double>& second_t, const std::vector<bool>& ice_free,
                            double from, double min_run) {
  const rundir::Table loads =
      rundir::read_table(run_dir / rundir::kTruthLoadsFile, {"t", "contacts"});
  const std::vector<double>& t = loads.at("t");
  const std::vector<double>& contacts = loads.at("contacts");
  IceFreeScore s;
  if (second_t.empty() || t.empty()) return s;
  // Per detection second, whether any truth row in it has a contact, and whether it has rows.
  const double t0 = second_t.front();
  std::vector<char> touched(second_t.size(), 0), covered(second_t.size(), 0);
  for (size_t i = 0; i < t.size(); ++i) {
    const double k = std::floor(t[i] - t0);
    if (k < 0.0 || k >= static_cast<double>(second_t.size())) continue;
    const auto s_idx = static_cast<size_t>(k);
    covered[s_idx] = 1;
    if (contacts[i] > 0.0) touched[s_idx] = 1;
  }
  // Runs of truly ice-free seconds; those of at least min_run are open water.
  std::vector<char> open(second_t.size(), 0);
  for (size_t k = 0; k < second_t.size();) {
    if (!covered[k] || touched[k]) {
      ++k;
      continue;
    }
    size_t e = k;
    while (e < second_t.size() && covered[e] && !touched[e])
      ++e;
    if (static_cast<double>(e - k) >= min_run)
      std::fill(open.begin() + static_cast<long>(k), open.begin() + static_cast<long>(e), 1);
    k = e;
  }
  for (size_t k = 0; k < second_t.size(); ++k) {
    if (!covered[k] || second_t[k] < from) continue;
    s.seconds += 1.0;
    const bool truly = !touched[k];
    s.true_ice_free += truly;
    s.detected_ice_free += ice_free[k];
    s.both += truly && ice_free[k];
    s.true_open_water += open[k];
    s.both_open_water += open[k] && ice_free[k];
  }
  return s;
}

}  // namespace iceload::scenarios
