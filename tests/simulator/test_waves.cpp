// The seaway in the World ([waves]): Newton's law with the wave load, the truth's wave columns,
// determinism, and the hull's heave and pitch following a long swell.
#include <gtest/gtest.h>

#include <cmath>

#include "iceload/simulator/run.hpp"
#include "sim_support.hpp"
#include "simulator/src/hull_forces.hpp"

namespace iceload::sim {
namespace {

SimOptions head_sea(double hs, double tp, bool regular = false) {
  SimOptions o = test::calm_options(6.0);
  o.run.initial_heading = 0.0;
  o.autopilot.heading = {{0.0, 0.0}};
  o.waves.enabled = true;
  o.waves.sea.hs = hs;
  o.waves.sea.tp = tp;
  o.waves.sea.direction = 0.0;  // from the north: head seas for a ship heading north
  o.waves.sea.regular = regular;
  return o;
}

TEST(Waves, NewtonsLawHoldsInAHeadSea) {
  SimOptions o = head_sea(2.0, 9.0);
  World w(o);
  const MassProperties& mp = w.mass();
  const Vec3 p0 = mp.mass * w.hull().v_n, h0 = w.hull().h_n;
  Vec3 impulse = Vec3::Zero(), angular = Vec3::Zero();
  double scale_f = 0.0, scale_m = 0.0, wave_impulse = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Mat3 R = w.hull().R_nb;
    w.step();
    const Vec6 tau = w.loads().total();
    impulse += w.dt() * R * tau.head<3>();
    angular += w.dt() * R * tau.tail<3>();
    const LoadSet& L = w.loads();
    for (const Vec6* c :
         {&L.ice, &L.hydro, &L.restoring, &L.prop, &L.wind, &L.added_mass, &L.wave}) {
      scale_f += w.dt() * c->head<3>().norm();
      scale_m += w.dt() * c->tail<3>().norm();
    }
    wave_impulse += w.dt() * L.wave.head<3>().norm();
  }
  // H_s 2 m on Oden: mega-newtons of Froude–Krylov heave force (N s over 20 s).
  ASSERT_GT(wave_impulse, 1e7);
  EXPECT_LT((mp.mass * w.hull().v_n - p0 - impulse).norm(), 1e-6 * scale_f);
  EXPECT_LT((w.hull().h_n - h0 - angular).norm(), 1e-6 * scale_m);
}

TEST(Waves, TruthHasTheWaveColumnsAndObeysNewtonRowByRow) {
  SimOptions o = head_sea(2.0, 9.0);
  o.run.duration = 10.0;
  o.run.truth_rate = 20.0;
  const auto dir = test::temp_dir("run");
  run_simulation(o, dir);
  const MassProperties mp = mass_properties(o.vessel, o.hull);
  const auto motion = test::read_csv(dir / "truth/motion.csv", {"ax", "ay", "az"});
  std::vector<std::string> lc;
  for (const char* g : {"ice", "hydro", "prop", "wind", "restoring", "added_mass", "wave"})
    for (const char* d : {"X", "Y", "Z"})
      lc.push_back(std::string(g) + "_" + d);
  const auto loads = test::read_csv(dir / "truth/loads.csv", lc);
  ASSERT_EQ(motion.size(), loads.size());
  double max_wave_z = 0.0;
  for (size_t r = 0; r < motion.size(); ++r) {
    double scale = 0.0;
    for (int d = 0; d < 3; ++d) {
      double sum = 0.0;
      for (int g = 0; g < 7; ++g) {
        sum += loads[r][static_cast<size_t>(3 * g + d)];
        scale = std::max(scale, std::abs(loads[r][static_cast<size_t>(3 * g + d)]));
      }
      EXPECT_NEAR(mp.mass * motion[r][static_cast<size_t>(d)], sum, 1e-9 * scale) << r;
    }
    max_wave_z = std::max(max_wave_z, std::abs(loads[r][3 * 6 + 2]));
  }
  EXPECT_GT(max_wave_z, 1e6);
  // Deterministic: the same scenario again gives the same file; another wave seed another sea.
  const auto again = test::temp_dir("again");
  run_simulation(o, again);
  EXPECT_EQ(test::read_csv(again / "truth/loads.csv", lc), loads);
  o.waves.seed = 12345;
  const auto other = test::temp_dir("other");
  run_simulation(o, other);
  EXPECT_NE(test::read_csv(other / "truth/loads.csv", lc), loads);
  for (const auto& d : {dir, again, other})
    std::filesystem::remove_all(d);
}

// In a swell much longer than the ship the hull rides the surface: heave amplitude over wave
// amplitude → 1 and pitch amplitude over the wave slope k a → 1, at rest and under way. At T = 40
// and 60 s (λ = 2.5 and 5.6 km, 23 and 52 L) the encounter frequency at 6 m/s into the swell is at
// most a fifth of the natural heave and pitch frequencies (hydrostatics tests: ≈ 8 s), so the
// quasi-static limit holds to (ω_e/ω_n)² ≤ 5 %, and the static Froude–Krylov pitch moment over
// the restoring one is 1.025 on this mesh: 8 % bounds both. Under way this needs the radiation
// terms relative to the orbital motion (hull_forces.hpp): on the absolute velocity the Munk
// moment held the pitch to 0.63 of the slope at 40 s.
TEST(Waves, HeaveAndPitchFollowALongSwell) {
  for (double speed : {0.0, 6.0})
    for (double period : {40.0, 60.0}) {
      const double height = 2.0;
      SimOptions o = head_sea(height, period, true);
      o.run.initial_speed = speed;
      o.autopilot.speed = {{0.0, speed}};
      World w(o);
      const double k = std::pow(2.0 * kPi / period, 2) / o.vessel.env.gravity;
      double z_lo = 1e9, z_hi = -1e9, th_lo = 1e9, th_hi = -1e9;
      const int steps = static_cast<int>(300.0 / w.dt());
      for (int n = 0; n < steps; ++n) {
        w.step();
        if (n * w.dt() < 100.0) continue;  // the start-up transient
        z_lo = std::min(z_lo, w.hull().p_n.z());
        z_hi = std::max(z_hi, w.hull().p_n.z());
        th_lo = std::min(th_lo, w.hull().euler.y());
        th_hi = std::max(th_hi, w.hull().euler.y());
      }
      const double a = 0.5 * height;
      EXPECT_NEAR(0.5 * (z_hi - z_lo) / a, 1.0, 0.08) << speed << " m/s, " << period << " s";
      EXPECT_NEAR(0.5 * (th_hi - th_lo) / (k * a), 1.0, 0.08)
          << speed << " m/s, " << period << " s";
    }
}

// The mean added resistance (STAwave-1, ITTC 7.5-04-01-01.1): ρ g H_s² B √(B/L_BWL) / 16 within
// ±45° of the bow, nothing outside; L_BWL from the mesh's waterline, a bow's length.
TEST(Waves, MeanAddedResistanceInHeadSeasOnly) {
  const SimOptions o = head_sea(2.0, 9.0);
  const HullForces hf(o);
  const double L_bwl = hf.model().bow_length_95;
  EXPECT_GT(L_bwl, 5.0);
  EXPECT_LT(L_bwl, 0.5 * hf.model().vessel.ship.length_waterline);
  const double B = hf.model().vessel.ship.beam;
  const double r_aw = 1025.0 * 9.81 * 4.0 * B * std::sqrt(B / L_bwl) / 16.0;
  HullState s = World(o).hull();
  for (double heading_deg : {0.0, 30.0, -44.0, 46.0, 90.0, 180.0, 330.0}) {
    s.euler.z() = heading_deg * kDegToRad;
    SeawayParams p = o.waves.sea;
    const Seaway sea(p, 1, 9.81);
    const double expected = std::abs(std::remainder(heading_deg, 360.0)) <= 45.0 ? r_aw : 0.0;
    EXPECT_NEAR(hf.mean_added_resistance(s, sea.params()), expected, 1e-9 * r_aw) << heading_deg;
  }
}

}  // namespace
}  // namespace iceload::sim
