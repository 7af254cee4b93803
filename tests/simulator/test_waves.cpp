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
// Response over excitation (the hull's mechanical admittance in one DoF) in regular waves at
// rest, over periods about a natural period: the amplitude of the motion over the amplitude of
// everything the waves add to the loads in that DoF (the Froude–Krylov load, and the radiation
// terms' change on the relative motion: M_A a_w and the damping of the orbital velocity), over
// 40 s after 60 s of start-up. dof: 0 heave, 1 roll, 2 pitch.
double admittance(double period, double direction, int dof) {
  SimOptions o = test::calm_options(0.0);
  o.run.initial_heading = 0.0;
  o.autopilot.heading = {{0.0, 0.0}};
  o.waves.enabled = true;
  o.waves.sea.regular = true;
  o.waves.sea.hs = 0.5;  // small: the linear response
  o.waves.sea.tp = period;
  o.waves.sea.direction = direction;
  World w(o);
  const HullForces hf(o);
  const int load = dof == 0 ? 2 : dof + 2;  // Z, K, M
  double x_lo = 1e9, x_hi = -1e9, f_lo = 1e9, f_hi = -1e9;
  while (w.time() < 100.0 - 1e-9) {
    const HullState s = w.hull();
    const SeaSnapshot sea(*w.seaway(), w.time(), s.p_n.head<2>());
    const HullForces::WaveKinematics kin = hf.wave_kinematics(s, sea);
    const Vec6 radiation = hf.hydro(s, Vec3::Zero(), &kin) - hf.hydro(s, Vec3::Zero());
    w.step();
    if (w.time() < 60.0) continue;
    const double x = dof == 0 ? w.hull().p_n.z() : w.hull().euler[dof - 1];
    const double f = w.loads().wave(load) + radiation(load);
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
    f_lo = std::min(f_lo, f);
    f_hi = std::max(f_hi, f);
  }
  return (x_hi - x_lo) / (f_hi - f_lo);
}

// The period of the largest of three equally spaced samples' parabola (the middle one largest).
double parabola_peak(double t0, double dt, double y0, double y1, double y2) {
  return t0 + dt + 0.5 * dt * (y0 - y2) / (y0 - 2.0 * y1 + y2);
}

TEST(Waves, ResponsesPeakAtTheNaturalPeriods) {
  // The natural periods T = 2π √((M + A)/C) of the hydrostatics test (test_hull.cpp,
  // NaturalPeriodsMatchAnalytic): heave 6.80 s, roll 9.77 s, pitch 7.81 s for Oden.
  const test::NaturalPeriods T = test::natural_periods(SimOptions{}.vessel, HullParams{});
  const double T_heave = T.heave, T_roll = T.roll, T_pitch = T.pitch;
  // Heave and pitch in head seas, roll in beam seas: the admittance at the nearest half second
  // to the peak and half a second either side; the middle must be the largest. The peak of
  // 1/|C − ω²(M + A) + iωB| is at ω_n √(1 − 2ζ²), ζ the hull's damping ratio in that DoF (heave
  // and pitch 0.2: 4 % longer than T_n; roll 0.05). The parabola's peak within 3 % of it (the
  // parabola through 0.5 s samples of a resonance this wide, and the quadratic heave drag:
  // measured 1.0 % heave, 0.9 % roll, 0.1 % pitch).
  // (The motion itself peaks there in heave and roll; in pitch it does not: at T_pitch the
  // wave, λ = 95 m, is as long as the hull, whose moment it then nearly cancels: the pitch RAO
  // rises on to 1.19 at 11 s.)
  const HullParams damping;
  const auto damped = [](double T_n, double zeta) {
    return T_n / std::sqrt(1.0 - 2 * zeta * zeta);
  };
  const struct {
    int dof;
    double direction, T_n, T_peak;
  } cases[] = {{0, 0.0, T_heave, damped(T_heave, damping.heave_damping_ratio)},
               {1, 0.5 * kPi, T_roll, damped(T_roll, damping.roll_damping_ratio)},
               {2, 0.0, T_pitch, damped(T_pitch, damping.pitch_damping_ratio)}};
  for (const auto& c : cases) {
    const double mid = 0.5 * std::round(2.0 * c.T_peak), dt = 0.5;
    const double y0 = admittance(mid - dt, c.direction, c.dof);
    const double y1 = admittance(mid, c.direction, c.dof);
    const double y2 = admittance(mid + dt, c.direction, c.dof);
    EXPECT_GT(y1, y0) << "dof " << c.dof;
    EXPECT_GT(y1, y2) << "dof " << c.dof;
    const double peak = parabola_peak(mid - dt, dt, y0, y1, y2);
    EXPECT_NEAR(peak, c.T_peak, 0.03 * c.T_peak) << "dof " << c.dof << ", T_n " << c.T_n;
    RecordProperty("peak_dof" + std::to_string(c.dof), std::to_string(peak));
  }
}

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
