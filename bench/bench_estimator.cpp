// Speed of the paper pipeline (issue 2, §4): a 2800 s, 100 Hz, four-IMU log must take ≤ 1 s on
// one core (≥ 2800× real time). Two measurements: the pipeline alone on samples in memory, and
// the whole `iceload estimate` path (CSV parsing, estimation, CSV writing) on a run directory.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include "iceload/estimator/paper_pipeline.hpp"
#include "iceload/estimator/run_log.hpp"
#include "support/synthetic_run.hpp"

namespace iceload {
namespace {

struct Recorded {
  std::vector<GnssFix> gnss;
  std::vector<HeadingSample> heading;
  std::vector<WindSample> wind;
  std::vector<PropulsionSample> prop;
  std::vector<ImuEpoch> imu;
};

test::SyntheticOptions mems_options(double duration) {
  test::SyntheticOptions so;
  so.duration = duration;
  so.sigma_accel = 0.02;
  so.sigma_gyro = 0.002;
  so.sigma_gnss = 1.0;
  so.sigma_heading = 0.1 * kDegToRad;
  return so;
}

// Sensor streams of one minute, replayed with shifted times to make any duration.
const Recorded& minute() {
  static const Recorded r = [] {
    Recorded rec;
    const test::AnalyticTrajectory traj;
    struct Sink {
      Recorded& r;
      void gnss(const GnssFix& f) { r.gnss.push_back(f); }
      void heading(const HeadingSample& s) { r.heading.push_back(s); }
      void wind(const WindSample& s) { r.wind.push_back(s); }
      void propulsion(const PropulsionSample& s) { r.prop.push_back(s); }
      void imu(const ImuEpoch& e, const test::TrajectoryPoint&) { r.imu.push_back(e); }
    };
    test::SyntheticRun(traj, oden_vessel(), mems_options(60.0)).generate(Sink{rec});
    return rec;
  }();
  return r;
}

void BM_PaperPipelineInMemory(benchmark::State& state) {
  const double duration = static_cast<double>(state.range(0));
  const Recorded& m = minute();
  VesselParams vessel = oden_vessel();
  vessel.gnss.has_origin = true;
  vessel.gnss.origin_lat_deg = 80.5;
  vessel.gnss.origin_lon_deg = 10.0;
  long epochs = 0;
  for (auto _ : state) {
    PaperPipeline p(vessel, PipelineOptions{});
    Estimate e;
    double sink = 0.0;
    epochs = 0;
    // Replays the minute (positions restart, which the filters see as a GNSS jump once a
    // minute: the cost per epoch is what is measured here, not accuracy).
    for (double offset = 0.0; offset < duration; offset += 60.0) {
      size_t g = 0, h = 0, w = 0, pr = 0;
      for (const ImuEpoch& src : m.imu) {
        while (g < m.gnss.size() && m.gnss[g].t <= src.t) {
          GnssFix f = m.gnss[g++];
          f.t += offset;
          p.on_gnss(f);
        }
        while (h < m.heading.size() && m.heading[h].t <= src.t) {
          HeadingSample s = m.heading[h++];
          s.t += offset;
          p.on_heading(s);
        }
        while (w < m.wind.size() && m.wind[w].t <= src.t) {
          WindSample s = m.wind[w++];
          s.t += offset;
          p.on_wind(s);
        }
        while (pr < m.prop.size() && m.prop[pr].t <= src.t) {
          PropulsionSample s = m.prop[pr++];
          s.t += offset;
          p.on_propulsion(s);
        }
        ImuEpoch epoch = src;
        epoch.t += offset;
        if (p.on_imu(epoch, e)) sink += e.ice(0);
        ++epochs;
      }
    }
    benchmark::DoNotOptimize(sink);
  }
  state.counters["epochs"] = static_cast<double>(epochs);
  state.counters["realtime_x"] = benchmark::Counter(
      duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperPipelineInMemory)->Arg(2800)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// The offline command's path: RunLog (CSV in) → pipeline → CsvWriter (estimate.csv out).
void BM_EstimateRunDirectory(benchmark::State& state) {
  const double duration = static_cast<double>(state.range(0));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("iceload_bench_run_" + std::to_string(state.range(0)));
  const test::AnalyticTrajectory traj;
  const test::SyntheticRun run(traj, oden_vessel(), mems_options(duration));
  if (!std::filesystem::exists(dir / "estimate_ready")) {
    std::filesystem::remove_all(dir);
    run.write_run_dir(dir);
    std::ofstream(dir / "estimate_ready") << "1";
  }
  const VesselParams vessel = parse_vessel_toml(dir / "vessel.toml");
  for (auto _ : state) {
    auto pipeline = make_pipeline("paper", vessel);
    RunLog log(dir, vessel);
    const EstimateLayout layout{pipeline->estimated_dofs(), pipeline->reports_uncertainty()};
    CsvWriter writer(dir / "estimate.csv", estimate_columns(layout));
    std::vector<double> row;
    log.play(*pipeline, [&](const Estimate& e) {
      estimate_row(e, layout, row);
      writer.row(row);
    });
    writer.commit();
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["max_rss_MiB"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  state.counters["realtime_x"] = benchmark::Counter(
      duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EstimateRunDirectory)
    ->Arg(280)
    ->Arg(2800)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace iceload

BENCHMARK_MAIN();
