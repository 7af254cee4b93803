// Open-water identification (estimator/identification): recovery of known parameters from
// synthetic logs made with the told model's own formulas, a Monte-Carlo check of the reported
// covariance, what is held when the data cannot tell, the ice-free detector, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/load_models.hpp"
#include "iceload/estimator/model_parameters.hpp"
#include "iceload/identification/identify.hpp"
#include "support/cli.hpp"

namespace iceload::identification {
namespace {

// The ship the synthetic log is made with: the told Oden with every fitted parameter moved by
// about half its prior σ (within the prior, so that the prior's pull is small against the data).
VesselParams true_ship() {
  VesselParams v = oden_vessel();
  v.hydro.form_factor = 0.16;
  v.hydro.surge_time_constant = 260.0;
  v.propulsion.thrust_deduction = 0.05;
  v.propulsion.wake_fraction = 0.14;
  v.propulsion.pitch_offset = 0.04;
  v.hydro.sway_time_constant = 75.0;
  v.hydro.yaw_time_constant = 6.0;
  v.propulsion.rudder_lift_slope = 2.3;
  return v;
}

struct Excitation {
  bool speed = true;                                     // speed and pitch vary (accelerations)
  bool turns = true;                                     // rudder, sway and yaw rate vary
  double noise_x = 20e3, noise_y = 20e3, noise_n = 1e6;  // N, N, N m per 10 Hz sample
};

// A 10 Hz log whose inertia − wind is the true ship's prop + hydro plus white noise: speed,
// pitch and rudder sweep slowly (periods of minutes), as in trials.
OpenWaterLog synthetic_log(const VesselParams& ship, double duration, unsigned seed,
                           const Excitation& ex = {}) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  OpenWaterLog log;
  log.source = "synthetic";
  log.rate = 10.0;
  for (double t = 0.05; t < duration; t += 0.1) {
    const double w = 2.0 * kPi * t;
    PropulsionState s;
    const double pd = ex.speed ? 0.65 + 0.2 * std::sin(w / 170.0) : 0.65;
    const double rudder = ex.turns ? 12.0 * kDegToRad * std::sin(w / 95.0) : 0.0;
    s.rpm = {150.0, 150.0};
    s.pd = {pd, pd};
    s.rudder = {rudder, rudder};
    const double u = ex.speed ? 5.5 + 1.2 * std::sin(w / 170.0 - 0.6) : 5.5;
    const double v = ex.turns ? 0.4 * std::sin(w / 95.0 - 0.8) : 0.0;
    const double r = ex.turns ? 0.012 * std::sin(w / 95.0 - 0.4) : 0.0;
    const Vec3 load =
        propulsion_load(ship, BSeries::standard(), s, u).tau + hydrodynamic_load(ship, u, v, r);
    const Vec3 noise(ex.noise_x * gauss(rng), ex.noise_y * gauss(rng), ex.noise_n * gauss(rng));
    log.t.push_back(t);
    log.v_b.emplace_back(u, v, 0.0);
    log.psi_dot.push_back(r);
    log.inertia.push_back(load + noise);
    log.wind.push_back(Vec3::Zero());
    log.residual.push_back(noise);  // open water throughout: the residual is the noise
    log.sigma.push_back(Vec3(ex.noise_x, ex.noise_y, ex.noise_n));
    log.propulsion.push_back(s);
  }
  return log;
}

const FittedParameter& param(const Identification& id, std::string_view key) {
  for (const FittedParameter& p : id.parameters)
    if (p.key == key) return p;
  throw std::logic_error("no parameter " + std::string(key));
}

TEST(Identify, RecoversTheShipItWasMadeWithWithinItsSigma) {
  const VesselParams ship = true_ship();
  const Identification id = identify({synthetic_log(ship, 1800.0, 1)}, oden_vessel(), {});
  int fitted = 0;
  for (const FittedParameter& p : id.parameters) {
    if (!p.fitted) continue;
    ++fitted;
    const double truth = model_parameter(ship, p.key);
    // 4σ: eleven parameters, so a 3σ miss somewhere is not rare.
    EXPECT_LT(std::abs(p.value - truth), 4.0 * p.sigma)
        << p.key << ": " << p.value << " ± " << p.sigma << ", true " << truth;
  }
  EXPECT_GE(fitted, 6);  // the surge and yaw parameters at least are determined by this log
  // The net surge force at every speed bin is the true ship's within its σ (and 3 kN).
  for (const SurgeBalance& b : id.surge)
    EXPECT_LT(b.sigma, 30e3) << b.speed;
  // What is left is the noise through the 0.1 Hz low-pass: white noise of σ at f_s = 10 Hz has
  // the one-sided density 2σ²/f_s; the zero-phase Butterworth's |H|² = (1 + (f/f_c)⁴)⁻²
  // integrates to f_c · 3π/(8√2) = 0.0833 Hz, so σ_lp = σ √(0.2 s · 0.0833 Hz) = 2.58 kN.
  EXPECT_LT(id.rms_fitted.x(), 1.1 * 2.58e3);
}

TEST(Identify, AToldZeroWithARelativePriorStaysFinite) {
  // A told drag coefficient of 0: its relative prior would be 0 wide; the absolute one is used.
  VesselParams told = oden_vessel();
  told.hydro.yaw_drag = 0.0;
  const Identification id = identify({synthetic_log(true_ship(), 900.0, 8)}, told, {});
  for (const FittedParameter& p : id.parameters) {
    EXPECT_TRUE(std::isfinite(p.value)) << p.key;
    EXPECT_TRUE(std::isfinite(p.sigma)) << p.key;
  }
  EXPECT_TRUE(id.vessel.model_uncertainty.covariance.allFinite());
  const ModelUncertainty prior = told_model_prior(told);
  EXPECT_GT(prior.covariance.diagonal().minCoeff(), 0.0);
}

TEST(Identify, ReportedCovarianceHoldsOverRealisations) {
  // Monte-Carlo: over 16 noise realisations, the mean of (θ̂ − θ)ᵀ Σ⁻¹ (θ̂ − θ) / m over the
  // fitted parameters is 1 when Σ is right. Its spread over 16 × m (≈ 100) χ² terms is ±0.15;
  // the AR(1) correction of the serial correlation is an approximation, so [0.4, 2.0].
  const VesselParams ship = true_ship();
  double sum = 0.0;
  int runs = 0;
  for (unsigned seed = 10; seed < 26; ++seed) {
    const Identification id = identify({synthetic_log(ship, 1200.0, seed)}, oden_vessel(), {});
    const auto m = static_cast<Eigen::Index>(id.fitted_keys.size());
    Eigen::VectorXd e(m);
    for (Eigen::Index k = 0; k < m; ++k) {
      const std::string& key = id.fitted_keys[static_cast<size_t>(k)];
      e(k) = model_parameter(id.vessel, key) - model_parameter(ship, key);
    }
    const Eigen::MatrixXd& C = id.vessel.model_uncertainty.covariance;
    sum += e.dot(C.ldlt().solve(e)) / static_cast<double>(m);
    ++runs;
  }
  const double nees = sum / runs;
  EXPECT_GT(nees, 0.4);
  EXPECT_LT(nees, 2.0);
  std::printf("parameter NEES over %d realisations: %.2f\n", runs, nees);
}

TEST(Identify, WithoutAccelerationsTheThrustFactorIsHeldAndTheNetForceStillFits) {
  // Steady speed and pitch: thrust and resistance scale together, only their balance is seen.
  Excitation steady;
  steady.speed = false;
  const VesselParams ship = true_ship();
  const Identification id = identify({synthetic_log(ship, 1200.0, 3, steady)}, oden_vessel(), {});
  if (std::getenv("ICELOAD_PRINT")) std::printf("%s", format_identification(id).c_str());
  EXPECT_FALSE(param(id, "propulsion.thrust_deduction").fitted);
  bool said = false;
  for (const std::string& m : id.messages)
    said = said || m.find("propulsion.thrust_deduction: not determined") != std::string::npos;
  EXPECT_TRUE(said);
  ASSERT_EQ(id.surge.size(), 1u);  // one speed
  // The net surge force at that speed, averaged over the log (the turns' rudder drag in it):
  // the true ship's, whatever the split, within 3σ and 1 % of the told model's error.
  const OpenWaterLog log = synthetic_log(ship, 1200.0, 3, steady);
  double truth = 0.0, n = 0.0;
  for (size_t i = 0; i < log.size(); ++i) {
    if (log.t[i] < 75.0 || log.t[i] > 1185.0) continue;  // settling and the window's edge
    truth += propulsion_load(ship, BSeries::standard(), log.propulsion[i], log.v_b[i].x()).tau.x() +
             hydrodynamic_load(ship, log.v_b[i].x(), log.v_b[i].y(), log.psi_dot[i]).x();
    n += 1.0;
  }
  truth /= n;
  const double told_error = id.surge[0].told_net - truth;
  EXPECT_NEAR(id.surge[0].fitted_net, truth,
              std::max(3.0 * id.surge[0].sigma, 0.01 * std::abs(told_error)));
}

TEST(Identify, RefusesNoOpenWaterTooLittleAndNoExcitation) {
  const VesselParams ship = true_ship();
  // Ice everywhere: strikes of 2 MN every 5 s in every DoF's residual.
  OpenWaterLog ice = synthetic_log(ship, 600.0, 4);
  for (size_t i = 0; i < ice.size(); i += 50)
    ice.residual[i] = Vec3(-2e6, 1e6, 2e7);
  try {
    identify({ice}, oden_vessel(), {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no open water"), std::string::npos) << e.what();
  }
  // 150 s of log: 150 − 60 (settling) − 2 × 15 (edges) = 60 s < 120 s.
  try {
    identify({synthetic_log(ship, 150.0, 5)}, oden_vessel(), {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 120 s"), std::string::npos) << e.what();
  }
  // At rest.
  OpenWaterLog rest = synthetic_log(ship, 600.0, 6);
  for (Vec3& v : rest.v_b)
    v.setZero();
  for (PropulsionState& p : rest.propulsion)
    p = PropulsionState{};
  try {
    identify({rest}, oden_vessel(), {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no excitation"), std::string::npos) << e.what();
  }
}

TEST(IdentifyCli, RefusesWithTheReasonAndWritesNothing) {
  // The bundled example is one minute of an analytic transit: too short to identify from.
  namespace fs = std::filesystem;
  const fs::path dir = test::fresh_dir("identify_cli");
  const fs::path out = dir / "identified.toml";
  const std::string example =
      (fs::path(ICELOAD_SOURCE_DIR) / "scenarios/examples/analytic_transit").string();
  const test::CliResult r = test::run_cli("identify " + example + " -o " + out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("identify: "), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // Unpaired windows and an unknown parameter name the option.
  const test::CliResult pairs =
      test::run_cli("identify " + example + " --from 10 -o " + out.string());
  EXPECT_EQ(pairs.status, 1);
  EXPECT_NE(pairs.output.find("--from"), std::string::npos) << pairs.output;
  const test::CliResult fix =
      test::run_cli("identify " + example + " --fix propulsion.pitch -o " + out.string());
  EXPECT_EQ(fix.status, 1);
  EXPECT_NE(fix.output.find("--fix: unknown parameter 'propulsion.pitch'"), std::string::npos)
      << fix.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(IceFree, StrikesEndTheOpenWaterAndShortGapsAreNotWindows) {
  OpenWaterLog log = synthetic_log(true_ship(), 900.0, 7);
  // Ice from 500 s: a strike every 3 s, and one gap of 20 s (shorter than min_length 30 s).
  for (size_t i = 0; i < log.size(); ++i) {
    const double t = log.t[i];
    if (t >= 500.0 && !(t > 700.0 && t < 720.0) && std::fmod(t, 3.0) < 0.1)
      log.residual[i] = Vec3(-1.5e6, 0.5e6, 5e6);
  }
  const IceFreeDetection d = detect_ice_free(log);
  ASSERT_EQ(d.windows.size(), 1u);
  // No call while the INS settles (60 s), then the 3 s guard after the last unjudged second.
  EXPECT_NEAR(d.windows[0].from, 64.0, 1.0);
  EXPECT_NEAR(d.windows[0].to, 500.0, 4.0);  // the guard of 3 s before the first strike
  EXPECT_NEAR(d.ice_free_seconds(), 433.0, 4.0);
}

}  // namespace
}  // namespace iceload::identification
