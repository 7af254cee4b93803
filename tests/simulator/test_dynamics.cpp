// Hull dynamics: Newton's law on the truth, the open-water speed balance and turning.
#include <gtest/gtest.h>

#include <cmath>

#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/load_models.hpp"
#include "iceload/simulator/run.hpp"
#include "sim_support.hpp"
#include "simulator/src/hull_forces.hpp"

namespace iceload::sim {
namespace {

TEST(Dynamics, NewtonsLawHoldsWithIceContacts) {
  SimOptions o = test::small_ice_options();
  World w(o);
  const MassProperties& mp = w.mass();
  const Vec3 p0 = mp.mass * w.hull().v_n, h0 = w.hull().h_n;
  Vec3 impulse = Vec3::Zero(), angular = Vec3::Zero();
  double scale_f = 0.0, scale_m = 0.0, ice_impulse = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 20 s into the field
    const Mat3 R = w.hull().R_nb;   // the attitude the loads are evaluated at
    w.step();
    const Vec6 tau = w.loads().total();
    impulse += w.dt() * R * tau.head<3>();
    angular += w.dt() * R * tau.tail<3>();
    const LoadSet& L = w.loads();
    for (const Vec6* c : {&L.ice, &L.hydro, &L.restoring, &L.prop, &L.wind, &L.added_mass}) {
      scale_f += w.dt() * c->head<3>().norm();
      scale_m += w.dt() * c->tail<3>().norm();
    }
    ice_impulse += w.dt() * L.ice.head<3>().norm();
  }
  ASSERT_GT(ice_impulse, 1e5);  // the hull did meet ice (N s)
  // Momentum change = integral of all loads; relative to the loads' total impulse (the issue's
  // 1e-6; the integrator makes it exact up to round-off).
  EXPECT_LT((mp.mass * w.hull().v_n - p0 - impulse).norm(), 1e-6 * scale_f);
  EXPECT_LT((w.hull().h_n - h0 - angular).norm(), 1e-6 * scale_m);
}

TEST(Dynamics, TruthFileObeysNewtonRowByRow) {
  SimOptions o = test::small_ice_options();
  o.run.duration = 10.0;
  o.run.truth_rate = 20.0;  // averaged over 5 substeps: linear, so m ā = Σ τ̄ still holds
  const auto dir = test::temp_dir("run");
  run_simulation(o, dir);
  const MassProperties mp = mass_properties(o.vessel, o.hull);
  std::vector<std::string> cols = {"ax", "ay", "az"};
  const auto motion = test::read_csv(dir / "truth/motion.csv", cols);
  std::vector<std::string> lc;
  for (const char* g : {"ice", "hydro", "prop", "wind", "restoring", "added_mass"}) {
    for (const char* d : {"X", "Y", "Z"})
      lc.push_back(std::string(g) + "_" + d);
  }
  const auto loads = test::read_csv(dir / "truth/loads.csv", lc);
  ASSERT_EQ(motion.size(), loads.size());
  ASSERT_EQ(motion.size(), 200u);
  for (size_t r = 0; r < motion.size(); ++r) {
    double scale = 0.0;
    for (int d = 0; d < 3; ++d) {
      double sum = 0.0;
      for (int g = 0; g < 6; ++g) {
        sum += loads[r][static_cast<size_t>(3 * g + d)];
        scale = std::max(scale, std::abs(loads[r][static_cast<size_t>(3 * g + d)]));
      }
      // Exact up to round-off of the sums and the shortest round-trip print: 1e-9 of the
      // largest component.
      EXPECT_NEAR(mp.mass * motion[r][static_cast<size_t>(d)], sum, 1e-9 * scale) << r;
    }
  }
  std::filesystem::remove_all(dir);
}

// The speed at which the propellers at a given pitch balance eq. (36) in surge (the truth is
// the estimator's model).
double balance_speed(const VesselParams& v, const PropulsionState& act) {
  double lo = 0.1, hi = 15.0;
  for (int it = 0; it < 80; ++it) {
    const double u = 0.5 * (lo + hi);
    // Propellers, eq. (36), and the air drag of the ship's own speed in calm air, eq. (38).
    const double X = propulsion_load(v, BSeries::standard(), act, u).tau.x() +
                     hydrodynamic_load(v, u, 0.0, 0.0).x() + wind_load(v, u, 0.0).x();
    (X > 0.0 ? lo : hi) = u;
  }
  return 0.5 * (lo + hi);
}

// The same with the independent truth: ducted propellers with Holtrop's w and the loading-
// dependent t, Holtrop's resistance, Blendermann's head wind of the ship's own speed.
double balance_speed(const ShipPhysics& ship, const PropulsionState& act) {
  double lo = 0.1, hi = 15.0;
  for (int it = 0; it < 80; ++it) {
    const double u = 0.5 * (lo + hi);
    const double X = ship.propulsion_force(act, u, 0.0, 0.0).xyn.x() +
                     ship.hull_force(u, 0.0, 0.0).x() + ship.wind_force(Vec3(-u, 0.0, 0.0)).x();
    (X > 0.0 ? lo : hi) = u;
  }
  return 0.5 * (lo + hi);
}

TEST(Dynamics, OpenWaterSteadySpeedBalancesThrustAndResistance) {
  for (const TruthModel model : {TruthModel::independent, TruthModel::estimator}) {
    SimOptions o = test::calm_options(4.0);
    o.autopilot.speed = {{0.0, 6.0}};
    o.truth.model = model;
    World w(o);
    for (int k = 0; k < 30000; ++k)
      w.step();  // 300 s: ≫ the 25 s closed-loop time constant
    const double u = w.hull().v_b.x();
    EXPECT_NEAR(u, 6.0, 0.06);  // the autopilot holds the commanded speed (1 %)
    // Independent of the controller: at the final pitch, thrust equals resistance at this speed
    // (1 %: the residual acceleration after 300 s).
    if (model == TruthModel::estimator) {
      EXPECT_NEAR(u, balance_speed(o.vessel, w.actuators()), 0.01 * u);
    } else {
      const HullForces forces(o);
      EXPECT_NEAR(u, balance_speed(*forces.model().ship, w.actuators()), 0.01 * u);
    }
    const LoadSet& L = w.loads();
    EXPECT_NEAR(L.prop[0], -(L.hydro[0] + L.wind[0]), 0.01 * L.prop[0]);
  }
}

TEST(Dynamics, RudderStepTurnsTheShipToTheExpectedSide) {
  for (double sign : {1.0, -1.0}) {
    SimOptions o = test::calm_options(6.0);
    o.autopilot.rudder = {{0.0, 0.0}, {5.0, sign * 10.0 * kDegToRad}};
    World w(o);
    // 15 s after the step. (The paper's eq. (36) has no stabilising sway lift, and the Munk
    // moment of C_A is destabilising: with the rudder held the ship keeps turning ever faster,
    // so the check is made early; the autopilot stabilises it in normal runs.)
    for (int k = 0; k < 2000; ++k)
      w.step();
    // Positive rudder turns the ship to starboard (design.md): yaw rate and heading change
    // carry the rudder's sign; the ship drifts outwards (v opposite to the turn).
    EXPECT_GT(sign * w.hull().omega_b.z(), 0.002) << sign;
    EXPECT_GT(sign * w.hull().euler.z(), 1.0 * kDegToRad) << sign;
    EXPECT_LT(sign * w.hull().v_b.y(), 0.0) << sign;
  }
}

TEST(Dynamics, DecelerationReversesPitch) {
  SimOptions o = test::calm_options(6.0);
  o.autopilot.speed = {{0.0, 6.0}, {10.0, 3.0}};
  World w(o);
  double pd_min = 1.0;
  for (int k = 0; k < 30000; ++k) {  // 300 s: the PI loop's integral time is 60 s
    w.step();
    pd_min = std::min(pd_min, w.actuators().pd[0]);
  }
  EXPECT_LT(pd_min, 0.0);                   // reversed pitch while braking, as the paper
  EXPECT_NEAR(w.hull().v_b.x(), 3.0, 0.1);  // settles at the new command
}

}  // namespace
}  // namespace iceload::sim
