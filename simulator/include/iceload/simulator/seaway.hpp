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

// The scenario's [waves] (docs/simulator.md, "Waves"): calm water unless enabled.
struct WaveParams {
  bool enabled = false;
  SeawayParams sea;
  int seed = 0;  // the wave field's own seed; 0: stream 10 of the run's seed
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
  // The water's orbital velocity and acceleration (NED, m/s and m/s²) at p_n (below the mean
  // surface; held at it above): u = ω a e^{−kζ} cos θ along the component's heading,
  // w_down = ω a e^{−kζ} sin θ, θ = ω t − k·x + ε (from the potential whose pressure is
  // dynamic_head's).
  void orbital(const Vec3& p_n, double t, Vec3& velocity_n, Vec3& acceleration_n) const;

 private:
  Seaway() = default;
  SeawayParams p_;
  double gamma_ = 1.0;
  std::vector<WaveComponent> c_;
};

}  // namespace iceload::sim
