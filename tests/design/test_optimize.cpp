// The layout optimiser against brute force, and the ranking's invariants.
#include <gtest/gtest.h>

#include <cmath>

#include "iceload/design/optimize.hpp"
#include "iceload/estimator/error.hpp"

namespace iceload {
namespace {

design::SensorNoise mems_white() {
  design::SensorNoise s;
  s.accel.noise_density = 6.0e-4;
  s.gyro.noise_density = 1.2e-4;
  return s;
}

// Ten points of Oden's hull, far apart and close together, on three decks.
std::vector<Vec3> points() {
  return {{-45, 10, 7}, {-45, -10, -5}, {-25, 0, 2},  {-5, 10, -5}, {-5, -10, 7},
          {1, 1, 0},    {15, 0, 2},     {35, 10, -5}, {35, -10, 7}, {45, 0, 2}};
}

TEST(DesignOptimize, FindsTheBruteForceOptimum) {
  const design::DesignModel model(oden_vessel(), mems_white());
  const std::vector<Vec3> c = points();
  const design::IceSpread spread = design::paper_case_spread();
  // Every 4 of 10 (210 layouts).
  double best = INFINITY;
  std::vector<int> best_set;
  for (int a = 0; a < 10; ++a)
    for (int b = a + 1; b < 10; ++b)
      for (int d = b + 1; d < 10; ++d)
        for (int e = d + 1; e < 10; ++e) {
          const double v = design::criterion(model.predict({c[a], c[b], c[d], c[e]}), spread);
          if (v < best) best = v, best_set = {a, b, d, e};
        }
  const design::OptimizeResult r = design::optimize_layout(model, c, spread, {});
  ASSERT_FALSE(r.ranking.empty());
  EXPECT_NEAR(r.ranking.front().criterion, best, 1e-12 * best);
  EXPECT_LT(r.evaluations, 210 * 20);
  // Ranked best first; distinct; losing an IMU never helps.
  for (size_t k = 1; k < r.ranking.size(); ++k) {
    EXPECT_LE(r.ranking[k - 1].criterion, r.ranking[k].criterion);
    EXPECT_NE(r.ranking[k - 1].members, r.ranking[k].members);
  }
  for (const design::RankedLayout& x : r.ranking)
    EXPECT_GE(x.worst_one_lost, x.criterion);
}

TEST(DesignOptimize, ThreeImusAndRefusals) {
  const design::DesignModel model(oden_vessel(), mems_white());
  design::OptimizeOptions o;
  o.imus = 3;
  const design::OptimizeResult r =
      design::optimize_layout(model, points(), design::paper_case_spread(), o);
  ASSERT_FALSE(r.ranking.empty());
  EXPECT_EQ(r.ranking.front().members.size(), 3u);
  // With one of three lost the aided pipeline cannot run.
  EXPECT_TRUE(std::isinf(r.ranking.front().worst_one_lost));
  o.imus = 2;
  EXPECT_THROW(design::optimize_layout(model, points(), design::paper_case_spread(), o),
               InputError);
  o.imus = 11;
  EXPECT_THROW(design::optimize_layout(model, points(), design::paper_case_spread(), o),
               InputError);
}

TEST(DesignOptimize, PathsOfTheAidedPipelinesOnly) {
  const design::DesignModel model(oden_vessel(), mems_white());
  const design::LayoutPrediction p =
      model.predict({{1.6, 0.97, -0.6}, {33, -1.25, 5}, {-15.2, -10, 7}, {-47.81, 3.975, 1}});
  for (size_t k = 0; k < design::kPaths; ++k) {
    EXPECT_GT(p.aided.path_sigma[0][1][k], 0.0);
    EXPECT_TRUE(std::isnan(p.paper.path_sigma[0][1][k]));
  }
  // The direct path of the aided causal pipeline: the virtual accelerometer's white noise through
  // the surge mass and the load filter, about m_x σ_f √(2 ∫ |H|² |L|² df / f_s) — its order.
  EXPECT_LT(p.aided.path_sigma[0][1][0], p.aided.sigma[0][1]);
}

}  // namespace
}  // namespace iceload
