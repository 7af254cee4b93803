#include "iceload/simulator/seaway.hpp"

#include <fmt/format.h>
#include <cmath>

#include "iceload/estimator/error.hpp"
#include "iceload/simulator/random.hpp"

namespace iceload::sim {

double jonswap_gamma_dnv(double hs, double tp) {
  const double r = tp / std::sqrt(hs);
  if (r <= 3.6) return 5.0;
  if (r >= 5.0) return 1.0;
  return std::exp(5.75 - 1.15 * r);
}

double jonswap_density(double omega, double hs, double tp, double gamma) {
  if (!(omega > 0.0)) return 0.0;
  const double wp = 2.0 * kPi / tp;
  const double sigma = omega <= wp ? 0.07 : 0.09;
  const double x = wp / omega;
  const double pm = 5.0 / 16.0 * hs * hs * wp * wp * wp * wp / std::pow(omega, 5.0) *
                    std::exp(-1.25 * x * x * x * x);
  const double d = (omega - wp) / (sigma * wp);
  return (1.0 - 0.287 * std::log(gamma)) * pm * std::pow(gamma, std::exp(-0.5 * d * d));
}

Seaway::Seaway(const SeawayParams& p, uint64_t seed, double g) : p_(p) {
  if (!(p.hs > 0.0) || !(p.tp > 0.0))
    throw InputError(fmt::format("waves: H_s {} m and T_p {} s must be positive", p.hs, p.tp));
  gamma_ = p.gamma > 0.0 ? p.gamma : jonswap_gamma_dnv(p.hs, p.tp);
  if (!(gamma_ >= 1.0 && gamma_ <= 10.0))
    throw InputError(fmt::format("waves: γ {} outside [1, 10]", gamma_));
  if (!(p.spreading >= 0.0)) throw InputError("waves: spreading must be ≥ 0");
  if (p.components < 8) throw InputError("waves: at least 8 components");
  if (!(p.omega_lo_factor > 0.0 && p.omega_hi_factor > p.omega_lo_factor))
    throw InputError("waves: the frequency range must be 0 < lo < hi");
  if (p.regular) {  // one component, phase 0: height hs, period tp
    *this = regular(0.5 * p.hs, p.tp, p.direction, g);
    p_ = p;
    return;
  }
  Rng rng(seed);
  const double wp = 2.0 * kPi / p.tp;
  const double lo = p.omega_lo_factor * wp, hi = p.omega_hi_factor * wp;
  const double dw = (hi - lo) / p.components;
  // The direction the waves travel to: from `direction`, clockwise from north, plus π.
  const double to = p.direction + kPi;
  c_.resize(static_cast<size_t>(p.components));
  for (int i = 0; i < p.components; ++i) {
    WaveComponent& c = c_[static_cast<size_t>(i)];
    c.omega = lo + (i + 0.25 + 0.5 * rng.uniform()) * dw;
    c.amplitude = std::sqrt(2.0 * jonswap_density(c.omega, p.hs, p.tp, gamma_) * dw);
    c.k = c.omega * c.omega / g;
    c.phase = 2.0 * kPi * rng.uniform();
    double theta = to;
    if (p.spreading > 0.0) {
      // D(θ) ∝ cos^{2s}(Δ/2), Δ ∈ (−π, π]: rejection from the uniform (its maximum is 1).
      for (;;) {
        const double delta = kPi * (2.0 * rng.uniform() - 1.0);
        if (rng.uniform() <= std::pow(std::cos(0.5 * delta), 2.0 * p.spreading)) {
          theta = to + delta;
          break;
        }
      }
    }
    c.heading_n = Vec2(std::cos(theta), std::sin(theta));
  }
}

Seaway Seaway::regular(double amplitude, double period, double direction, double g) {
  Seaway s;
  s.p_.hs = 4.0 * amplitude / std::sqrt(2.0);
  s.p_.tp = period;
  s.p_.direction = direction;
  s.p_.components = 1;
  WaveComponent c;
  c.amplitude = amplitude;
  c.omega = 2.0 * kPi / period;
  c.k = c.omega * c.omega / g;
  const double to = direction + kPi;
  c.heading_n = Vec2(std::cos(to), std::sin(to));
  s.c_.push_back(c);
  return s;
}

double Seaway::m0() const {
  double v = 0.0;
  for (const WaveComponent& c : c_)
    v += 0.5 * c.amplitude * c.amplitude;
  return v;
}

double Seaway::elevation(const Vec2& ne, double t) const {
  double eta = 0.0;
  for (const WaveComponent& c : c_)
    eta += c.amplitude * std::cos(c.omega * t - c.k * c.heading_n.dot(ne) + c.phase);
  return eta;
}

double Seaway::dynamic_head(const Vec3& p_n, double t) const {
  const double zeta = std::max(p_n.z(), 0.0);
  const Vec2 ne = p_n.head<2>();
  double h = 0.0;
  for (const WaveComponent& c : c_)
    h += c.amplitude * std::exp(-c.k * zeta) *
         std::cos(c.omega * t - c.k * c.heading_n.dot(ne) + c.phase);
  return h;
}

void Seaway::orbital(const Vec3& p_n, double t, Vec3& velocity_n, Vec3& acceleration_n) const {
  const double zeta = std::max(p_n.z(), 0.0);
  const Vec2 ne = p_n.head<2>();
  velocity_n.setZero();
  acceleration_n.setZero();
  for (const WaveComponent& c : c_) {
    const double theta = c.omega * t - c.k * c.heading_n.dot(ne) + c.phase;
    const double wa = c.omega * c.amplitude * std::exp(-c.k * zeta);
    const double cs = std::cos(theta), sn = std::sin(theta);
    velocity_n.head<2>() += wa * cs * c.heading_n;
    velocity_n.z() += wa * sn;
    acceleration_n.head<2>() -= c.omega * wa * sn * c.heading_n;
    acceleration_n.z() += c.omega * wa * cs;
  }
}

}  // namespace iceload::sim
