// Ka 4-70 in nozzle 19A (Oosterveld 1970) and its off-design extension.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "iceload/simulator/ducted_propeller.hpp"

namespace iceload::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// Bollard values K_T(0, P/D) = A00 + A20 (P/D)² + A30 (P/D)³ etc. are hand sums of the published
// table (Oosterveld 1970 via Carlton); 0.526 and 0.044 at P/D = 1 are the check values another
// public transcription of the table tests against. Not read off the open-water diagram (not
// available here). Tolerance 5e-4: the three-digit check values.
TEST(DuctedSeries, BollardValuesMatchThePublishedTable) {
  EXPECT_NEAR(kt_total(0.0, 1.0), 0.030550 + 0.667657 - 0.172529, 1e-12);
  EXPECT_NEAR(kt_total(0.0, 1.0), 0.526, 5e-4);
  EXPECT_NEAR(kq(0.0, 1.0), 0.044, 5e-4);
  EXPECT_NEAR(kt_nozzle(0.0, 1.0), 0.076594 - 0.271337 + 0.666028 - 0.202467 + 0.0, 1e-12);
}

// Inside the range K_T(0) > 0, K_T and K_Q fall monotonically with J, the nozzle carries a large
// share of the bollard thrust (accelerating nozzle: ≈ 40-55 %), and the zero-thrust J rises with
// pitch (J₀ ≈ P/D × 0.7-0.85 for this series).
TEST(DuctedSeries, ShapeOverTheRange) {
  for (double pd = 0.6; pd <= 1.4 + 1e-9; pd += 0.1) {
    const double j0 = zero_thrust_advance_ratio(pd);
    EXPECT_GT(kt_total(0.0, pd), 0.0);
    EXPECT_NEAR(kt_total(j0, pd), 0.0, 1e-12);
    EXPECT_GT(j0, 0.7 * pd);
    EXPECT_LT(j0, 0.9 * pd);
    const double share = kt_nozzle(0.0, pd) / kt_total(0.0, pd);
    EXPECT_GT(share, 0.40) << pd;
    EXPECT_LT(share, 0.55) << pd;
    for (int i = 1; i <= 100; ++i) {
      const double ja = j0 * (i - 1) / 100.0, jb = j0 * i / 100.0;
      EXPECT_LT(kt_total(jb, pd), kt_total(ja, pd)) << pd << " " << jb;
      EXPECT_LT(kq(jb, pd), kq(ja, pd)) << pd << " " << jb;
      EXPECT_GT(kq(jb, pd), 0.0);
    }
  }
}

// η₀ peaks between 0.35 and 0.65 (ducted series diagrams: ≈ 0.4 at P/D 0.6, ≈ 0.6 at 1.2-1.4),
// rising with pitch up to P/D ≈ 1.2.
TEST(DuctedSeries, EfficiencyIsPlausible) {
  double previous = 0.0;
  for (double pd : {0.6, 0.8, 1.0, 1.2}) {
    const double j0 = zero_thrust_advance_ratio(pd);
    double best = 0.0;
    for (int i = 1; i < 400; ++i)
      best = std::max(best, open_water_efficiency(j0 * i / 400.0, pd));
    std::printf("P/D %.1f: J0 %.3f, eta0 max %.3f\n", pd, j0, best);
    EXPECT_GT(best, 0.35);
    EXPECT_LT(best, 0.65);
    EXPECT_GT(best, previous);
    previous = best;
  }
}

// T = ρ n² D⁴ K_T, Q = ρ n² D⁵ K_Q, P = 2π n Q, analytic.
TEST(DuctedPropeller, ForcesFromCoefficients) {
  const DuctedPropellerParams p{};
  const double rho = 1025.0, n = 2.5, ua = 5.4, pd = 1.0;
  const PropellerForces f = thrust_torque(p, rho, 60.0 * n, pd, ua);
  const double j = ua / (n * p.diameter);
  EXPECT_NEAR(f.advance_ratio, j, 1e-12);
  EXPECT_NEAR(f.thrust_n, rho * n * n * std::pow(p.diameter, 4) * kt_total(j, pd), 1e-6);
  EXPECT_NEAR(f.torque_nm, rho * n * n * std::pow(p.diameter, 5) * kq(j, pd), 1e-6);
  EXPECT_NEAR(f.shaft_power_w, 2 * kPi * n * f.torque_nm, 1e-6);
}

// Oden's default point: D 4.8 m, 150 rpm, u_a 5.4 m/s (J = 0.45) at P/D 1.0: 9.45 MW a shaft,
// 18.9 MW on two, against ≈ 18 MW installed (four 4.5 MW diesels): within ±20 % of installed, the
// spread of an unknown service pitch.
TEST(DuctedPropeller, OdenDefaultPointPower) {
  const PropellerForces f = thrust_torque({}, 1025.0, 150.0, 1.0, 5.4);
  std::printf("Oden point: T %.0f kN, Q %.0f kN m, P %.2f MW/shaft, %.2f MW on two\n",
              f.thrust_n / 1e3, f.torque_nm / 1e3, f.shaft_power_w / 1e6,
              2 * f.shaft_power_w / 1e6);
  EXPECT_GT(2 * f.shaft_power_w, 0.8 * 18e6);
  EXPECT_LT(2 * f.shaft_power_w, 1.2 * 18e6);
  EXPECT_GT(f.thrust_n, 0.0);
}

// Off-design: continuous through n = 0, through J₀ and into astern; reversed rpm and reversed
// pitch push astern, and a crash stop (ahead speed, astern push) gets the bollard values.
TEST(DuctedPropeller, OffDesignExtension) {
  const DuctedPropellerParams p{};
  const double rho = 1025.0, ua = 5.4;
  // reversed pitch and reversed rpm both push astern with the same magnitude
  const PropellerForces cpp = thrust_torque(p, rho, 150.0, -1.0, ua);
  const PropellerForces rev = thrust_torque(p, rho, -150.0, 1.0, ua);
  EXPECT_LT(cpp.thrust_n, 0.0);
  EXPECT_NEAR(cpp.thrust_n, rev.thrust_n, 1e-6);
  const double bollard = rho * 2.5 * 2.5 * std::pow(p.diameter, 4) * kt_total(0.0, 1.0);
  EXPECT_NEAR(cpp.thrust_n, -bollard, 1e-6);
  EXPECT_GT(cpp.shaft_power_w, 0.0);
  EXPECT_GT(rev.shaft_power_w, 0.0);
  // continuity at J₀ and beyond it braking thrust
  const double j0 = zero_thrust_advance_ratio(1.0);
  const auto at = [&](double j) { return ducted_coefficients(p.curves, j, 1.0); };
  EXPECT_NEAR(at(j0 + 1e-9).kt, at(j0 - 1e-9).kt, 1e-7);
  EXPECT_NEAR(at(j0 + 1e-9).kq, at(j0 - 1e-9).kq, 1e-7);
  EXPECT_LT(at(j0 + 0.3).kt, 0.0);
  EXPECT_NEAR(at(-0.5).kt, kt_total(0.0, 1.0), 1e-12);
  // thrust → 0 as the shaft stops, from either side, at ahead speed
  for (double rpm : {1e-6, -1e-6}) {
    EXPECT_LT(std::abs(thrust_torque(p, rho, rpm, 1.0, ua).thrust_n), 0.1) << rpm;
  }
  EXPECT_EQ(thrust_torque(p, rho, 0.0, 1.0, ua).thrust_n, 0.0);
  // below the series' pitch: continuous at |P/D| = 0.6, zero at zero pitch, and the series'
  // similarity K(J, p) = s^a K(J/s, 0.6) (analytic at s = 1/2)
  EXPECT_NEAR(ducted_coefficients(p.curves, 0.2, 0.6 - 1e-9).kt, kt_total(0.2, 0.6), 1e-8);
  EXPECT_NEAR(ducted_coefficients(p.curves, 0.2, 0.6 - 1e-9).kq, kq(0.2, 0.6), 1e-8);
  const double a_t = low_pitch_exponent_kt(p.curves), a_q = low_pitch_exponent_kq(p.curves);
  EXPECT_NEAR(a_t, 1.60, 0.01);  // K_T(0): 0.234 at 0.6, 0.370 at 0.8
  EXPECT_NEAR(a_q, 1.89, 0.01);  // K_Q(0): 0.01575, 0.02710 (the polynomials unrounded)
  EXPECT_NEAR(ducted_coefficients(p.curves, 0.2, 0.3).kt, std::pow(0.5, a_t) * kt_total(0.4, 0.6),
              1e-12);
  EXPECT_NEAR(ducted_coefficients(p.curves, 0.2, 0.3).kq, std::pow(0.5, a_q) * kq(0.4, 0.6), 1e-12);
  // J₀ scales with the pitch: at P/D 0.3 the thrust vanishes at half the J₀ of 0.6.
  const double j0_half = 0.5 * zero_thrust_advance_ratio(0.6);
  EXPECT_NEAR(ducted_coefficients(p.curves, j0_half, 0.3).kt, 0.0, 1e-9);
  EXPECT_LT(ducted_coefficients(p.curves, j0_half + 0.05, 0.3).kt, 0.0);  // braking beyond it
  EXPECT_EQ(thrust_torque(p, rho, 150.0, 0.0, ua).thrust_n, 0.0);
  // A nearly feathered propeller at speed brakes a little: ∝ s^(a − 1), 10⁻³ of P/D 0.6's thrust.
  const double feathered = thrust_torque(p, rho, 150.0, 1e-6, ua).thrust_n;
  EXPECT_LT(feathered, 0.0);
  EXPECT_LT(std::abs(feathered), 1e-3 * thrust_torque(p, rho, 150.0, 0.6, 0.0).thrust_n);
}

}  // namespace
}  // namespace iceload::sim
