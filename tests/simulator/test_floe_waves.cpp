// Floes in waves: a small floe rides a long regular swell (heave, tilt, Stokes drift), the
// swell decays into the ice at the documented rate, and the wave sums' own sine, cosine and
// exponential match libm's.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "iceload/simulator/run.hpp"
#include "iceload/simulator/seaway.hpp"
#include "sim_support.hpp"

namespace iceload::sim {
namespace {

TEST(FloeWaves, WaveSumsTrigAndExpMatchLibm) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double err_trig = 0.0, err_exp = 0.0;
  for (int i = 0; i < 200000; ++i) {
    // Phases up to 10⁵ rad (ω t over a day, k x over tens of km) and small ones.
    const double x = (i % 2 ? 1e5 : 10.0) * u(rng);
    double s, c;
    sincos_reduced(x, s, c);
    err_trig = std::max({err_trig, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
    const double y = -40.0 * std::abs(u(rng));
    err_exp = std::max(err_exp, std::abs(exp_nonpositive(y) / std::exp(y) - 1.0));
  }
  // The reduction's and the half-angle doubling's round-off: a few ulp of 1 (measured 1.0e-15).
  EXPECT_LT(err_trig, 2e-15);
  // Six squarings double the Taylor sum's relative round-off six times (measured 2.3e-14).
  EXPECT_LT(err_exp, 5e-14);
  EXPECT_EQ(exp_nonpositive(-1e6), exp_nonpositive(-40.0));  // clamped, never garbage
}

TEST(FloeWaves, SwellDecaysIntoTheIceAtMeylansRate) {
  const Seaway sea = Seaway::regular(1.0, 10.0, kPi, 9.81);  // from the south, travelling north
  const IceAttenuation att;
  const double alpha = 2.12e-3 / 100.0 + 4.59e-2 / 1e4;  // α(10 s) = a T⁻² + b T⁻⁴, 1/m
  for (double d : {0.0, 1000.0, 10000.0}) {
    const Seaway in_ice = sea.attenuated(Vec2(d, 0.0), 0.0, att);
    EXPECT_NEAR(in_ice.components()[0].amplitude, std::exp(-0.5 * alpha * d), 1e-12) << d;
    // H_s follows the amplitude (energy e^{−α d}: H_s e^{−α d/2}).
    EXPECT_NEAR(in_ice.params().hs, sea.params().hs * std::exp(-0.5 * alpha * d), 1e-12);
  }
  // South of the edge: the open sea, unchanged.
  EXPECT_EQ(sea.attenuated(Vec2(-50.0, 0.0), 0.0, att).components()[0].amplitude, 1.0);
  // Shorter waves die faster (α grows as T⁻⁴).
  const Seaway short_sea = Seaway::regular(1.0, 4.0, kPi, 9.81);
  EXPECT_LT(short_sea.attenuated(Vec2(1000.0, 0.0), 0.0, att).components()[0].amplitude,
            sea.attenuated(Vec2(1000.0, 0.0), 0.0, att).components()[0].amplitude);
}

// A regular 1 m swell of 10 s (λ = 156 m) from the north over an 8 m × 0.8 m floe, the hull at
// rest 95 m away: how the floe moves over four periods after three to settle.
struct FloeInSwell {
  double heave = 0.0;  // amplitude of the centre's heave, m
  double tilt = 0.0;   // largest tilt, rad
  double drift = 0.0;  // mean velocity along the waves' travel (south), m/s
  double water = 0.0;  // mean of the water's velocity at the floe along it: the Lagrangian mean
};
FloeInSwell floe_in_swell(double damping_ratio) {
  SimOptions o = test::calm_options(0.0);
  o.waves.enabled = true;
  o.waves.sea.regular = true;
  o.waves.sea.hs = 2.0;  // regular: height H = hs
  o.waves.sea.tp = 10.0;
  o.waves.sea.direction = 0.0;
  o.ice.damping_ratio = damping_ratio;
  World w(o);
  // Released riding the wave, as the field spawns floes in waves (at rest, it would keep the
  // water's orbital velocity at release as a drift for minutes).
  const WaterAt w0 = w.seaway()->water_at(Vec3(150.0, 0.0, 0.0), 0.0);
  w.add_floe(test::square_floe(8.0, 0.8, Vec2(150.0, 0.0)), w0.velocity_n, -w0.eta);
  const double T = 10.0, t_settle = 3.0 * T, t_end = t_settle + 4.0 * T;
  double z_min = 1e9, z_max = -1e9, water = 0.0;
  FloeInSwell out;
  Vec3 c_start = Vec3::Zero();
  long n = 0;
  while (w.time() < t_end - 1e-9) {
    w.step();
    if (w.floe_positions().size() != 1) return out;  // the test fails on the zeros
    if (w.time() < t_settle) continue;
    const Vec3 c = w.floe_positions()[0];
    if (c_start.isZero()) c_start = c;
    z_min = std::min(z_min, c.z());
    z_max = std::max(z_max, c.z());
    water -= w.seaway()->water_at(c, w.time()).velocity_n.x();
    ++n;
    w.for_each_floe([&](const World::FloeView& f) {
      const Vec3 normal = f.q_nf * Vec3::UnitZ();
      out.tilt = std::max(out.tilt, std::acos(std::min(1.0, std::abs(normal.z()))));
    });
  }
  out.heave = 0.5 * (z_max - z_min);
  out.drift = -(w.floe_positions()[0] - c_start).x() / (t_end - t_settle);
  out.water = water / static_cast<double>(n);
  return out;
}

TEST(FloeWaves, SmallFloeRidesALongSwell) {
  const double a = 1.0, T = 10.0, omega = 2.0 * kPi / T, k = omega * omega / 9.81;
  const double stokes = omega * k * a * a;  // 2.5 cm/s, the Stokes drift at the surface
  const FloeInSwell f = floe_in_swell(IceFieldParams{}.damping_ratio);
  // Heave: quasi-static (the floe's heave period 2π √(h ρ_i/ρ_w / g) = 1.7 s ≪ 10 s): the
  // amplitude within (1.7/10)² ≈ 3 % of a, plus 2 % for the 100 Hz sampling of the extremes.
  EXPECT_NEAR(f.heave, a, 0.05 * a);
  // Tilt: the surface's maximum slope k a = 0.040 rad, within 10 % (the tilt's own period is
  // shorter still; its damping lags it a little).
  EXPECT_NEAR(f.tilt, k * a, 0.1 * k * a);
  // The floe follows the water (ρ V ∂u/∂t is its own mass times the water's acceleration): the
  // water's mean velocity along its path is the Lagrangian mean, Stokes's ω k a² e^{−2kζ}; within
  // 15 % for the centroid's depth (e^{−2kζ} ≈ 0.97) and the finite record.
  EXPECT_NEAR(f.water, stokes, 0.15 * stokes);
  // The heave damping (0.3 of critical, the floe's wave radiation) lags the buoyancy behind the
  // surface, and buoyancy × slope then has a mean along the waves: a drift force, as radiation
  // gives a real floe. The floe drifts faster than the water: measured 2.5 × Stokes. Along the
  // waves, and faster than Stokes.
  EXPECT_GT(f.drift, stokes);
  // With little damping (0.05) the lag and its drift force vanish and the floe drifts with the
  // water at the Stokes rate, within 15 % as above.
  const FloeInSwell light = floe_in_swell(0.05);
  EXPECT_NEAR(light.drift, stokes, 0.15 * stokes);
  EXPECT_NEAR(light.heave, a, 0.05 * a);
}

TEST(FloeWaves, NewtonsLawHoldsAmongFloesInASwell) {
  // Broken ice in a 1.5 m, 10 s swell from ahead, the ship at 6 m/s 1 km inside the ice edge:
  // the floes ride the swell into the bow; the hull's momentum still changes by exactly the
  // impulse of its loads, the ice's among them.
  SimOptions o = test::small_ice_options();
  o.run.initial_speed = 6.0;
  o.autopilot.speed = {{0.0, 6.0}};
  o.ice.edge_north = -1000.0;
  o.waves.enabled = true;
  o.waves.sea.hs = 1.5;
  o.waves.sea.tp = 10.0;
  o.waves.sea.direction = 0.0;
  World w(o);
  const MassProperties& mp = w.mass();
  const Vec3 p0 = mp.mass * w.hull().v_n;
  Vec3 impulse = Vec3::Zero();
  double scale = 0.0, ice_impulse = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Mat3 R = w.hull().R_nb;
    w.step();
    const LoadSet& L = w.loads();
    impulse += w.dt() * R * L.total().head<3>();
    for (const Vec6* c : {&L.ice, &L.hydro, &L.restoring, &L.prop, &L.wind, &L.added_mass, &L.wave})
      scale += w.dt() * c->head<3>().norm();
    ice_impulse += w.dt() * L.ice.head<3>().norm();
  }
  ASSERT_GT(ice_impulse, 1e5);  // the floes did strike (N s over 20 s)
  // Every floe is awake in the swell.
  EXPECT_EQ(w.field_stats().awake_floes, w.field_stats().active_floes);
  // To 1e-6 of the loads' impulse, as in calm water (the integrator's round-off).
  EXPECT_LT((mp.mass * w.hull().v_n - p0 - impulse).norm(), 1e-6 * scale);
}

TEST(FloeWaves, SameScenarioSameFilesInTheIceInASwell) {
  // Determinism with floes in the swell: every file of the run directory byte for byte.
  SimOptions o = test::small_ice_options();
  o.run.initial_speed = 6.0;
  o.autopilot.speed = {{0.0, 6.0}};
  o.run.duration = 6.0;
  o.ice.edge_north = -1000.0;
  o.waves.enabled = true;
  o.waves.sea.hs = 1.5;
  o.waves.sea.tp = 10.0;
  const auto a = test::temp_dir("a"), b = test::temp_dir("b");
  run_simulation(o, a);
  run_simulation(o, b);
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const auto other = b / std::filesystem::relative(e.path(), a);
    EXPECT_EQ(test::slurp(e.path()), test::slurp(other)) << e.path();
    ++files;
  }
  EXPECT_GT(files, 5);
  EXPECT_TRUE(std::filesystem::exists(a / "scene/water.csv"));
  for (const auto& d : {a, b})
    std::filesystem::remove_all(d);
}

}  // namespace
}  // namespace iceload::sim
