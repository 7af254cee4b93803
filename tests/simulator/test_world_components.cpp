// The World's components one at a time: each against an analytic value or a statistic of its own
// model, without the rest of the World.
#include <gtest/gtest.h>

#include <cmath>

#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/load_models.hpp"
#include "sim_support.hpp"
#include "simulator/src/field_streaming.hpp"
#include "simulator/src/hull_forces.hpp"
#include "simulator/src/integrator.hpp"
#include "simulator/src/metocean.hpp"
#include "simulator/src/propulsion.hpp"
#include "simulator/src/schedule.hpp"
#include "simulator/src/truth_recorder.hpp"

namespace iceload::sim {
namespace {

TEST(WorldComponents, ScheduleRejectsARateThatDoesNotDivide) {
  SimOptions o;
  o.sensors.gnss_rate = 3.0;  // 100 / 3 is no whole number
  EXPECT_THROW(make_schedule(o), InputError);
  o.sensors.gnss_rate = 4.0;
  const Schedule s = make_schedule(o);
  EXPECT_EQ(s.sensors.gnss, 25);
  EXPECT_EQ(s.contact_every, 2);
  EXPECT_EQ(s.field_every, 50);
}

TEST(WorldComponents, TruthRecorderAveragesEachIntervalAndStartsAfresh) {
  TruthRecorder truth(4);
  HullState s;
  s.p_n = Vec3(1.0, 2.0, 3.0);
  for (long n = 1; n <= 8; ++n) {
    LoadSet L;
    L.ice[0] = static_cast<double>(n);  // 1..4 then 5..8: means 2.5 and 6.5 (exact in binary)
    L.added_mass[5] = -2.0 * static_cast<double>(n);
    L.contacts = static_cast<int>(n % 2);
    Samples out;
    truth.record(n, s, Vec3(static_cast<double>(n), 0.0, 0.0), Vec3::Zero(), L, out);
    EXPECT_EQ(out.truth_due, n % 4 == 0) << n;
    if (!out.truth_due) continue;
    const double mean = n == 4 ? 2.5 : 6.5;
    EXPECT_EQ(out.motion[0], 1.0);
    EXPECT_EQ(out.motion[12], mean);  // ax
    EXPECT_EQ(out.loads[0], mean);    // ice_X
    EXPECT_EQ(out.loads[35], -2.0 * mean);
    EXPECT_EQ(out.loads[36], 0.5);  // contacts
  }
}

TEST(WorldComponents, MeanWindBlowsFromItsDirectionAndMovesWithTheShip) {
  SimOptions o = test::calm_options(0.0);
  o.sensors.noise_free = true;  // no gusts
  o.wind.mean_speed = 10.0;
  o.wind.direction_from = 270.0 * kDegToRad;  // from the west: blows towards the east
  Metocean m(o, 0.01);
  m.advance();
  const Vec3 wind_n = m.wind_n();
  EXPECT_NEAR(wind_n.x(), 0.0, 1e-12);
  EXPECT_NEAR(wind_n.y(), 10.0, 1e-12);
  // Heading north at 5 m/s, yawing at 0.1 rad/s: at 30 m above CO the air's relative velocity
  // is the wind minus (v + ω × l) (analytic).
  HullState s;
  s.v_b = Vec3(5.0, 0.0, 0.0);
  s.omega_b = Vec3(0.0, 0.0, 0.1);
  const Vec3 l(10.0, 0.0, -30.0);
  const Vec3 rel = relative_wind_b(s, wind_n, l);
  EXPECT_NEAR(rel.x(), -5.0, 1e-12);
  EXPECT_NEAR(rel.y(), 10.0 - 0.1 * 10.0, 1e-12);
  EXPECT_NEAR(rel.z(), 0.0, 1e-12);
}

TEST(WorldComponents, GustsAreStationaryWithTheirSigma) {
  SimOptions o;
  o.wind.gust_sigma = 1.5;
  o.wind.gust_time = 20.0;
  const double dt = 1.0;  // 2·10⁵ steps = 10⁴ correlation times
  Metocean m(o, dt);
  double sum = 0.0, sum2 = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    m.advance();
    sum += m.state().gust;
    sum2 += m.state().gust * m.state().gust;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // Monte Carlo: 2·10⁵ steps with an integrated correlation time of (1 + φ)/(1 − φ) ≈ 40 steps
  // are ≈ 5000 independent samples: the sample variance is within √(2/5000) ≈ 2 % of σ² (1σ), so
  // 10 % is 5σ; the mean within σ/√5000 ≈ 0.014 σ (1σ), so 0.1 σ is 7σ.
  EXPECT_NEAR(var, 1.5 * 1.5, 0.1 * 1.5 * 1.5);
  EXPECT_NEAR(mean, 0.0, 0.1 * 1.5);
}

TEST(WorldComponents, HeaveDampingOpposesTheHeaveVelocity) {
  const SimOptions o = test::calm_options(0.0);
  const HullForces f(o);
  HullState s;
  s.v_b = Vec3(0.0, 0.0, 0.5);
  const Vec6 tau = f.hydro(s, Vec3::Zero());
  const HullForceModel& m = f.model();
  EXPECT_GT(m.c_heave, 0.0);
  // Linear plus quadratic (analytic).
  EXPECT_NEAR(tau[2], -m.c_heave * 0.5 - m.c_heave_quad * 0.25, 1e-9 * m.c_heave);
  // No relative air, no wind load.
  EXPECT_EQ(f.wind(Vec3::Zero()).norm(), 0.0);
}

TEST(WorldComponents, IntegratorGivesTheAddedMassItsShareOfASurgeForce) {
  const SimOptions o = test::calm_options(0.0);
  const HullForces f(o);
  const MassProperties& mp = f.model().mass;
  const Integrator integ(mp, 0.01);
  HullState s = integ.initial_state(o.run);
  LoadSet L;
  const double F = 1.0e6;  // N
  L.prop[0] = F;
  const HullAcceleration a = integ.step(L, 0, s);
  // At rest: ν̇ = F / (m + A11), the rigid body takes m ν̇ and the added mass −A11 ν̇ (analytic).
  const double nu_dot = F / (mp.mass + mp.added_mass.x());
  EXPECT_NEAR(a.a_b.x(), nu_dot, 1e-12 * nu_dot);
  EXPECT_NEAR(a.added_mass[0], -mp.added_mass.x() * nu_dot, 1e-9 * F);
  EXPECT_NEAR(s.v_n.x(), 0.01 * nu_dot, 1e-12 * nu_dot);
  EXPECT_NEAR(s.p_n.x(), 0.01 * 0.01 * nu_dot, 1e-12 * nu_dot);
}

TEST(WorldComponents, SolvePitchInvertsThePropellerThrust) {
  SimOptions o = test::calm_options(6.0);
  o.truth.model = TruthModel::estimator;  // the open B-series of the told model
  const Propulsion p(o, std::nullopt, 0.01, 10);
  const PropulsionModel& m = p.model();
  for (const double thrust : {1.0e5, 4.0e5, -1.0e5}) {
    const double pd = p.solve_pitch(thrust, 150.0, 5.0);
    ASSERT_GT(pd, m.autopilot.pd_min);
    ASSERT_LT(pd, m.autopilot.pd_max);
    const double t =
        propeller_thrust(m.vessel.propulsion, m.vessel.env, BSeries::standard(), 150.0, pd, 5.0);
    // 40 bisections of the pitch range: 2.4 / 2⁴⁰ in P/D, far below 1 N of thrust.
    EXPECT_NEAR(t, thrust, 1.0) << thrust;
  }
}

TEST(WorldComponents, SolvePitchInvertsTheDuctedPropellerOfTheIndependentTruth) {
  const SimOptions o = test::calm_options(6.0);
  const HullForces f(o);
  ASSERT_TRUE(f.model().ship.has_value());
  const Propulsion p(o, f.model().ship, 0.01, 10);
  for (const double thrust : {1.0e5, 4.0e5, -1.0e5}) {
    const double pd = p.solve_pitch(thrust, 150.0, 5.0);
    const double t = thrust_torque(f.model().ship->propeller, 1025.0, 150.0, pd, 5.0).thrust_n;
    // 40 bisections: far below 1 N of thrust (the Ka curves are continuous in P/D).
    EXPECT_NEAR(t, thrust, 1.0) << thrust;
  }
}

TEST(WorldComponents, RudderSlewsAtItsRateLimit) {
  SimOptions o = test::calm_options(0.0);
  o.autopilot.rudder = {{0.0, 20.0 * kDegToRad}};  // manual: hard over at once
  Propulsion p(o, std::nullopt, 0.01, 10);
  const HullState s;
  for (long k = 0; k < 100; ++k)
    p.control(k, static_cast<double>(k) * 0.01, s);
  // 1 s at 2.3 °/s, far from the 20 ° command (analytic).
  EXPECT_NEAR(p.actuators().rudder[0], o.autopilot.rudder_rate * 1.0, 1e-12);
  EXPECT_NEAR(p.actuators().rudder[1], o.autopilot.rudder_rate * 1.0, 1e-12);
}

TEST(WorldComponents, StreamingRetiresFloesOutsideTheWindowAndTimesThoseUnderTheHull) {
  SimOptions o = test::calm_options(0.0);  // ice off: nothing spawns
  FieldStreaming field(o, 0.5);
  HullState s;  // at the origin, heading north
  FloeMotion far_astern;
  far_astern.id = 3;
  far_astern.c_n = Vec3(-o.ice.window_astern - 1.0, 0.0, 0.0);
  FloeMotion under;
  under.id = 8;
  under.awake = true;
  under.thickness = 1.0;
  under.c_n = Vec3(0.0, 0.0, 5.0);  // amidships, 5 m down
  FieldChanges ch = field.update(s, {far_astern, under});
  ASSERT_EQ(ch.retire.size(), 1u);
  EXPECT_EQ(ch.retire[0], 0u);
  EXPECT_TRUE(ch.spawn.empty());
  EXPECT_EQ(field.state().max_under_hull, 0.5);
  ch = field.update(s, {under});
  EXPECT_TRUE(ch.retire.empty());
  EXPECT_EQ(field.state().max_under_hull, 1.0);
  // Surfaced: its time starts again (the maximum stays).
  under.c_n.z() = 0.0;
  field.update(s, {under});
  under.c_n.z() = 5.0;
  field.update(s, {under});
  EXPECT_EQ(field.state().under_hull_time.at(8), 0.5);
  EXPECT_EQ(field.state().max_under_hull, 1.0);
  EXPECT_TRUE(field.state().finite);
}

TEST(WorldComponents, StreamingSpawnsNoFloeOnTheHullsFootprint) {
  SimOptions o = test::small_ice_options();
  FieldStreaming field(o, 0.5);
  const HullState s;
  const FieldChanges ch = field.update(s, {});
  ASSERT_FALSE(ch.spawn.empty());
  const double half_l = 0.5 * o.vessel.ship.length_overall + 5.0;
  const double half_b = 0.5 * o.vessel.ship.beam + 5.0;
  for (const FloeSpec& f : ch.spawn) {
    const bool on_hull = std::abs(f.centre_ne.x()) < half_l && std::abs(f.centre_ne.y()) < half_b;
    EXPECT_FALSE(on_hull) << f.centre_ne.transpose();
  }
  EXPECT_GT(field.state().tiles.size(), 0u);
}

}  // namespace
}  // namespace iceload::sim
