// The error budget of an ice-load estimate (docs/accuracy.md, "Error budget"): where the error
// of the mean and of the slow load comes from, term by term. Every ice load is what is left of
// Newton's law, ice = inertia − hydro − thrust − rudder − wind − restoring, so the estimate's
// error splits into
//   model error  — the told models (vessel.toml) evaluated on the truth's own motion, the logged
//                  actuators and the logged wind, against the truth's components (truth/loads.csv):
//                  each term's contribution to the ice-load error, with the sign it enters with;
//   estimation   — the estimate against those told models on the true motion: what sensing,
//                  filtering and kinematics add.
// Their sum is the estimate's error, exactly. The told inertia is Newton's full left-hand side
// (the aided pipeline's, newton_inertia_load); the paper pipeline's diagonal (1.1 m, 2.0 m, I_zz)
// differs by the Coriolis terms, which land in its estimation part.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "iceload/estimator/vessel.hpp"

namespace iceload::scenarios {

// One term's contribution to the ice-load error in X, Y, N: mean over the scored window and
// RMS after the zero-phase low-pass at `cutoff_hz`.
struct BudgetTerm {
  std::string name;
  std::array<double, 3> mean{}, rms{};  // N, N, N m
};

struct ErrorBudget {
  double skip = 60.0;        // s left out at the start
  double cutoff_hz = 0.2;    // of the RMS
  bool rudder_split = true;  // the truth logs its rudders apart (rudder_* of truth/loads.csv)
  // inertia, hydro, thrust, rudder, wind, restoring; then "model" (their sum), "estimation",
  // and "total" (= model + estimation = estimate − truth).
  std::vector<BudgetTerm> terms;
  const BudgetTerm& term(const std::string& name) const;
};

// From RUN_DIR's truth/, sensors/propulsion.csv and sensors/wind.csv, the told vessel and an
// estimate (its ice_X, ice_Y, ice_N; the time base). InputError naming file and column.
ErrorBudget error_budget(const std::filesystem::path& run_dir, const VesselParams& told,
                         const std::filesystem::path& estimate_csv, double skip,
                         double cutoff_hz = 0.2);

// The table printed by `iceload budget`, kN and kN m.
std::string format_budget(const ErrorBudget& budget);

}  // namespace iceload::scenarios
