// The seaway (seaway.hpp): the JONSWAP spectrum and DNV's γ rule, a realisation's surface
// against its spectrum, determinism, and the Froude–Krylov force on a rectangular barge from the
// hull's pressure integration against the closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "iceload/estimator/error.hpp"
#include "iceload/simulator/hull.hpp"
#include "iceload/simulator/seaway.hpp"

namespace iceload::sim {
namespace {

constexpr double kG = 9.81, kRho = 1025.0;

TEST(Seaway, DnvPeakEnhancementRule) {
  // DNV-RP-C205 (3.5.5.5), by T_p / √H_s.
  EXPECT_DOUBLE_EQ(jonswap_gamma_dnv(4.0, 7.0), 5.0);  // 3.5
  EXPECT_NEAR(jonswap_gamma_dnv(4.0, 9.0), std::exp(5.75 - 1.15 * 4.5), 1e-12);
  EXPECT_DOUBLE_EQ(jonswap_gamma_dnv(1.0, 7.0), 1.0);  // 7
}

TEST(Seaway, SpectrumHoldsItsSignificantHeight) {
  // m₀ = ∫ S dω = H_s²/16; (1 − 0.287 ln γ) is DNV's approximate normalisation ("within a few
  // per cent" for 1 ≤ γ ≤ 7): 2 % here.
  for (double gamma : {1.0, 2.0, 3.3, 5.0}) {
    const double hs = 2.0, tp = 9.0;
    double m0 = 0.0;
    const double dw = 1e-4;
    for (double w = dw / 2; w < 10.0; w += dw)
      m0 += jonswap_density(w, hs, tp, gamma) * dw;
    EXPECT_NEAR(m0, hs * hs / 16.0, 0.02 * hs * hs / 16.0) << gamma;
  }
  // The peak at ω_p.
  const double wp = 2.0 * kPi / 9.0;
  EXPECT_GT(jonswap_density(wp, 2.0, 9.0, 3.3), jonswap_density(0.95 * wp, 2.0, 9.0, 3.3));
  EXPECT_GT(jonswap_density(wp, 2.0, 9.0, 3.3), jonswap_density(1.05 * wp, 2.0, 9.0, 3.3));
}

// The surface at a fixed point over 30 minutes against the spectrum: the variance within 5 % of
// H_s²/16 and the periodogram's peak within one frequency bin of T_p.
TEST(Seaway, RealisedSurfaceFollowsTheSpectrum) {
  for (uint64_t seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 42u})
    for (double spreading : {0.0, 10.0}) {
      SeawayParams p;
      p.hs = 2.0;
      p.tp = 9.0;
      p.gamma = 3.3;       // JONSWAP's mean: a peak to find (DNV's rule gives 1 here, a flat top)
      p.components = 200;  // two or three per 9-bin window of the periodogram
      p.spreading = spreading;
      const Seaway sea(p, seed, kG);
      EXPECT_NEAR(sea.m0(), p.hs * p.hs / 16.0, 0.03 * p.hs * p.hs / 16.0);
      const double dt = 0.5, T = 1800.0;
      const int n = static_cast<int>(T / dt);
      std::vector<double> eta(static_cast<size_t>(n));
      double var = 0.0;
      for (int i = 0; i < n; ++i) {
        eta[static_cast<size_t>(i)] = sea.elevation(Vec2(120.0, -40.0), i * dt);
        var += eta[static_cast<size_t>(i)] * eta[static_cast<size_t>(i)] / n;
      }
      EXPECT_NEAR(var, p.hs * p.hs / 16.0, 0.05 * p.hs * p.hs / 16.0) << seed << " " << spreading;
      // Periodogram in bins of 1/T, smoothed over ±4 bins (a 9-bin Daniell window).
      const int bins = 200;  // up to 0.11 Hz: past the peak (0.111 Hz)
      std::vector<double> power(static_cast<size_t>(bins + 1), 0.0);
      for (int b = 1; b <= bins; ++b) {
        std::complex<double> s = 0.0;
        for (int i = 0; i < n; ++i)
          s += eta[static_cast<size_t>(i)] * std::polar(1.0, -2.0 * kPi * b * i / n);
        power[static_cast<size_t>(b)] = std::norm(s);
      }
      int peak = 0;
      double best = -1.0;
      for (int b = 5; b + 4 <= bins; ++b) {
        double v = 0.0;
        for (int j = -4; j <= 4; ++j)
          v += power[static_cast<size_t>(b + j)];
        if (v > best) best = v, peak = b;
      }
      const double f_peak = peak / T, bin = 9.0 / T;  // the smoothed estimate's bin
      EXPECT_NEAR(f_peak, 1.0 / p.tp, bin)
          << seed << " " << spreading << ": peak at " << 1.0 / f_peak << " s";
    }
}

TEST(Seaway, SameSeedSameSea) {
  SeawayParams p;
  const Seaway a(p, 7, kG), b(p, 7, kG), c(p, 8, kG);
  EXPECT_EQ(a.elevation(Vec2(10, 20), 33.3), b.elevation(Vec2(10, 20), 33.3));
  EXPECT_NE(a.elevation(Vec2(10, 20), 33.3), c.elevation(Vec2(10, 20), 33.3));
  p.hs = -1.0;
  EXPECT_THROW(Seaway(p, 1, kG), InputError);
}

// A rectangular box [−L/2, L/2] × [−B/2, B/2] × [−F, T] (z down), every face a fine grid of
// triangles, counter-clockwise seen from outside.
HullMesh box(double L, double B, double F, double T, double cell) {
  HullMesh m;
  auto face = [&](const Vec3& o, const Vec3& u, const Vec3& v) {
    const int nu = std::max(1, static_cast<int>(std::ceil(u.norm() / cell)));
    const int nv = std::max(1, static_cast<int>(std::ceil(v.norm() / cell)));
    const int base = static_cast<int>(m.vertices.size());
    for (int i = 0; i <= nu; ++i)
      for (int j = 0; j <= nv; ++j)
        m.vertices.push_back(o + u * (double(i) / nu) + v * (double(j) / nv));
    auto id = [&](int i, int j) { return base + i * (nv + 1) + j; };
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
  };
  const double x0 = -L / 2, x1 = L / 2, y0 = -B / 2, y1 = B / 2, z0 = -F, z1 = T;
  const Vec3 ex(L, 0, 0), ey(0, B, 0), ez(0, 0, F + T);
  face({x0, y0, z1}, ex, ey);  // bottom, +z
  face({x0, y0, z0}, ey, ex);  // deck, −z
  face({x1, y0, z0}, ey, ez);  // bow, +x
  face({x0, y0, z0}, ez, ey);  // stern, −x
  face({x0, y1, z0}, ez, ex);  // starboard, +y
  face({x0, y0, z0}, ex, ez);  // port, −y
  return m;
}

// Froude–Krylov force on a barge in regular head waves (travelling +x) from the pressure
// integration of the hull (the total head minus the still-water one), against the closed form
// of the linear dynamic pressure over the mean wetted surface:
//   heave  F_z = −ρ g a B e^{−kT} (2/k) sin(kL/2) cos ωt,
//   surge  F_x = −2 ρ g a B (1 − e^{−kT})/k · sin(kL/2) sin ωt.
// Within 5 % of the amplitudes for λ ≥ 5 L; a = 5 cm keeps the O(a²) terms (the surface between
// mean and crest) below 1 % of them.
TEST(Seaway, FroudeKrylovOnABargeMatchesTheClosedForm) {
  const double L = 20.0, B = 10.0, T = 5.0, F = 3.0, a = 0.05;
  const HullMesh mesh = box(L, B, F, T, 0.5);
  std::vector<double> depth(mesh.vertices.size()), head(mesh.vertices.size());
  for (size_t i = 0; i < depth.size(); ++i)
    depth[i] = mesh.vertices[i].z();
  const Vec6 still = pressure_load_heads(mesh, depth, kRho, kG);
  EXPECT_NEAR(-still(2), kRho * kG * L * B * T, 1e-9 * kRho * kG * L * B * T);  // buoyancy
  for (double ratio : {5.0, 8.0, 12.0}) {
    const double lambda = ratio * L, k = 2.0 * kPi / lambda;
    const double period = 2.0 * kPi / std::sqrt(kG * k);
    // From the south (direction π): travelling north, +x of the barge at heading 0.
    const Seaway sea = Seaway::regular(a, period, kPi, kG);
    double amp_z = 0.0, amp_x = 0.0;
    const int steps = 64;
    for (int s = 0; s < steps; ++s) {
      const double t = period * s / steps;
      for (size_t i = 0; i < head.size(); ++i)
        head[i] = depth[i] + sea.dynamic_head(mesh.vertices[i], t);
      const Vec6 fk = pressure_load_heads(mesh, head, kRho, kG) - still;
      amp_z = std::max(amp_z, std::abs(fk(2)));
      amp_x = std::max(amp_x, std::abs(fk(0)));
    }
    const double z_closed = kRho * kG * a * B * std::exp(-k * T) * (2.0 / k) * std::sin(k * L / 2);
    const double x_closed =
        2.0 * kRho * kG * a * B * (1.0 - std::exp(-k * T)) / k * std::sin(k * L / 2);
    EXPECT_NEAR(amp_z / z_closed, 1.0, 0.05) << "λ/L = " << ratio;
    EXPECT_NEAR(amp_x / x_closed, 1.0, 0.05) << "λ/L = " << ratio;
  }
}

}  // namespace
}  // namespace iceload::sim
