// Bad data in a well-formed log (issue "Logs from real sensors"): every probe is survived by
// both pipelines — the estimate stays finite, the degraded rows carry their `quality` bit, and
// the end-of-run summary counts it. The synthetic run has the MEMS noise the pipelines are told.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "iceload/estimator/imu_fault_detector.hpp"
#include "iceload/estimator/ingestion.hpp"
#include "iceload/estimator/load_models.hpp"
#include "iceload/estimator/pipeline.hpp"
#include "support/analytic_trajectory.hpp"
#include "support/synthetic_run.hpp"

namespace iceload {
namespace {

// What a probe does to the streams before the pipeline sees them.
struct Probe {
  std::function<void(GnssFix&, bool& keep)> gnss = [](GnssFix&, bool&) {};
  std::function<void(HeadingSample&)> heading = [](HeadingSample&) {};
  std::function<void(PropulsionSample&)> propulsion = [](PropulsionSample&) {};
  std::function<void(WindSample&)> wind = [](WindSample&) {};
  std::function<void(ImuEpoch&)> imu = [](ImuEpoch&) {};
};

struct Outcome {
  long rows = 0;
  bool finite = true;
  double max_abs_load = 0.0;                              // surge, sway, yaw: N, N, N·m
  std::vector<std::pair<double, std::uint32_t>> quality;  // per row
  std::vector<std::string> events;
  double rms_pitch_deg = 0.0, rms_surge_speed = 0.0, max_position_error = 0.0;
  long rows_with(std::uint32_t bits, double from = -1e9, double to = 1e9) const {
    return std::count_if(quality.begin(), quality.end(), [&](const auto& q) {
      return (q.second & bits) && q.first >= from && q.first < to;
    });
  }
  // The first row at or after t0 with a bit of `bits`; NaN when there is none.
  double first_with(std::uint32_t bits, double t0) const {
    for (const auto& q : quality)
      if (q.first >= t0 && (q.second & bits)) return q.first;
    return std::nan("");
  }
  bool said(const std::string& needle) const {
    return std::any_of(events.begin(), events.end(),
                       [&](const std::string& e) { return e.find(needle) != std::string::npos; });
  }
};

test::SyntheticOptions mems(double duration) {
  test::SyntheticOptions so;
  so.duration = duration;
  so.sigma_accel = 0.006;  // 60 µg/√Hz at 100 Hz
  so.sigma_gyro = 1.2e-3;
  so.sigma_gnss = 0.5;
  so.sigma_heading = 0.1 * kDegToRad;
  return so;
}

// Runs the probe through a pipeline made by make_pipeline (so through the ingestion guard);
// motion errors over [score_from, end).
Outcome run(PipelineKind kind, const Probe& probe, double duration = 200.0,
            double score_from = 60.0) {
  const test::AnalyticTrajectory traj{test::TrajectoryParams{}};
  const test::SyntheticRun synthetic(traj, oden_vessel(), mems(duration));
  std::unique_ptr<Pipeline> p = make_pipeline(kind, synthetic.vessel());
  Outcome o;
  p->set_event_sink(
      [&](double t, const std::string& m) { o.events.push_back(fmt::format("{:.2f} {}", t, m)); });
  long scored = 0;
  struct Sink {
    Pipeline& p;
    const Probe& probe;
    Outcome& o;
    long& scored;
    double from;
    void gnss(GnssFix f) {
      bool keep = true;
      probe.gnss(f, keep);
      if (keep) p.on_gnss(f);
    }
    void heading(HeadingSample h) {
      probe.heading(h);
      p.on_heading(h);
    }
    void wind(WindSample w) {
      probe.wind(w);
      p.on_wind(w);
    }
    void propulsion(PropulsionSample q) {
      probe.propulsion(q);
      p.on_propulsion(q);
    }
    void imu(ImuEpoch epoch, const test::TrajectoryPoint& x) {
      probe.imu(epoch);
      Estimate e;
      if (!p.on_imu(epoch, e)) return;
      ++o.rows;
      o.quality.emplace_back(e.t, e.quality);
      const Vec3 load(e.ice(0), e.ice(1), e.ice(5));
      o.finite = o.finite && load.allFinite() && e.p_n.allFinite() && e.euler.allFinite() &&
                 e.v_b.allFinite();
      o.max_abs_load = std::max(o.max_abs_load, load.cwiseAbs().maxCoeff());
      if (e.t < from) return;
      ++scored;
      o.rms_pitch_deg += std::pow((e.euler.y() - x.euler.y()) * kRadToDeg, 2);
      o.rms_surge_speed += std::pow(e.v_b.x() - x.v_b.x(), 2);
      o.max_position_error = std::max(o.max_position_error, (e.p_n - x.p_n).norm());
    }
  };
  synthetic.generate(Sink{*p, probe, o, scored, score_from});
  p->report_health();
  o.rms_pitch_deg = std::sqrt(o.rms_pitch_deg / static_cast<double>(scored));
  o.rms_surge_speed = std::sqrt(o.rms_surge_speed / static_cast<double>(scored));
  return o;
}

const PipelineKind kBoth[] = {PipelineKind::paper, PipelineKind::aided};

// Not absurd: within 1.5 times the clean run's largest |load| (the analytic trajectory's own
// loads, up to 2e8 N·m in yaw at the aided start); unguarded, 1e308 or 1e9 rpm give 1e15 and more.
double absurd(PipelineKind kind) {
  static const double paper = run(PipelineKind::paper, Probe{}).max_abs_load;
  static const double aided = run(PipelineKind::aided, Probe{}).max_abs_load;
  return 1.5 * (kind == PipelineKind::paper ? paper : aided);
}

TEST(Robustness, CleanRunHasNoFaultsAndNoFalseAlarms) {
  for (PipelineKind kind : kBoth) {
    const Outcome o = run(kind, Probe{});
    EXPECT_TRUE(o.finite) << to_string(kind);
    // Only the first seconds may lack a stream (each starts at its own rate).
    EXPECT_EQ(o.rows_with(~0u, 5.0), 0) << to_string(kind) << ": " << o.events.front();
    EXPECT_FALSE(o.said("rejected")) << to_string(kind);
    EXPECT_FALSE(o.said("excluded")) << to_string(kind);
  }
}

TEST(Robustness, AnAccelerometerSampleOf1e308IsDropped) {
  Probe probe;
  probe.imu = [](ImuEpoch& e) {
    if (std::abs(e.t - 100.0) < 1e-6) e.imu[0].f_s.x() = 1e308;
  };
  for (PipelineKind kind : kBoth) {
    const Outcome o = run(kind, probe);
    EXPECT_TRUE(o.finite) << to_string(kind);
    EXPECT_LT(o.max_abs_load, absurd(kind)) << to_string(kind);
    EXPECT_GE(o.rows_with(kQualitySampleDropped, 99.99, 100.2), 1) << to_string(kind);
    EXPECT_TRUE(o.said("dropped 1 sample: IMU 1")) << to_string(kind);
  }
}

TEST(Robustness, AGnssFix11KmOffIsRejected) {
  Probe probe;
  probe.gnss = [](GnssFix& f, bool&) {
    if (std::abs(f.t - 100.0) < 1e-6) f.lat_deg += 0.1;  // 11.1 km north
  };
  for (PipelineKind kind : kBoth) {
    const Outcome clean = run(kind, Probe{});
    const Outcome o = run(kind, probe);
    EXPECT_TRUE(o.finite) << to_string(kind);
    EXPECT_EQ(o.rows_with(kQualityGnssRejected, 100.0, 101.0), o.rows_with(~0u, 100.0, 101.0) > 0);
    EXPECT_GE(o.rows_with(kQualityGnssRejected), 1) << to_string(kind);
    EXPECT_TRUE(o.said("GNSS fix rejected by the innovation gate")) << to_string(kind);
    // The one fix changes nothing else: the motion is that of the clean run.
    EXPECT_NEAR(o.max_position_error, clean.max_position_error, 0.5) << to_string(kind);
    EXPECT_NEAR(o.rms_surge_speed, clean.rms_surge_speed, 0.01) << to_string(kind);
  }
}

TEST(Robustness, ATrueJumpReinitialisesThePosition) {
  // Every fix from 100 s on is 30 m east (a datum change): after five rejections in a row the
  // position restarts at the fixes instead of rejecting for ever.
  Probe probe;
  probe.gnss = [](GnssFix& f, bool&) {
    if (f.t >= 100.0) f.lon_deg += 30.0 / (111.32e3 * std::cos(80.5 * kDegToRad));
  };
  for (PipelineKind kind : kBoth) {
    const Outcome o = run(kind, probe);
    EXPECT_TRUE(o.finite) << to_string(kind);
    EXPECT_GE(o.rows_with(kQualityGnssReset, 100.0, 106.5), 1) << to_string(kind);
    EXPECT_EQ(o.rows_with(kQualityGnssRejected, 110.0), 0) << to_string(kind);
    EXPECT_TRUE(o.said("rejected in a row")) << to_string(kind);
  }
}

TEST(Robustness, ImplausiblePropulsionLatitudeAndHeadingAreDropped) {
  Probe probe;
  probe.propulsion = [](PropulsionSample& s) {
    if (std::abs(s.t - 80.0) < 1e-6) s.state.rpm[0] = 1e9;
  };
  probe.gnss = [](GnssFix& f, bool&) {
    if (std::abs(f.t - 90.0) < 1e-6) f.lat_deg = 95.0;
  };
  probe.heading = [](HeadingSample& h) {
    if (std::abs(h.t - 95.0) < 1e-6) h.heading = 400.0 * kDegToRad;
  };
  for (PipelineKind kind : kBoth) {
    const Outcome o = run(kind, probe);
    EXPECT_TRUE(o.finite) << to_string(kind);
    EXPECT_LT(o.max_abs_load, absurd(kind)) << to_string(kind);
    EXPECT_TRUE(o.said("dropped 1 sample: propulsion")) << to_string(kind);
    EXPECT_TRUE(o.said("dropped 1 sample: GNSS fix outside")) << to_string(kind);
    EXPECT_TRUE(o.said("dropped 1 sample: heading outside")) << to_string(kind);
    EXPECT_GE(o.rows_with(kQualitySampleDropped, 80.0, 80.1), 1) << to_string(kind);
    EXPECT_GE(o.rows_with(kQualitySampleDropped, 90.0, 90.1), 1) << to_string(kind);
    EXPECT_GE(o.rows_with(kQualitySampleDropped, 95.0, 95.1), 1) << to_string(kind);
  }
}

TEST(Robustness, AFixThatIsNoPositionOrHasAHugeHdopIsDropped) {
  // GGA quality 0 (no fix; the receiver repeats an old, here 11 km wrong, position), quality 6
  // (dead reckoning) and an HDOP of 50: dropped before any filter sees them, not gated.
  Probe probe;
  probe.gnss = [](GnssFix& f, bool&) {
    f.fix_quality = 1, f.hdop = 0.9;
    if (std::abs(f.t - 90.0) < 1e-6) f.fix_quality = 0, f.lat_deg += 0.1;
    if (std::abs(f.t - 91.0) < 1e-6) f.fix_quality = 6;
    if (std::abs(f.t - 92.0) < 1e-6) f.hdop = 50.0;
  };
  for (PipelineKind kind : kBoth) {
    const Outcome o = run(kind, probe);
    EXPECT_TRUE(o.finite) << to_string(kind);
    EXPECT_TRUE(o.said("dropped 1 sample: GNSS fix quality 0 (not a measured position)"))
        << to_string(kind);
    EXPECT_TRUE(o.said("dropped 1 sample: GNSS fix quality 6")) << to_string(kind);
    EXPECT_TRUE(o.said("dropped 1 sample: GNSS HDOP outside (0, 10]")) << to_string(kind);
    for (double t : {90.0, 91.0, 92.0})
      EXPECT_GE(o.rows_with(kQualitySampleDropped, t, t + 0.1), 1) << to_string(kind) << " " << t;
    EXPECT_FALSE(o.said("rejected")) << to_string(kind);
  }
}

TEST(Robustness, HdopWidensTheFixesOfAPoorGeometry) {
  // 100–160 s: a poor geometry, HDOP 8 and the noise eight times the told σ (0.5 m → 4 m per
  // axis). With the HDOP in the log the fixes are weighted by it; without, they are trusted as
  // usual. The same noise in both runs (a seeded generator per run).
  auto degraded = [](bool report_hdop) {
    Probe probe;
    auto rng = std::make_shared<std::mt19937_64>(42);
    probe.gnss = [rng, report_hdop](GnssFix& f, bool&) {
      const bool poor = f.t >= 100.0 && f.t < 160.0;
      std::normal_distribution<double> n(0.0, std::sqrt(8.0 * 8.0 - 1.0) * 0.5);
      const double dn = n(*rng), de = n(*rng), dd = n(*rng);  // drawn on every fix
      if (report_hdop) f.fix_quality = 1, f.hdop = poor ? 8.0 : 1.0;
      if (!poor) return;
      f.lat_deg += dn / 6.3675e6 * kRadToDeg;
      f.lon_deg += de / (6.3675e6 * std::cos(f.lat_deg * kDegToRad)) * kRadToDeg;
      f.alt -= dd;
    };
    return probe;
  };
  for (PipelineKind kind : kBoth) {
    const Outcome clean = run(kind, Probe{});
    const Outcome told = run(kind, degraded(true)), blind = run(kind, degraded(false));
    fmt::print(
        "{}: surge speed error {:.4f} m/s with HDOP, {:.4f} without, {:.4f} clean; "
        "largest position error {:.2f} / {:.2f} / {:.2f} m\n",
        to_string(kind), told.rms_surge_speed, blind.rms_surge_speed, clean.rms_surge_speed,
        told.max_position_error, blind.max_position_error, clean.max_position_error);
    EXPECT_TRUE(told.finite && blind.finite) << to_string(kind);
    // Measured: with the HDOP the surge speed error is 0.12 (paper) and 0.32 (aided) of the
    // blind run's, the largest position error 0.27 and 0.49 of it: bounds 0.5 and 0.6.
    EXPECT_LT(told.rms_surge_speed, 0.5 * blind.rms_surge_speed) << to_string(kind);
    EXPECT_LT(told.max_position_error, 0.6 * blind.max_position_error) << to_string(kind);
  }
}

TEST(Robustness, AGnssOutageIsFlagged) {
  // 30 s without fixes (100–130 s): flagged once the 3 s timeout has passed, until the next fix.
  Probe probe;
  probe.gnss = [](GnssFix& f, bool& keep) { keep = !(f.t >= 100.0 && f.t < 130.0); };
  for (PipelineKind kind : kBoth) {
    const Outcome o = run(kind, probe);
    EXPECT_TRUE(o.finite) << to_string(kind);
    EXPECT_EQ(o.rows_with(kQualityGnssOutage, 0.0, 102.0), 0) << to_string(kind);
    // 102.01–129.99 s: every row (100 Hz) flagged.
    EXPECT_EQ(o.rows_with(kQualityGnssOutage, 102.01, 130.0), o.rows_with(~0u, 102.01, 130.0))
        << to_string(kind);
    EXPECT_GE(o.rows_with(kQualityGnssOutage, 102.01, 130.0), 2790) << to_string(kind);
    EXPECT_EQ(o.rows_with(kQualityGnssOutage, 130.0), 0) << to_string(kind);
    EXPECT_TRUE(o.said("GNSS outage: ")) << to_string(kind);
  }
}

// The aided pipeline's IMU fault detection: the delay from the fault to the first row that
// flags the IMU excluded, and the pitch error with the fault.
struct FaultCase {
  const char* name;
  std::function<void(ImuEpoch&)> fault;
  double t0, max_delay;
  int imu;
};

TEST(Robustness, AidedExcludesAFailingImu) {
  const Outcome clean = run(PipelineKind::aided, Probe{}, 300.0, 100.0);
  const FaultCase cases[] = {
      {"0.5 m/s² bias step",
       [](ImuEpoch& e) {
         if (e.t >= 150.0) e.imu[1].f_s.x() += 0.5;
       },
       150.0, 1.0, 1},
      {"0.05 m/s² bias step",
       [](ImuEpoch& e) {
         if (e.t >= 150.0) e.imu[1].f_s.y() += 0.05;
       },
       150.0, 30.0, 1},
      {"stuck for 60 s",
       [](ImuEpoch& e) {
         static ImuSample held;
         if (std::abs(e.t - 150.0) < 1e-6) held = e.imu[2];
         if (e.t >= 150.0 && e.t < 210.0) e.imu[2] = held;
       },
       150.0, 5.0, 2},
  };
  for (const FaultCase& c : cases) {
    Probe probe;
    probe.imu = c.fault;
    const Outcome o = run(PipelineKind::aided, probe, 300.0, 100.0);
    const double first = o.first_with(quality_imu_excluded(c.imu), c.t0);
    std::printf("%s: IMU %d excluded after %.2f s; pitch error %.4f° RMS (clean %.4f°)\n", c.name,
                c.imu + 1, first - c.t0, o.rms_pitch_deg, clean.rms_pitch_deg);
    EXPECT_TRUE(o.finite) << c.name;
    EXPECT_LE(first - c.t0, c.max_delay) << c.name;
    EXPECT_EQ(o.rows_with(quality_imu_excluded(c.imu), 0.0, c.t0), 0) << c.name;
    EXPECT_TRUE(o.said(fmt::format("IMU {} excluded", c.imu + 1))) << c.name;
    EXPECT_LE(o.rms_pitch_deg, 2.0 * clean.rms_pitch_deg) << c.name;
  }
}

TEST(Robustness, PaperSkipsAnEpochWithAMissingImu) {
  Probe probe;
  probe.imu = [](ImuEpoch& e) {
    if (e.t >= 100.0 && e.t < 100.5) e.valid[3] = false;
  };
  const Outcome o = run(PipelineKind::paper, probe);
  EXPECT_TRUE(o.finite);
  EXPECT_EQ(o.rows_with(~0u, 100.0, 100.5), 0);  // no row: every epoch skipped
  EXPECT_GE(o.rows_with(kQualityImuEpochSkipped, 100.5, 100.52), 1);
}

TEST(Chi2Quantile, MatchesTables) {
  // χ² upper quantiles, from the regularised incomplete gamma function by bisection (Q(k/2,
  // x/2) = p, an independent Python implementation; as R's qchisq(p, k, lower.tail = FALSE)),
  // to the 3 decimals printed; 23.209 is also the printed table value at k = 10, p = 0.01.
  EXPECT_NEAR(chi2_quantile_upper(1, 1e-6), 23.928, 1e-3);
  EXPECT_NEAR(chi2_quantile_upper(3, 1e-6), 30.665, 1e-3);
  EXPECT_NEAR(chi2_quantile_upper(9, 1e-9), 60.660, 1e-3);
  EXPECT_NEAR(chi2_quantile_upper(15, 1e-9), 73.630, 1e-3);
  EXPECT_NEAR(chi2_quantile_upper(10, 0.01), 23.209, 1e-3);
}

}  // namespace
}  // namespace iceload
