// The best layout of N IMUs among candidate points (`iceload design --candidates`, docs/design.md).
//
// Criterion (weighted A-optimality on the predicted ice-load covariance): the sum over the DoFs
// the aided pipeline estimates of (σ_d / s_d)², σ_d the predicted causal error at 0.2 Hz and s_d
// the expected ice-load spread of that DoF (kIceSpread), so that every DoF counts by its
// signal-to-noise ratio rather than its units. A layout that cannot run (the least squares'
// condition above the pipeline's limit) scores +∞.
// Algorithm: Fedorov exchange with restarts — from a start set, the best single swap of a member
// for a non-member until none improves; the starts are a greedy forward selection and
// `restarts` random subsets (seeded: the same candidates give the same answer).
#pragma once

#include <cstdint>
#include <vector>

#include "iceload/design/prediction.hpp"

namespace iceload::design {

// s_d: the standard deviation of the true ice load at 0.2 Hz on the paper's case (oden_miz, the
// truth's loads.csv over the scored 2740 s), X, Y, K, N in N and N m (docs/design.md).
struct IceSpread {
  std::array<double, 4> sigma{};
};
IceSpread paper_case_spread();

double criterion(const LayoutPrediction& p, const IceSpread& spread);

struct RankedLayout {
  std::vector<int> members;  // indices into the candidates, ascending
  double criterion = 0.0;
  double worst_one_lost = 0.0;  // the criterion with the worst single IMU lost (+∞: unusable)
  int worst_lost = -1;          // which member (index into the candidates)
};

struct OptimizeOptions {
  int imus = 4;
  int restarts = 8;
  uint64_t seed = 1;
  int keep = 5;  // distinct layouts ranked
};

struct OptimizeResult {
  std::vector<RankedLayout> ranking;  // best first, distinct layouts
  long evaluations = 0;
};

// InputError when there are fewer candidates than IMUs or fewer than three IMUs asked for.
OptimizeResult optimize_layout(const DesignModel& model, const std::vector<Vec3>& candidates,
                               const IceSpread& spread, const OptimizeOptions& options);

// The criterion of `members` and of each with one IMU lost (for layouts not from the optimiser).
RankedLayout rank_layout(const DesignModel& model, const std::vector<Vec3>& points,
                         std::vector<int> members, const IceSpread& spread);

}  // namespace iceload::design
