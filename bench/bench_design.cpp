// The design tool's speed (issue: a layout evaluated in ≤ 10 ms, an optimisation over 50
// candidates in ≤ 10 s): the model built once, one layout's prediction, the optimiser on
// scenarios/design/oden_candidates.csv. Results: docs/performance.md, "The design tool".
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "iceload/design/optimize.hpp"
#include "iceload/design/prediction.hpp"

namespace {

using namespace iceload;

design::SensorNoise mems() {
  design::SensorNoise s;
  s.grade = "mems";
  s.accel = {60.0 * 9.80665e-6, 40.0 * 9.80665e-6, 100.0, 2.0e-5};
  s.gyro = {0.007 * kDegToRad, 8.0 * kDegToRad / 3600.0, 100.0, 1.0e-6};
  return s;
}

std::vector<Vec3> table1() {
  std::vector<Vec3> l;
  for (const ImuMount& m : oden_vessel().imus)
    l.push_back(m.lever_arm_b);
  return l;
}

std::vector<Vec3> candidates() {
  std::ifstream in(std::string(ICELOAD_SOURCE_DIR) + "/scenarios/design/oden_candidates.csv");
  std::vector<Vec3> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
    std::stringstream ss(line);
    Vec3 p;
    char comma;
    ss >> p.x() >> comma >> p.y() >> comma >> p.z();
    out.push_back(p);
  }
  return out;
}

void BM_DesignModelBuild(benchmark::State& state) {
  const VesselParams v = oden_vessel();
  for (auto _ : state)
    benchmark::DoNotOptimize(design::DesignModel(v, mems()));
}
BENCHMARK(BM_DesignModelBuild)->Unit(benchmark::kMillisecond);

void BM_DesignPredictLayout(benchmark::State& state) {
  const design::DesignModel model(oden_vessel(), mems());
  const std::vector<Vec3> l = table1();
  for (auto _ : state)
    benchmark::DoNotOptimize(model.predict(l));
}
BENCHMARK(BM_DesignPredictLayout)->Unit(benchmark::kMillisecond);

void BM_DesignOptimize50(benchmark::State& state) {
  const design::DesignModel model(oden_vessel(), mems());
  const std::vector<Vec3> c = candidates();
  long evaluations = 0;
  for (auto _ : state) {
    const design::OptimizeResult r =
        design::optimize_layout(model, c, design::paper_case_spread(), design::OptimizeOptions{});
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["candidates"] = static_cast<double>(c.size());
  state.counters["evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_DesignOptimize50)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
