// The aided pipeline and its parts: the least-squares virtual accelerometer (exact on rigid-body
// kinematics, its covariance against Monte Carlo, three IMUs), the error-state INS (the
// deceleration the paper's eqs. (16)–(17) get wrong, NEES over Monte-Carlo runs), the load filter
// and its smoother (NEES), the full pipeline against the load an analytic trajectory implies,
// and IMU faults in a run directory.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "iceload/estimator/aided_pipeline.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/paper_pipeline.hpp"
#include "iceload/estimator/run_log.hpp"
#include "iceload/estimator/virtual_accelerometer.hpp"
#include "support/chi2.hpp"
#include "support/cli.hpp"
#include "support/synthetic_run.hpp"

namespace iceload {
namespace {

namespace fs = std::filesystem;

std::vector<Vec3> table1_lever_arms() {
  std::vector<Vec3> l;
  for (const ImuMount& m : oden_vessel().imus)
    l.push_back(m.lever_arm_b);
  return l;
}

// Specific force at lever arm l of a rigid body: f_0 + α × l + ω × (ω × l).
Vec3 rigid_specific_force(const Vec3& f0, const Vec3& alpha, const Vec3& omega, const Vec3& l) {
  return f0 + alpha.cross(l) + omega.cross(omega.cross(l));
}

TEST(WlsAccelerometer, RecoversRigidBodyKinematicsWithFourAndThreeImus) {
  const std::vector<Vec3> l = table1_lever_arms();
  const WlsAccelerometer wls(l, std::vector<double>(l.size(), 0.01));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  auto rnd = [&](double s) { return Vec3(s * n01(rng), s * n01(rng), s * n01(rng)); };
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 f0 = rnd(3.0) + Vec3(0, 0, -9.81), alpha = rnd(0.01), omega = rnd(0.05);
    std::array<Vec3, kMaxImus> f;
    for (size_t i = 0; i < l.size(); ++i)
      f[i] = rigid_specific_force(f0, alpha, omega, l[i]);
    // Every mask with at least three IMUs of the Table 1 layout determines (f_0, α).
    for (uint32_t mask : {0xFu, 0xEu, 0xDu, 0xBu, 0x7u}) {
      ASSERT_TRUE(wls.usable(mask)) << mask;
      const Vec6 z = wls.solve(std::span<const Vec3>(f.data(), l.size()), omega, mask);
      // Round-off of a 6 × 6 solve with lever arms of ~40 m: 1e-12 relative.
      EXPECT_LT((z.head<3>() - f0).norm(), 1e-11 * f0.norm()) << mask;
      EXPECT_LT((z.tail<3>() - alpha).norm(), 1e-12 * f0.norm()) << mask;
    }
  }
  EXPECT_FALSE(wls.usable(0x3u));  // two IMUs: 6 equations cannot hold α about their line
}

TEST(WlsAccelerometer, CovarianceMatchesMonteCarloAndBeatsEq13) {
  const std::vector<Vec3> l = table1_lever_arms();
  const double sigma = 0.006;  // MEMS, per 100 Hz sample
  const WlsAccelerometer wls(l, std::vector<double>(l.size(), sigma));
  const VirtualAccelerometer eq13(l);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  const Vec3 f0(0.1, -0.05, -9.81), alpha(1e-3, -2e-3, 5e-4), omega(0.01, 0.02, 0.03);
  const int runs = 4000;
  Vec6 sum = Vec6::Zero();
  Mat6 sum2 = Mat6::Zero();
  Vec3 sum2_eq13 = Vec3::Zero();
  for (int k = 0; k < runs; ++k) {
    std::array<Vec3, kMaxImus> f;
    for (size_t i = 0; i < l.size(); ++i) {
      f[i] =
          rigid_specific_force(f0, alpha, omega, l[i]) + sigma * Vec3(n01(rng), n01(rng), n01(rng));
    }
    const Vec6 e = wls.solve(std::span<const Vec3>(f.data(), l.size()), omega, 0xF) -
                   (Vec6() << f0, alpha).finished();
    sum += e;
    sum2 += e * e.transpose();
    const Vec12 z = eq13.z_prime(std::span<const Vec3>(f.data(), l.size()));
    sum2_eq13 += (z.segment<3>(3) - alpha).cwiseAbs2();
  }
  const Mat6 cov = sum2 / runs - (sum / runs) * (sum / runs).transpose();
  const Mat6& P = wls.covariance(0xF);
  // The sample variance of 4000 draws has a relative standard error of √(2/4000) = 2.2 %:
  // 10 % is 4.5 of them.
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(cov(i, i) / P(i, i), 1.0, 0.10) << i;
  const Vec3 ratio =
      (sum2_eq13 / runs).cwiseSqrt().cwiseQuotient(P.diagonal().tail<3>().cwiseSqrt());
  std::printf("alpha noise, eq. (13) / WLS: %.2f %.2f %.2f\n", ratio.x(), ratio.y(), ratio.z());
  // The gyro rate takes the centripetal products out of the unknowns: the claim is 2–9×
  // less noise in α for Table 1 (measured 2.9 / 2.3 / 8.7).
  EXPECT_GT(ratio.minCoeff(), 2.0);
}

TEST(WlsAccelerometer, RefusesCollinearAndTooFewImus) {
  const std::vector<Vec3> line = {{10, 0, 0}, {20, 0, 0}, {-30, 0, 0}, {40, 0, 0}};
  try {
    WlsAccelerometer(line, std::vector<double>(4, 0.01));
    FAIL() << "collinear layout accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WlsAccelerometer({{1, 0, 0}, {0, 1, 0}}, {0.01, 0.01}), InputError);
}

// --- The pipeline on analytic trajectories -------------------------------------------------

// The ice load that makes Newton's law hold for the trajectory under the vessel's own models,
// with the full rigid-body and added-mass terms the aided pipeline uses.
Vec3 implied_ice_load_full(const test::SyntheticRun& run, const test::SyntheticOptions& so,
                           const test::TrajectoryPoint& x) {
  const VesselParams& v = run.vessel();
  const Vec6 inertia = newton_inertia_load(rigid_body_model(v), x.a_b, x.alpha_b, x.v_b, x.omega_b);
  return Vec3(inertia(0), inertia(1), inertia(5)) -
         propulsion_load(v, BSeries::standard(), so.propulsion, x.v_b.x()).tau -
         hydrodynamic_load(v, x.v_b.x(), x.v_b.y(), x.euler_dot.z()) -
         wind_load(v, so.wind_speed, so.wind_angle);
}

// Feeds every stream of a synthetic run to pipeline `p`. Each IMU epoch may first be changed by
// `edit_epoch` (faults); after the pipeline has seen it, `on_estimate(epoch, truth, estimate)`
// is called with the estimate, or null when the pipeline made none.
template <typename P, typename F>
void feed(P& p, const test::SyntheticRun& run, F&& on_estimate,
          const std::function<void(ImuEpoch&)>& edit_epoch = {}) {
  struct Sink {
    P& p;
    F& on_estimate;
    const std::function<void(ImuEpoch&)>& edit;
    void gnss(const GnssFix& f) { p.on_gnss(f); }
    void heading(const HeadingSample& h) { p.on_heading(h); }
    void wind(const WindSample& w) { p.on_wind(w); }
    void propulsion(const PropulsionSample& q) { p.on_propulsion(q); }
    void imu(ImuEpoch epoch, const test::TrajectoryPoint& x) {
      if (edit) edit(epoch);
      Estimate est;
      const bool made = p.on_imu(epoch, est);
      on_estimate(epoch, x, made ? &est : nullptr);
    }
  };
  run.generate(Sink{p, on_estimate, edit_epoch});
}

struct RunStats {
  double rms_pitch = 0, rms_roll = 0, max_pitch = 0, rms_v = 0;
  Vec3 mean_err = Vec3::Zero(), mean_true = Vec3::Zero();
  long n = 0;
};

// Feeds a synthetic run to `pipeline`; statistics over [from, to).
template <typename P>
RunStats run_through(P& pipeline, const test::SyntheticRun& run, const test::SyntheticOptions& so,
                     double from, double to, bool full_model) {
  RunStats s;
  feed(pipeline, run,
       [&](const ImuEpoch& epoch, const test::TrajectoryPoint& x, const Estimate* est) {
         if (!est || epoch.t < from || epoch.t >= to) return;
         const Vec3 d = est->euler - x.euler;
         s.rms_roll += d.x() * d.x();
         s.rms_pitch += d.y() * d.y();
         s.max_pitch = std::max(s.max_pitch, std::abs(d.y()) * kRadToDeg);
         s.rms_v += std::pow(est->v_b.y() - x.v_b.y(), 2);
         const Vec3 truth =
             full_model ? implied_ice_load_full(run, so, x) : run.implied_ice_load(x);
         s.mean_err += Vec3(est->ice(0), est->ice(1), est->ice(5)) - truth;
         s.mean_true += truth;
         ++s.n;
       });
  const double n = static_cast<double>(s.n);
  s.rms_roll = std::sqrt(s.rms_roll / n) * kRadToDeg;
  s.rms_pitch = std::sqrt(s.rms_pitch / n) * kRadToDeg;
  s.rms_v = std::sqrt(s.rms_v / n);
  s.mean_err /= n;
  s.mean_true /= n;
  return s;
}

test::SyntheticOptions mems_like(double duration) {
  test::SyntheticOptions so;
  so.duration = duration;
  so.sigma_accel = 0.006;  // 60 µg/√Hz at 100 Hz
  so.sigma_gyro = 1.2e-3;  // 0.007 °/s/√Hz at 100 Hz
  so.sigma_gnss = 0.5;
  so.sigma_heading = 0.1 * kDegToRad;
  return so;
}

TEST(AidedPipeline, DecelerationDoesNotTiltTheAttitude) {
  // The paper's event (6 → 3 m/s) at the 0.13 m/s², straight ahead, no waves.
  test::TrajectoryParams tp;
  tp.turn_rate = 0.0;
  tp.roll_amp = tp.pitch_amp = tp.heave_amp = 0.0;
  tp.speed_change = -3.0;
  tp.change_start = 200.0;
  tp.change_end = 223.0;
  const test::AnalyticTrajectory traj(tp);
  const test::SyntheticOptions so = mems_like(300.0);
  const test::SyntheticRun run(traj, oden_vessel(), so);
  AidedPipeline aided(run.vessel(), PipelineOptions{});
  PaperPipeline paper(run.vessel(), PipelineOptions{});
  const RunStats a = run_through(aided, run, so, 195.0, 240.0, true);
  const RunStats p = run_through(paper, run, so, 195.0, 240.0, false);
  std::printf(
      "deceleration: pitch error RMS aided %.4f° (max %.4f°), paper %.4f° (max %.4f°); "
      "surge ice error aided %.1f kN, paper %.1f kN\n",
      a.rms_pitch, a.max_pitch, p.rms_pitch, p.max_pitch, a.mean_err.x() / 1e3,
      p.mean_err.x() / 1e3);
  // Eqs. (16)–(17) read the deceleration as a pitch of a/g = 0.76°, and the paper's filter
  // follows them (measured 0.58° RMS, 1.07° max over 195–240 s). The INS knows gravity from its
  // attitude: measured 0.019° RMS (0.052° max) with MEMS noise and 0.5 m GNSS; bounds 3×.
  EXPECT_GT(p.max_pitch, 0.5);
  EXPECT_LT(a.rms_pitch, 0.06);
  EXPECT_LT(a.max_pitch, 0.16);
  // Each 0.1° of pitch is 245 kN of surge load: measured −24 kN aided, +1094 kN paper (bound 3×).
  EXPECT_LT(std::abs(a.mean_err.x()), 75e3);
  EXPECT_GT(std::abs(p.mean_err.x()), 10.0 * std::abs(a.mean_err.x()));
}

TEST(AidedPipeline, SteadyTurnKeepsTheCoriolisLoad) {
  test::TrajectoryParams tp;  // 0.005 rad/s at 6 m/s with roll/pitch/heave waves
  const test::AnalyticTrajectory traj(tp);
  test::SyntheticOptions so;
  so.duration = 300.0;
  const test::SyntheticRun run(traj, oden_vessel(), so);
  AidedPipeline aided(run.vessel(), PipelineOptions{});
  const RunStats a = run_through(aided, run, so, 100.0, 300.0, true);
  std::printf("turn, noise-free: roll %.4f° pitch %.4f°, mean error X %.2f Y %.2f kN N %.2f kNm\n",
              a.rms_roll, a.rms_pitch, a.mean_err.x() / 1e3, a.mean_err.y() / 1e3,
              a.mean_err.z() / 1e3);
  // The paper loses M_22 r u = 780 kN of sway load here (test_paper_pipeline.cpp); the full
  // model keeps it. Noise-free, what remains is discretisation (measured < 1 kN, 7 kN m).
  EXPECT_LT(a.mean_err.head<2>().cwiseAbs().maxCoeff(), 5e3);
  EXPECT_LT(std::abs(a.mean_err.z()), 50e3);
  EXPECT_LT(a.rms_roll, 0.01);
}

// Oden with the roll model the simulator writes for its hull ([seakeeping] of vessel.toml).
VesselParams oden_with_seakeeping() {
  VesselParams v = oden_vessel();
  SeakeepingParams& k = v.seakeeping;
  k.present = true;
  k.roll_inertia = 1.64e9;
  k.pitch_inertia = 9.43e9;
  k.added_inertia_roll = 0.2;
  k.added_inertia_pitch = 1.0;
  k.gm_transverse = 6.38;
  k.roll_damping_ratio = 0.05;
  k.roll_drag_coefficient = 0.05;
  k.shaft_depth = 5.5;
  k.wind_centre_height = 10.0;
  return v;
}

TEST(AidedPipeline, RollMomentFromTheHydrostaticRestoring) {
  // The turn with 3° roll waves (9 s): the roll ice moment the trajectory implies under the
  // vessel's roll model, K = (I + A44) ṗ + (ω × I ω)_x − K_restoring − K_damping − K_prop − K_wind.
  test::TrajectoryParams tp;
  const test::AnalyticTrajectory traj(tp);
  test::SyntheticOptions so;
  so.duration = 200.0;
  const test::SyntheticRun run(traj, oden_with_seakeeping(), so);
  AidedPipeline p(run.vessel(), PipelineOptions{});
  ASSERT_TRUE(p.estimated_dofs()[3]);
  ASSERT_FALSE(AidedPipeline(oden_vessel(), PipelineOptions{}).estimated_dofs()[3]);
  double sum_err = 0.0, sum_err2 = 0.0, sum_true2 = 0.0;
  long n = 0;
  feed(p, run, [&](const ImuEpoch& epoch, const test::TrajectoryPoint& x, const Estimate* est) {
    if (!est || epoch.t < 60.0) return;
    const VesselParams& v = run.vessel();
    const Vec6 inertia =
        newton_inertia_load(rigid_body_model(v), x.a_b, x.alpha_b, x.v_b, x.omega_b);
    const Vec3 prop = propulsion_load(v, BSeries::standard(), so.propulsion, x.v_b.x()).tau;
    const Vec3 wind = wind_load(v, so.wind_speed, so.wind_angle);
    const RollMoments r = roll_moments(v, x.euler.x(), x.omega_b.x(), prop.y(), wind.y());
    const double truth = inertia(3) - r.restoring - r.damping - r.prop - r.wind;
    const double e = est->ice(3) - truth;
    sum_err += e;
    sum_err2 += e * e;
    sum_true2 += r.restoring * r.restoring;
    ++n;
  });
  const double rms = std::sqrt(sum_err2 / static_cast<double>(n));
  const double restoring_rms = std::sqrt(sum_true2 / static_cast<double>(n));
  std::printf(
      "roll moment, noise-free: mean error %.1f kNm, RMS %.1f kNm against a restoring "
      "moment of %.0f kNm RMS\n",
      sum_err / static_cast<double>(n) / 1e3, rms / 1e3, restoring_rms / 1e3);
  // The restoring moment of the 3° roll waves is 30 MN·m RMS. Noise-free, measured: error RMS
  // 116 kN·m (0.4 %, the 2 Hz load filter's lag on the 9 s wave and the INS's roll), mean
  // 3.9 kN·m. Bounds ≈ 3×.
  EXPECT_LT(rms, 0.012 * restoring_rms);
  EXPECT_LT(std::abs(sum_err / static_cast<double>(n)), 15e3);
}

// The INS's covariance against its actual errors over Monte-Carlo runs: NEES of attitude and
// velocity (6 dof) at three times, averaged over 40 runs, inside the two-sided 95 % band.
TEST(AidedIns, NeesOverMonteCarloRuns) {
  // A steady turn without the wave motion: the synthetic IMUs sample instantaneous values where
  // the filter integrates each sample as the mean of its interval (as the simulator's and real
  // IMUs report), an error the filter does not model that grows with the angular acceleration.
  test::TrajectoryParams tp;
  tp.roll_amp = tp.pitch_amp = tp.heave_amp = 0.0;
  const test::AnalyticTrajectory traj(tp);
  const int runs = 40;
  const std::array<double, 3> checks = {60.0, 90.0, 120.0};
  std::array<double, 3> nees{};
  for (int r = 0; r < runs; ++r) {
    test::SyntheticOptions so = mems_like(121.0);
    so.seed = 100 + static_cast<uint64_t>(r);
    const test::SyntheticRun run(traj, oden_vessel(), so);
    // The filter told the synthetic noise: white, no bias (the walks only keep it open).
    PipelineOptions o;
    o.aided.sigma_accel = so.sigma_accel;
    const double dt = 0.01;
    const WlsAccelerometer wls(table1_lever_arms(), std::vector<double>(4, so.sigma_accel));
    const double f0_var = wls.covariance(0xF).diagonal().head<3>().mean();
    o.aided.ins.accel_noise = std::sqrt(f0_var * dt);              // WLS f_0 of the 4 IMUs
    o.aided.ins.gyro_noise = 0.5 * so.sigma_gyro * std::sqrt(dt);  // mean of 4 gyros
    o.aided.ins.accel_bias_walk = 1e-6;
    o.aided.ins.gyro_bias_walk = 1e-7;
    // No bias in the synthetic IMUs, and the prior says so: a horizontal accelerometer bias and a
    // tilt are indistinguishable in straight motion, so a prior wider than the truth would leave
    // P wider than the errors (NEES below the band) however good the filter.
    o.aided.ins.init_sigma_accel_bias = 1e-5;
    o.aided.ins.init_sigma_gyro_bias = 1e-5;
    o.aided.ins.sigma_gnss_horizontal = o.aided.ins.sigma_gnss_vertical = so.sigma_gnss;
    o.aided.ins.sigma_heading = so.sigma_heading;
    AidedPipeline p(run.vessel(), o);
    feed(p, run, [&](const ImuEpoch& epoch, const test::TrajectoryPoint& x, const Estimate*) {
      for (size_t c = 0; c < checks.size(); ++c) {
        if (std::abs(epoch.t - checks[c]) > 1e-6) continue;
        const AidedIns& ins = p.ins();
        const Eigen::AngleAxisd err(ins.R_nb().transpose() * x.R_nb);  // R = R̂ Exp(δθ)
        Eigen::Matrix<double, 6, 1> e;
        e << err.angle() * err.axis(), x.v_n - ins.v_n();
        Eigen::Matrix<double, 6, 6> P;
        P << ins.P().block<3, 3>(0, 0), ins.P().block<3, 3>(0, 3), ins.P().block<3, 3>(3, 0),
            ins.P().block<3, 3>(3, 3);
        nees[c] += e.dot(P.ldlt().solve(e));
      }
    });
  }
  const test::Band band = test::mean_nees_band95(6, runs);
  for (size_t c = 0; c < checks.size(); ++c) {
    const double mean = nees[c] / runs;
    std::printf("INS NEES at %.0f s: %.2f (band %.2f–%.2f)\n", checks[c], mean, band.lo, band.hi);
    EXPECT_GT(mean, band.lo);
    EXPECT_LT(mean, band.hi);
  }
}

// The load filter on a known integrated-random-walk load with white measurement noise: the
// causal and the smoothed NEES over Monte-Carlo runs inside the 95 % band, and the smoother at
// least as certain as the filter.
TEST(LoadFilter, NeesOfFilterAndSmoother) {
  const int runs = 50, steps = 2000;
  const double dt = 0.01, sigma = 40e3, f_c = 2.0;
  const double wc = 2.0 * kPi * f_c, q = std::pow(wc, 4) * sigma * sigma * dt;
  double nees_f = 0.0, nees_s = 0.0;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  for (int r = 0; r < runs; ++r) {
    LoadFilter filter(f_c, {true, false, false, false, false, false});
    filter.keep_history(true);
    Vec2 x(500e3, 0.0);
    std::vector<double> truth;
    for (int k = 0; k < steps; ++k) {
      if (k > 0) {
        // Exact integrated random walk over dt: noise with Q = q [dt³/3 dt²/2; dt²/2 dt].
        Eigen::Matrix2d Q;
        Q << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
        const Eigen::Matrix2d L = (q * Q).llt().matrixL();
        x = Vec2(x(0) + dt * x(1), x(1)) + L * Vec2(n01(rng), n01(rng));
      }
      truth.push_back(x(0));
      Vec6 z = Vec6::Zero(), var = Vec6::Zero();
      z(0) = x(0) + sigma * n01(rng);
      var(0) = sigma * sigma;
      filter.update(k == 0 ? 0.0 : dt, z, var);
      if (k == steps - 1) {
        const double e = filter.load()(0) - x(0);
        nees_f += e * e / std::pow(filter.sigma()(0), 2);
      }
    }
    const auto smoothed = filter.smooth();
    const size_t mid = steps / 2;
    const double e = smoothed[mid].load(0) - truth[mid];
    nees_s += e * e / std::pow(smoothed[mid].sigma(0), 2);
    EXPECT_LE(smoothed[mid].sigma(0), smoothed[mid].causal_sigma(0));
  }
  const test::Band band = test::mean_nees_band95(1, runs);
  std::printf("load filter NEES %.2f, smoother %.2f (band %.2f–%.2f)\n", nees_f / runs,
              nees_s / runs, band.lo, band.hi);
  EXPECT_GT(nees_f / runs, band.lo);
  EXPECT_LT(nees_f / runs, band.hi);
  EXPECT_GT(nees_s / runs, band.lo);
  EXPECT_LT(nees_s / runs, band.hi);
}

// --- IMU faults in a run directory ---------------------------------------------------------

// Rewrites one IMU log: rows in [t0, t1) turned to NaN, or removed.
void damage_imu_log(const fs::path& file, double t0, double t1, bool remove) {
  std::ifstream in(file);
  std::string out, line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#' && std::isdigit(static_cast<unsigned char>(line[0]))) {
      const double t = std::stod(line.substr(0, line.find(',')));
      if (t >= t0 && t < t1) {
        if (remove) continue;
        line = line.substr(0, line.find(',')) + ",nan,nan,nan,nan,nan,nan";
      }
    }
    out += line + "\n";
  }
  in.close();
  std::ofstream(file) << out;
}

class ImuFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::fresh_dir("run");
    so_ = mems_like(300.0);
    test::TrajectoryParams tp;
    tp.turn_rate = 0.0;
    traj_ = std::make_unique<test::AnalyticTrajectory>(tp);
    run_ = std::make_unique<test::SyntheticRun>(*traj_, oden_vessel(), so_);
    run_->write_run_dir(dir_);
    damage_imu_log(dir_ / run_->vessel().imus[2].file, 100.0, 160.0, false);  // a minute of NaN
    damage_imu_log(dir_ / run_->vessel().imus[1].file, 200.0, 260.0, true);   // a minute gone
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  test::SyntheticOptions so_;
  std::unique_ptr<test::AnalyticTrajectory> traj_;  // the run refers to it
  std::unique_ptr<test::SyntheticRun> run_;
};

TEST_F(ImuFaults, AidedDropsAndTakesBackPaperRefuses) {
  EstimateRequest request;
  request.pipeline = PipelineKind::aided;
  std::vector<std::string> events;
  request.on_event = [&](double t, const std::string& m) {
    char tbuf[32];
    std::snprintf(tbuf, sizeof tbuf, "%.2f ", t);
    events.push_back(tbuf + m);
  };
  const VesselParams vessel = parse_vessel_toml(dir_ / "vessel.toml");
  const EstimateSummary s = estimate_run_directory(dir_, vessel, request, dir_ / "estimate.csv");
  for (const std::string& e : events)
    std::printf("event: %s\n", e.c_str());
  auto has = [&](const std::string& needle) {
    return std::any_of(events.begin(), events.end(),
                       [&](const std::string& e) { return e.find(needle) != std::string::npos; });
  };
  // The ingestion guard drops the NaN samples (told once, counted); the pipeline drops the IMU.
  EXPECT_TRUE(has("100.00 dropped a sample: IMU 3 (sensors/imu3.csv): not finite"));
  EXPECT_TRUE(has("dropped 6000 samples: IMU 3 (sensors/imu3.csv)"));
  EXPECT_TRUE(has("100.00 IMU 3 (sensors/imu3.csv) dropped: no sample"));
  EXPECT_TRUE(has("161.00 IMU 3 (sensors/imu3.csv) taken back"));
  EXPECT_TRUE(has("200.00 IMU 2 (sensors/imu2.csv) dropped: no sample"));
  EXPECT_TRUE(has("261.00 IMU 2 (sensors/imu2.csv) taken back"));
  // Every epoch gave an estimate (none lost to the faults), with three IMUs during each.
  EXPECT_EQ(s.stats.imu_epochs, 30000);
  CsvOptions csv;
  csv.allow_nan = true;
  CsvReader r(dir_ / "estimate.csv", {"t", "imus", "ice_X"}, csv);
  long three = 0, four = 0;
  while (r.next()) {
    const double t = r.value(0), imus = r.value(1);
    const bool fault = (t >= 100.0 && t < 161.0) || (t >= 200.0 && t < 261.0);
    EXPECT_EQ(imus, fault ? 3.0 : 4.0) << t;
    (fault ? three : four) += 1;
  }
  EXPECT_EQ(three, 12200);
  // The fault detection sees no inconsistency (its messages; the quality summary names the
  // dropped IMUs "excluded" too).
  EXPECT_FALSE(std::any_of(events.begin(), events.end(), [](const std::string& e) {
    return e.find("excluded: ") != std::string::npos && e.find("quality: ") == std::string::npos;
  }));
  // The paper pipeline needs every IMU: it skips the incomplete epochs, and the row after each
  // run of them says so.
  events.clear();
  EstimateRequest paper;
  paper.pipeline = PipelineKind::paper;
  paper.on_event = request.on_event;
  const EstimateSummary p = estimate_run_directory(dir_, vessel, paper, dir_ / "paper.csv");
  EXPECT_EQ(p.stats.imu_epochs, 30000);
  EXPECT_LE(p.stats.estimates, 30000 - 12000);
  EXPECT_TRUE(has("quality: IMU epoch skipped: 2 rows")) << (events.empty() ? "" : events.back());
}

TEST_F(ImuFaults, SurgeLoadHoldsThroughTheFaults) {
  // The same trajectory fed directly, with IMU 3 marked invalid for a minute: the ice-load
  // error during the fault stays that of three IMUs.
  AidedPipeline p(run_->vessel(), PipelineOptions{});
  double err_fault = 0.0, err_ok = 0.0;
  double n_fault = 0, n_ok = 0;
  auto in_fault = [](double t) { return t >= 100.0 && t < 160.0; };
  feed(
      p, *run_,
      [&](const ImuEpoch& epoch, const test::TrajectoryPoint& x, const Estimate* est) {
        if (!est || epoch.t < 60.0) return;
        const double e = est->ice(0) - implied_ice_load_full(*run_, so_, x).x();
        const bool settled_fault = in_fault(epoch.t) && epoch.t > 105.0;
        (settled_fault ? err_fault : err_ok) += e;
        (settled_fault ? n_fault : n_ok) += 1;
      },
      [&](ImuEpoch& epoch) {
        if (in_fault(epoch.t)) epoch.valid[2] = false;
      });
  std::printf("mean surge error: %.1f kN with four IMUs, %.1f kN with three\n", err_ok / n_ok / 1e3,
              err_fault / n_fault / 1e3);
  // Measured 1–3 kN either way (the white-noise mean over 55 s); 15 kN = 5× that.
  EXPECT_LT(std::abs(err_fault / n_fault), 15e3);
  EXPECT_LT(std::abs(err_ok / n_ok), 15e3);
}

// --- Smoothing and options from the command line -------------------------------------------

TEST(CliSmooth, WritesSmoothedEstimateOrRefusesPaper) {
  const fs::path dir = test::fresh_dir("run");
  test::TrajectoryParams tp;
  test::SyntheticRun(test::AnalyticTrajectory(tp), oden_vessel(), mems_like(60.0))
      .write_run_dir(dir);
  const test::CliResult refused = test::run_cli("estimate --smooth " + dir.string());
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_NE(refused.output.find("cannot smooth"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir / "estimate.csv"));

  const test::CliResult ok = test::run_cli("estimate --pipeline aided --smooth " + dir.string());
  ASSERT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("aided (smoothed)"), std::string::npos) << ok.output;
  const std::vector<std::string> header = csv_header(dir / "estimate.csv");
  for (const char* c : {"ice_X", "ice_sigma_X", "ice_sigma_Y", "ice_sigma_N", "nis_gnss", "imus"})
    EXPECT_NE(std::find(header.begin(), header.end(), c), header.end()) << c;
  EXPECT_FALSE(fs::exists(dir / "estimate.csv.causal"));
  fs::remove_all(dir);
}

TEST(AidedOptions, BadKeysAndValuesAreRefused) {
  const fs::path dir = test::fresh_dir("opts");
  fs::create_directories(dir);
  auto expect_refused = [&](const std::string& text, const std::string& needle) {
    std::ofstream(dir / "o.toml") << text;
    try {
      parse_pipeline_options(dir / "o.toml");
      FAIL() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_refused("[aided]\nload_bandwidht_hz = 2\n", "aided.load_bandwidht_hz");
  expect_refused("[aided]\nload_bandwidth_hz = -1\n", "aided.load_bandwidth_hz");
  expect_refused("[aided]\nimu_sigma_accel = [0.01, \"x\"]\n", "aided.imu_sigma_accel");
  // Every key of the README's [aided] table is read.
  std::ofstream(dir / "o.toml")
      << "[aided]\nsigma_accel = 1e-3\nimu_sigma_accel = [1e-3, 2e-3, 3e-3, 4e-3]\n"
         "sigma_gyro = 2e-4\naccel_noise = 1e-4\ngyro_noise = 2e-5\n"
         "accel_bias_walk = 1e-6\ngyro_bias_walk = 1e-7\n"
         "alpha_bias_walk = 1e-8\nsigma_gnss_horizontal = 0.02\n"
         "sigma_gnss_vertical = 0.04\nsigma_heading_deg = 0.1\n"
         "covariance_interval = 0.05\nearth_rotation = true\n"
         "load_bandwidth_hz = 1.5\nimu_return_time = 2\nnis_window = 30\n";
  const PipelineOptions all = parse_pipeline_options(dir / "o.toml");
  EXPECT_EQ(all.aided.sigma_accel, 1e-3);
  EXPECT_EQ(all.aided.imu_sigma_accel.size(), 4u);
  EXPECT_EQ(all.aided.sigma_gyro, 2e-4);
  EXPECT_EQ(all.aided.ins.accel_noise, 1e-4);
  EXPECT_EQ(all.aided.ins.gyro_noise, 2e-5);
  EXPECT_EQ(all.aided.ins.accel_bias_walk, 1e-6);
  EXPECT_EQ(all.aided.ins.gyro_bias_walk, 1e-7);
  EXPECT_EQ(all.aided.alpha_bias_walk, 1e-8);
  EXPECT_EQ(all.aided.ins.sigma_gnss_horizontal, 0.02);
  EXPECT_EQ(all.aided.ins.sigma_gnss_vertical, 0.04);
  EXPECT_NEAR(all.aided.ins.sigma_heading, 0.1 * kDegToRad, 1e-15);
  EXPECT_EQ(all.aided.ins.covariance_interval, 0.05);
  EXPECT_TRUE(all.aided.ins.earth_rotation);
  EXPECT_EQ(all.aided.load_bandwidth, 1.5);
  EXPECT_EQ(all.aided.imu_return_time, 2.0);
  EXPECT_EQ(all.aided.nis_window, 30.0);
  std::ofstream(dir / "o.toml") << "[aided]\nimu_sigma_accel = [0.01, 0.01]\n";
  const PipelineOptions o = parse_pipeline_options(dir / "o.toml");
  EXPECT_THROW(make_pipeline("aided", oden_vessel(), o), InputError);  // 2 values for 4 IMUs
  fs::remove_all(dir);
}

}  // namespace
}  // namespace iceload
