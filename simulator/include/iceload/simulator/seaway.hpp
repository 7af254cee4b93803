// A seaway: the JONSWAP spectrum realised as a sum of deep-water wave components (the first part
// of the waves of `../shared/spec/truth-physics.md` §5; not yet wired into the World).
//
// Spectrum (DNV-RP-C205 §3.5.5):
//   S(ω) = (1 − 0.287 ln γ) (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−1.25 (ω_p/ω)⁴) γ^exp(−(ω − ω_p)² / (2 σ²
//   ω_p²)), σ = 0.07 for ω ≤ ω_p, 0.09 above; γ by DNV's rule unless given (jonswap_gamma_dnv).
// Realisation: N components, one per equal band of [ω_lo, ω_hi], each at a frequency drawn
// uniformly in the middle half of its band (so the record does not repeat after 2π/Δω, yet no
// two components come closer than Δω/2 and beat over a record's length), amplitude
// a = √(2 S(ω) Δω), phase uniform; short-crested with cos-2s spreading, each component travelling
// in one direction drawn from D(θ) ∝ cos^{2s}((θ − θ₀)/2) (one direction per frequency: no phase
// locking between directions). Every draw from the seaway's own seed, once, at construction.
// Deep water (Faltinsen 1990, Sea Loads on Ships and Offshore Structures, ch. 2):
//   η(x, t) = Σ a cos(ω t − k·x + ε),  k = ω²/g along the component's direction,
//   the dynamic pressure head p_d / (ρ g) = Σ a e^{−k ζ} cos(ω t − k·x + ε), ζ the depth below
//   the mean surface (above it, ζ < 0, the head is held at its surface value: the total head
//   ζ + p_d/(ρ g) then vanishes at the wave surface to first order).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "iceload/estimator/geometry.hpp"

namespace iceload::sim {

struct SeawayParams {
  double hs = 2.0;               // significant wave height H_s = 4 √m₀, m
  double tp = 9.0;               // peak period, s
  double gamma = 0.0;            // peak enhancement; 0: DNV's rule (jonswap_gamma_dnv)
  double direction = 0.0;        // rad, where the waves come from, clockwise from north
  double spreading = 0.0;        // s of cos-2s spreading; 0: long-crested
  int components = 100;          // frequencies (the cost of the hull's wave load is in proportion)
  bool regular = false;          // one regular wave of height H = hs and period tp instead
  double omega_lo_factor = 0.5;  // ω_lo = factor · ω_p
  double omega_hi_factor = 4.0;  // ω_hi = factor · ω_p
};

// DNV-RP-C205 (3.5.5.5): γ = 5 for T_p/√H_s ≤ 3.6, exp(5.75 − 1.15 T_p/√H_s) up to 5, 1 for
// T_p/√H_s ≥ 5 (H_s in m, T_p in s).
double jonswap_gamma_dnv(double hs, double tp);
// S(ω), m² s/rad (one-sided, per rad/s).
double jonswap_density(double omega, double hs, double tp, double gamma);

struct WaveComponent {
  double amplitude = 0.0;           // m
  double omega = 0.0;               // rad/s
  double k = 0.0;                   // rad/m, ω²/g
  double phase = 0.0;               // rad
  Vec2 heading_n = Vec2(1.0, 0.0);  // unit vector (north, east) the component travels along
};

// Wave attenuation in broken ice: the wave energy's e-folding rate per metre of path in the ice,
// α(T) = a T⁻² + b T⁻⁴ (T the component's period, s), the empirical fit of Meylan, Bennetts &
// Kohout (2014, "In situ measurements and analysis of ocean waves in the Antarctic marginal ice
// zone", Geophys. Res. Lett. 41) to buoy records in the MIZ; the amplitude decays at α/2. At
// T = 10 s α = 2.6·10⁻⁵ m⁻¹, at 6 s 9.4·10⁻⁵, at 3 s 8·10⁻⁴: within the 10⁻⁵–10⁻³ of Squire's
// reviews (truth-physics.md §5).
struct IceAttenuation {
  double a = 2.12e-3;  // s² / m
  double b = 4.59e-2;  // s⁴ / m
  double alpha(double period) const {
    const double t2 = 1.0 / (period * period);
    return a * t2 + b * t2 * t2;
  }
};

// The scenario's [waves] (docs/simulator.md, "Waves"): calm water unless enabled.
struct WaveParams {
  bool enabled = false;
  SeawayParams sea;
  int seed = 0;  // the wave field's own seed; 0: stream 10 of the run's seed
  IceAttenuation attenuation;
};

// The water's motion at one point: what a floe needs.
struct WaterAt {
  double eta = 0.0;                // surface elevation above the mean surface at (north, east), m
  Vec2 slope_ne = Vec2::Zero();    // ∇η along (north, east)
  Vec3 velocity_n = Vec3::Zero();  // orbital velocity at the point's depth, NED m/s
  Vec3 acceleration_n = Vec3::Zero();  // and its local acceleration ∂u/∂t, m/s²
};

// A realised seaway: read-only after construction.
class Seaway {
 public:
  // InputError for H_s ≤ 0, T_p ≤ 0, γ outside [1, 10], spreading < 0 or fewer than 8 components.
  Seaway(const SeawayParams& params, uint64_t seed, double gravity);
  // One regular wave of amplitude a (m) and period T (s) from `direction` (phase 0): for tests
  // against closed forms.
  static Seaway regular(double amplitude, double period, double direction, double gravity);

  const SeawayParams& params() const { return p_; }
  double gamma() const { return gamma_; }  // as used (DNV's rule when the params left it 0)
  const std::vector<WaveComponent>& components() const { return c_; }
  // The realised variance Σ a²/2 (the discretised m₀), m².
  double m0() const;

  // Surface elevation η (m, up) at (north, east) and time t.
  double elevation(const Vec2& ne, double t) const;
  // Dynamic pressure head p_d / (ρ g) (m) at the NED point p_n (z down from the mean surface).
  double dynamic_head(const Vec3& p_n, double t) const;
  // The water's orbital velocity and acceleration (NED, m/s and m/s²) at p_n: u = ω a e^{−kζ}
  // cos θ along the component's heading, w_down = ω a e^{−kζ} sin θ, θ = ω t − k·x + ε (from the
  // potential whose pressure is dynamic_head's); above the mean surface e^{−kζ} is extrapolated
  // linearly, 1 − kζ (SeaSnapshot::water_at).
  void orbital(const Vec3& p_n, double t, Vec3& velocity_n, Vec3& acceleration_n) const;
  // η, ∇η at p_n's (north, east) and the orbital motion at its depth, in one pass.
  WaterAt water_at(const Vec3& p_n, double t) const;
  // (Each of these builds a SeaSnapshot at the point: to evaluate many points at one instant,
  // build one snapshot and ask it.)

  // The seaway as it is at `ne`, north of an ice edge at `edge_north` (open water south of it):
  // every component's amplitude times exp(−α(T)/2 · s), s = d / max(cos θ, 0.1) its path in the
  // ice, d = north − edge_north, θ its direction of travel from north (components along the edge
  // or out of the ice are attenuated as if at 84°). H_s scales with √m₀. Phases, frequencies and
  // directions are kept: the same sea, lower. Unchanged south of the edge.
  Seaway attenuated(const Vec2& ne, double edge_north, const IceAttenuation& att) const;

 private:
  Seaway() = default;
  SeawayParams p_;
  double gamma_ = 1.0;
  std::vector<WaveComponent> c_;
};

// The seaway at one instant, about a reference point (the ship): every component's phase
// ω t + ε − k·x_ref reduced to (−π, π] once, so that a point near the reference costs only the
// phase's spatial part −k·(x − x_ref), of a few hundred radians at most. The sines and cosines
// are the polynomial sincos below (one source for the hull's pressure and the floes' water), in
// loops over the components that the compiler vectorises. Built once per substep; read-only.
class SeaSnapshot {
 public:
  SeaSnapshot(const Seaway& sea, double t, const Vec2& ref_ne);

  const SeawayParams& params() const { return *params_; }
  double crest() const { return crest_; }  // Σ a: no wave reaches higher, m
  double elevation(const Vec2& ne) const;
  double dynamic_head(const Vec3& p_n) const;
  WaterAt water_at(const Vec3& p_n) const;

 private:
  const SeawayParams* params_;
  Vec2 ref_ne_;
  double crest_ = 0.0;
  // Per component, structure of arrays: amplitude, wavenumber, k and the heading along north and
  // east, ω, the reduced phase.
  std::vector<double> a_, k_, kn_, ke_, hn_, he_, omega_, phase_;
};

// The sines, cosines and decays of the wave sums, free of calls and branches so that the loops
// over the components vectorise (libm's are calls). Rounding to an integer by adding and
// subtracting 1.5 · 2⁵² (exact for |values| < 2⁵¹).
//
// sin x and cos x to 4·10⁻¹⁶ for |x| ≤ 10⁵ (tests/simulator/test_seaway.cpp): x reduced by 2π
// (2π split in two, Cody–Waite, so that n · hi is exact: fdlibm's π/2 split, times 4), the half
// angle h = r/2 ∈ [−π/2, π/2] by its Taylor series to h¹⁹ and h²⁰ (truncation below
// (π/2)²¹/21! = 2.6·10⁻¹⁶), then sin r = 2 sin h cos h, cos r = cos² h − sin² h.
inline void sincos_reduced(double x, double& s, double& c) {
  constexpr double inv_two_pi = 0.15915494309189533577;
  constexpr double two_pi_hi = 6.28318530693650245667;    // 4 × 1.57079632673412561417
  constexpr double two_pi_lo = 2.430840202602476899e-10;  // 4 × 6.07710050650619224932e-11
  constexpr double round = 6755399441055744.0;            // 1.5 · 2⁵²
  const double n = (x * inv_two_pi + round) - round;
  const double h = 0.5 * ((x - n * two_pi_hi) - n * two_pi_lo);
  const double h2 = h * h;
  // Horner in h²: sin h = h Σ (−1)ᵏ h²ᵏ/(2k+1)!, k ≤ 9; cos h = Σ (−1)ᵏ h²ᵏ/(2k)!, k ≤ 10.
  constexpr double sin_c[] = {-1.0 / 121645100408832000.0,
                              1.0 / 355687428096000.0,
                              -1.0 / 1307674368000.0,
                              1.0 / 6227020800.0,
                              -1.0 / 39916800.0,
                              1.0 / 362880.0,
                              -1.0 / 5040.0,
                              1.0 / 120.0,
                              -1.0 / 6.0,
                              1.0};  // k = 9 … 0
  constexpr double cos_c[] = {1.0 / 2432902008176640000.0,
                              -1.0 / 6402373705728000.0,
                              1.0 / 20922789888000.0,
                              -1.0 / 87178291200.0,
                              1.0 / 479001600.0,
                              -1.0 / 3628800.0,
                              1.0 / 40320.0,
                              -1.0 / 720.0,
                              1.0 / 24.0,
                              -1.0 / 2.0,
                              1.0};  // k = 10 … 0
  double sp = 0.0, cp = 0.0;
  for (double f : sin_c)
    sp = f + h2 * sp;
  for (double f : cos_c)
    cp = f + h2 * cp;
  const double sh = h * sp, ch = cp;
  s = 2.0 * sh * ch;
  c = ch * ch - sh * sh;
}

// e^x for −40 ≤ x ≤ 0 (below, 4·10⁻¹⁸ or less: taken as e^−40) to 3·10⁻¹⁴ relative: e^{x/64} by
// its Taylor series to the 15th power (x/64 ∈ [−0.625, 0]: truncation 0.625¹⁶/16! = 3·10⁻¹⁷),
// squared six times (the relative error doubles with each: 64 ulp at most).
inline double exp_nonpositive(double x) {
  const double y = (x > -40.0 ? x : -40.0) * (1.0 / 64.0);
  // e^y = Σ yᵏ/k!, k ≤ 15, Horner.
  double e = 1.0 / 1307674368000.0;
  e = 1.0 / 87178291200.0 + y * e;
  e = 1.0 / 6227020800.0 + y * e;
  e = 1.0 / 479001600.0 + y * e;
  e = 1.0 / 39916800.0 + y * e;
  e = 1.0 / 3628800.0 + y * e;
  e = 1.0 / 362880.0 + y * e;
  e = 1.0 / 40320.0 + y * e;
  e = 1.0 / 5040.0 + y * e;
  e = 1.0 / 720.0 + y * e;
  e = 1.0 / 120.0 + y * e;
  e = 1.0 / 24.0 + y * e;
  e = 1.0 / 6.0 + y * e;
  e = 0.5 + y * e;
  e = 1.0 + y * e;
  e = 1.0 + y * e;
  e *= e;  // e^{2y} … e^{64 y}
  e *= e;
  e *= e;
  e *= e;
  e *= e;
  e *= e;
  return e;
}

}  // namespace iceload::sim
