#include "iceload/design/optimize.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "iceload/estimator/error.hpp"

namespace iceload::design {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Vec3> points_of(const std::vector<Vec3>& candidates, const std::vector<int>& members) {
  std::vector<Vec3> l;
  l.reserve(members.size());
  for (int i : members)
    l.push_back(candidates[static_cast<size_t>(i)]);
  return l;
}

}  // namespace

IceSpread paper_case_spread() {
  // σ of the truth's ice load low-passed at 0.2 Hz (zero phase), oden_miz, seed 2015, t ≥ 60 s.
  return IceSpread{{201.1e3, 211.9e3, 1.838e6, 4.698e6}};
}

double criterion(const LayoutPrediction& p, const IceSpread& spread) {
  if (!p.aided.available) return kInf;
  double c = 0.0;
  for (size_t d = 0; d < 4; ++d) {
    if (!p.aided.estimated[d]) continue;
    const double r = p.aided.sigma[d][1] / spread.sigma[d];  // the 0.2 Hz band
    c += r * r;
  }
  return c;
}

RankedLayout rank_layout(const DesignModel& model, const std::vector<Vec3>& points,
                         std::vector<int> members, const IceSpread& spread) {
  std::sort(members.begin(), members.end());
  RankedLayout r;
  r.members = members;
  r.criterion = criterion(model.predict(points_of(points, members)), spread);
  r.worst_one_lost = -kInf;
  for (size_t k = 0; k < members.size(); ++k) {
    std::vector<int> fewer = members;
    fewer.erase(fewer.begin() + static_cast<long>(k));
    const double c =
        fewer.size() >= 3 ? criterion(model.predict(points_of(points, fewer)), spread) : kInf;
    if (c > r.worst_one_lost) {
      r.worst_one_lost = c;
      r.worst_lost = members[k];
    }
  }
  return r;
}

OptimizeResult optimize_layout(const DesignModel& model, const std::vector<Vec3>& candidates,
                               const IceSpread& spread, const OptimizeOptions& o) {
  const int m = static_cast<int>(candidates.size());
  if (o.imus < 3) throw InputError(fmt::format("design: --imus {} (at least three)", o.imus));
  if (m < o.imus)
    throw InputError(fmt::format("design: {} candidate points for {} IMUs", m, o.imus));
  OptimizeResult result;
  auto score = [&](const std::vector<int>& members) {
    ++result.evaluations;
    return criterion(model.predict(points_of(candidates, members)), spread);
  };
  // Fedorov exchange from `start` to a local optimum.
  auto exchange = [&](std::vector<int> set) {
    double best = score(set);
    for (;;) {
      double best_swap = best;
      int out = -1, in = -1;
      std::vector<bool> member(static_cast<size_t>(m), false);
      for (int i : set)
        member[static_cast<size_t>(i)] = true;
      for (size_t k = 0; k < set.size(); ++k)
        for (int j = 0; j < m; ++j) {
          if (member[static_cast<size_t>(j)]) continue;
          std::vector<int> trial = set;
          trial[k] = j;
          const double c = score(trial);
          if (c < best_swap * (1.0 - 1e-12)) {
            best_swap = c;
            out = static_cast<int>(k);
            in = j;
          }
        }
      if (out < 0) break;
      set[static_cast<size_t>(out)] = in;
      best = best_swap;
    }
    std::sort(set.begin(), set.end());
    return std::pair{set, best};
  };

  std::vector<std::vector<int>> starts;
  // Greedy: the best usable triple from a seed pair, then the best addition each time.
  {
    std::vector<int> set;
    double best = kInf;
    std::vector<int> best_triple;
    // Triples are many (m³/6); the greedy start takes the farthest pair and the best third.
    int a = 0, b = 1;
    double far = -1.0;
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) {
        const double d =
            (candidates[static_cast<size_t>(i)] - candidates[static_cast<size_t>(j)]).squaredNorm();
        if (d > far) far = d, a = i, b = j;
      }
    set = {a, b};
    while (static_cast<int>(set.size()) < o.imus) {
      int pick = -1;
      best = kInf;
      for (int j = 0; j < m; ++j) {
        if (std::find(set.begin(), set.end(), j) != set.end()) continue;
        std::vector<int> trial = set;
        trial.push_back(j);
        const double c = trial.size() >= 3 ? score(trial) : 0.0;
        if (pick < 0 || c < best) best = c, pick = j;
      }
      set.push_back(pick);
    }
    starts.push_back(set);
  }
  std::mt19937_64 rng(o.seed);
  std::vector<int> all(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i)
    all[static_cast<size_t>(i)] = i;
  for (int r = 0; r < o.restarts; ++r) {
    std::shuffle(all.begin(), all.end(), rng);
    starts.emplace_back(all.begin(), all.begin() + o.imus);
  }

  std::set<std::vector<int>> seen;
  std::vector<std::pair<std::vector<int>, double>> optima;
  for (const auto& s : starts) {
    auto [set, c] = exchange(s);
    if (std::isfinite(c) && seen.insert(set).second) optima.emplace_back(set, c);
  }
  std::sort(optima.begin(), optima.end(),
            [](const auto& x, const auto& y) { return x.second < y.second; });
  // Fewer distinct optima than asked for: the best one-swap neighbours of the best fill the list
  // (the runners-up an engineer would weigh against it).
  if (!optima.empty() && static_cast<int>(optima.size()) < o.keep) {
    const std::vector<int> best = optima.front().first;
    std::vector<std::pair<std::vector<int>, double>> near;
    for (size_t k = 0; k < best.size(); ++k)
      for (int j = 0; j < m; ++j) {
        if (std::find(best.begin(), best.end(), j) != best.end()) continue;
        std::vector<int> trial = best;
        trial[k] = j;
        std::sort(trial.begin(), trial.end());
        if (seen.count(trial)) continue;
        const double c = score(trial);
        if (std::isfinite(c)) near.emplace_back(trial, c);
      }
    std::sort(near.begin(), near.end(),
              [](const auto& x, const auto& y) { return x.second < y.second; });
    for (const auto& n : near) {
      if (static_cast<int>(optima.size()) >= o.keep) break;
      if (seen.insert(n.first).second) optima.push_back(n);
    }
    std::sort(optima.begin(), optima.end(),
              [](const auto& x, const auto& y) { return x.second < y.second; });
  }
  for (const auto& [set, c] : optima) {
    if (static_cast<int>(result.ranking.size()) >= o.keep) break;
    result.ranking.push_back(rank_layout(model, candidates, set, spread));
  }
  if (result.ranking.empty())
    throw InputError("design: no usable layout among the candidates (every one is degenerate)");
  return result;
}

}  // namespace iceload::design
