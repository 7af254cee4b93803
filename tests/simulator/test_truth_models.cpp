// The truth's two models in the World: the independent ship (ship_physics.hpp) and the
// estimator's shared one; the current; what truth/ records of them.
#include <gtest/gtest.h>

#include <toml++/toml.h>
#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

#include "iceload/estimator/error.hpp"
#include "iceload/estimator/load_models.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/simulator/run.hpp"
#include "sim_support.hpp"
#include "simulator/src/hull_forces.hpp"

namespace iceload::sim {
namespace {

SimOptions turning(TruthModel model) {
  SimOptions o = test::calm_options(6.0);
  o.truth.model = model;
  o.autopilot.rudder = {{0.0, 0.0}, {2.0, 20.0 * kDegToRad}};
  return o;
}

TEST(TruthModels, TheSharedModelIsTheEstimatorsEquationThirtySix) {
  // With `model = "estimator"` the truth's surge, sway and yaw hydrodynamics are eq. (36) with the
  // told coefficients, to the bit; the independent truth's are not (MMG + Holtrop differ by far
  // more than 10 % here).
  for (const TruthModel model : {TruthModel::estimator, TruthModel::independent}) {
    World w(turning(model));
    double largest_rel = 0.0;
    for (int k = 0; k < 2000; ++k) {  // 20 s, 18 of them turning
      const HullState s = w.hull();   // the state the loads of the next step are evaluated at
      w.step();
      const double psi_dot = T_euler(s.euler).row(2).dot(s.omega_b);
      const Vec3 told = hydrodynamic_load(w.options().vessel, s.v_b.x(), s.v_b.y(), psi_dot);
      const Vec6& h = w.loads().hydro;
      const Vec3 truth(h[0], h[1], h[5]);
      if (model == TruthModel::estimator) {
        ASSERT_TRUE(truth == told) << k << ": " << truth.transpose() << " vs " << told.transpose();
      } else {
        largest_rel = std::max(largest_rel, (truth - told).norm() / told.norm());
      }
    }
    if (model == TruthModel::independent) {
      EXPECT_GT(largest_rel, 0.1);
    }
  }
}

TEST(TruthModels, IndependentTruthUsesItsOwnAddedMasses) {
  const SimOptions o = test::calm_options(0.0);
  const HullForces f(o);
  const Vec3 mmg = mmg_added_masses(*f.model().ship);
  EXPECT_EQ(f.model().mass.added_mass.x(), mmg.x());
  EXPECT_EQ(f.model().mass.added_mass.y(), mmg.y());
  EXPECT_EQ(f.model().mass.added_inertia.z(), mmg.z());
  // Not the told ones (1.1 m, 2.0 m of the paper): Oden's MMG m′_x = 0.05 m′, m′_y ≈ 0.75 m′.
  EXPECT_NEAR(mmg.x() / o.vessel.ship.mass, 0.05, 0.005);
  EXPECT_NE(mmg.y(), o.vessel.ship.added_mass_sway * o.vessel.ship.mass);
}

TEST(TruthModels, ThrustDeductionRisesWithPropellerLoading) {
  const SimOptions o = test::calm_options(0.0);
  const ShipPhysics ship = make_ship_physics(o, make_hull_mesh(o.vessel, o.hull));
  const double u = 6.0;
  const double t_ow = ship.open_water_deduction_at(u);
  const double T_ow = ship.resistance_at(u) / (2.0 * (1.0 - t_ow));
  // At the open-water self-propulsion point the loading term vanishes (by its definition).
  EXPECT_NEAR(ship.thrust_deduction(u, T_ow), t_ow, 1e-3);
  // Four times the thrust (ice resistance) gives a larger t; bollard pull the largest, bounded.
  const double t_ice = ship.thrust_deduction(u, 4.0 * T_ow);
  const double t_bollard = ship.thrust_deduction(0.0, 900e3);
  EXPECT_GT(t_ice, t_ow + 0.02);
  EXPECT_GT(t_bollard, t_ice);
  EXPECT_LE(t_bollard, 0.5);
  std::printf("thrust deduction at 6 m/s: open water %.3f, 4× its thrust %.3f; bollard %.3f\n",
              t_ow, t_ice, t_bollard);
  // A constant told to the truth replaces the regression and the loading term.
  SimOptions c = o;
  c.truth.propulsion.thrust_deduction = 0.2;
  c.truth.propulsion.wake_fraction = 0.15;
  const ShipPhysics fixed = make_ship_physics(c, make_hull_mesh(c.vessel, c.hull));
  EXPECT_EQ(fixed.thrust_deduction(u, 4.0 * T_ow), 0.2);
  EXPECT_EQ(fixed.wake_at(3.0), 0.15);
}

TEST(TruthModels, ResistanceTableIsHoltropAtItsNodes) {
  const SimOptions o = test::calm_options(0.0);
  const ShipPhysics ship = make_ship_physics(o, make_hull_mesh(o.vessel, o.hull));
  for (const double u : {1.0, 3.0, 6.0, 7.5}) {
    const double R = holtrop_resistance(ship.form, u, kTruthHoltropVersion).total_N;
    EXPECT_NEAR(ship.resistance_at(u), R, 1e-9 * R) << u;  // u on the 0.05 m/s grid
    EXPECT_NEAR(ship.hull_force(u, 0.0, 0.0).x(), -R, 1e-9 * R) << u;
    EXPECT_NEAR(ship.hull_force(-u, 0.0, 0.0).x(), R, 1e-9 * R) << u;  // astern: opposes it
  }
  EXPECT_EQ(ship.hull_force(0.0, 0.0, 0.0), Vec3::Zero());
}

TEST(TruthModels, SelfPropulsionBalancesThrustAndResistance) {
  const SimOptions o = test::calm_options(0.0);
  const ShipPhysics ship = make_ship_physics(o, make_hull_mesh(o.vessel, o.hull));
  const auto points = truth_self_propulsion(o, {3.0, 6.0});
  ASSERT_EQ(points.size(), 2u);
  for (const SelfPropulsionPoint& q : points) {
    PropulsionState act;
    act.rpm = {o.autopilot.shaft_rpm, o.autopilot.shaft_rpm};
    act.pd = {q.pitch_ratio, q.pitch_ratio};
    // The propulsion block at that pitch gives the resistance back (60 bisections: round-off).
    const double X = ship.propulsion_force(act, q.speed, 0.0, 0.0).xyn.x();
    EXPECT_NEAR(X, q.resistance, 1e-6 * q.resistance) << q.speed;
    EXPECT_NEAR(q.shaft_power, 2.0 * kPi * o.autopilot.shaft_rpm / 60.0 * q.shaft_torque, 1.0);
  }
  EXPECT_GT(points[1].shaft_power, points[0].shaft_power);
  EXPECT_THROW(truth_self_propulsion(o, {0.0}), InputError);
}

// Metres east and north of the origin of a GNSS fix.
Vec3 local(const SimOptions& o, const std::array<double, 3>& fix) {
  const GeographicLib::LocalCartesian geo(o.sensors.origin_lat, o.sensors.origin_lon,
                                          o.sensors.origin_alt);
  double x, y, z;
  geo.Forward(fix[0], fix[1], fix[2], x, y, z);
  return {y, x, -z};  // north, east, down
}

TEST(TruthModels, InACurrentGnssSeesTheGroundTrackAndTheHullTheWater) {
  // A 0.5 m/s beam current setting east; the ship heads north at 6 m/s. Once the sway has
  // settled, the GNSS fixes move east at the current's speed while the hull's velocity through
  // the water has no sway. Noise-free sensors: the fixes are exact.
  SimOptions o = test::calm_options(6.0);
  o.sensors.noise_free = true;
  o.truth.current.speed = 0.5;
  o.truth.current.direction_to = 90.0 * kDegToRad;
  World w(o);
  std::array<double, 3> fix0{}, fix1{};
  double t0 = 0.0, t1 = 0.0;
  for (int k = 0; k < 30000; ++k) {  // 300 s
    w.step();
    if (!w.samples().gnss_due) continue;
    if (w.time() <= 200.0) fix0 = w.samples().gnss, t0 = w.time();
    fix1 = w.samples().gnss, t1 = w.time();
  }
  const Vec3 ground = (local(o, fix1) - local(o, fix0)) / (t1 - t0);
  std::printf("beam current 0.5 m/s: ground velocity %.4f north, %.4f east m/s\n", ground.x(),
              ground.y());
  // The heading loop keeps the bow north; the water-relative sway decays (the MMG hull's sway
  // damping), so the ground track sets east at the current's 0.5 m/s (1 cm/s: the residual
  // sway and heading correction over the last 100 s).
  EXPECT_NEAR(ground.y(), 0.5, 0.01);
  const Vec3 through_water = w.hull().v_b - w.hull().R_nb.transpose() * Vec3(0.0, 0.5, 0.0);
  EXPECT_NEAR(through_water.y(), 0.0, 0.01);
  EXPECT_NEAR(w.hull().v_b.x(), 6.0, 0.06);  // the autopilot holds the speed over ground
}

TEST(TruthModels, AHeadCurrentLoadsTheHullWithTheResistanceThroughTheWater) {
  // A 0.5 m/s current setting south against a ship making 6 m/s over ground north: the hull
  // meets the water at 6.5 m/s and its resistance is Holtrop's at 6.5 m/s, not at 6.
  SimOptions o = test::calm_options(6.0);
  o.truth.current.speed = 0.5;
  o.truth.current.direction_to = 180.0 * kDegToRad;
  World w(o);
  for (int k = 0; k < 30000; ++k)
    w.step();
  const HullForces f(o);
  const double u_water = w.hull().v_b.x() + 0.5;
  const double R = f.model().ship->resistance_at(u_water);
  EXPECT_NEAR(w.hull().v_b.x(), 6.0, 0.06);
  // 1 %: the MMG X′_vv, X′_rr terms of the small residual sway and yaw of the heading loop.
  EXPECT_NEAR(-w.loads().hydro[0], R, 0.01 * R);
  EXPECT_GT(R, 1.1 * f.model().ship->resistance_at(6.0));
}

TEST(TruthModels, FloesDriftWithTheCurrent) {
  SimOptions o = test::calm_options(0.0);
  o.truth.current.speed = 0.3;
  o.truth.current.direction_to = 45.0 * kDegToRad;
  World w(o);
  FloeSpec floe;
  floe.centre_ne = Vec2(200.0, 0.0);  // far ahead of the ship at rest
  floe.thickness = 1.0;
  floe.polygon = {Vec2(-5, -5), Vec2(5, -5), Vec2(5, 5), Vec2(-5, 5)};
  w.add_floe(floe, 0.3 * Vec3(std::cos(kPi / 4), std::sin(kPi / 4), 0.0));
  const Vec3 start = w.floe_positions().at(0);
  for (int k = 0; k < 6000; ++k)
    w.step();  // 60 s
  const Vec3 moved = w.floe_positions().at(0) - start;
  // 0.3 m/s × 60 s = 18 m along 045°: the floe at rest in the water is carried with it (1 cm:
  // it settles in heave and rocks).
  EXPECT_NEAR(moved.x(), 18.0 * std::cos(kPi / 4), 0.01);
  EXPECT_NEAR(moved.y(), 18.0 * std::sin(kPi / 4), 0.01);
}

TEST(TruthModels, NewtonsLawHoldsInACurrent) {
  SimOptions o = test::calm_options(6.0);
  o.truth.current.speed = 0.8;
  o.truth.current.direction_to = 60.0 * kDegToRad;
  o.truth.current.meander_amplitude = 20.0 * kDegToRad;
  o.truth.current.meander_period = 50.0;
  o.autopilot.rudder = {{0.0, 0.0}, {5.0, 15.0 * kDegToRad}};
  World w(o);
  const MassProperties& mp = w.mass();
  const Vec3 p0 = mp.mass * w.hull().v_n, h0 = w.hull().h_n;
  Vec3 impulse = Vec3::Zero(), angular = Vec3::Zero();
  double scale_f = 0.0, scale_m = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const Mat3 R = w.hull().R_nb;
    w.step();
    const Vec6 tau = w.loads().total();
    impulse += w.dt() * R * tau.head<3>();
    angular += w.dt() * R * tau.tail<3>();
    scale_f += w.dt() * w.loads().hydro.head<3>().norm();
    scale_m += w.dt() * w.loads().hydro.tail<3>().norm();
  }
  // As Dynamics.NewtonsLawHoldsWithIceContacts: exact up to round-off (1e-6 of the impulse).
  EXPECT_LT((mp.mass * w.hull().v_n - p0 - impulse).norm(), 1e-6 * scale_f);
  EXPECT_LT((w.hull().h_n - h0 - angular).norm(), 1e-6 * scale_m);
}

TEST(TruthModels, RunDirectoryRecordsTheIndependentTruth) {
  SimOptions o = test::calm_options(6.0);
  o.run.duration = 5.0;
  const auto dir = test::temp_dir("truth_ship");
  run_simulation(o, dir);
  // truth/ship.toml: valid TOML with the model's tables.
  const toml::table ship = toml::parse_file((dir / rundir::kTruthShipFile).string());
  EXPECT_EQ(ship["model"].value_or(std::string()), "independent");
  for (const char* t :
       {"hull_form", "mmg", "rudders", "propellers", "resistance", "wind", "current"})
    EXPECT_TRUE(ship.contains(t)) << t;
  EXPECT_GT(ship["mmg"]["m_y"].value_or(0.0), 0.0);
  // The shaft torque and power columns, and the rudders' share of the load.
  const auto prop = test::read_csv(dir / rundir::kPropulsionFile, {"torque_port", "power_stbd"});
  ASSERT_FALSE(prop.empty());
  EXPECT_GT(prop.back()[0], 1e4);  // N m: Oden at 6 m/s ≈ 165 kN m a shaft
  EXPECT_GT(prop.back()[1], 1e6);  // W
  const auto loads = test::read_csv(dir / rundir::kTruthLoadsFile, {"rudder_X", "prop_X"});
  ASSERT_FALSE(loads.empty());
  // The told vessel's lever arms are the surveyed ones; truth/vessel.toml has the true ones.
  const VesselParams told = parse_vessel_toml(dir / rundir::kVesselFile);
  const VesselParams truth = parse_vessel_toml(dir / rundir::kTruthVesselFile);
  EXPECT_EQ(truth.imus[0].lever_arm_b, o.vessel.imus[0].lever_arm_b);
  EXPECT_NE(told.imus[0].lever_arm_b, o.vessel.imus[0].lever_arm_b);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace iceload::sim
