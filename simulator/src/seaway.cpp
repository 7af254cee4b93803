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
  return SeaSnapshot(*this, t, ne).elevation(ne);
}

double Seaway::dynamic_head(const Vec3& p_n, double t) const {
  return SeaSnapshot(*this, t, p_n.head<2>()).dynamic_head(p_n);
}

void Seaway::orbital(const Vec3& p_n, double t, Vec3& velocity_n, Vec3& acceleration_n) const {
  const WaterAt w = water_at(p_n, t);
  velocity_n = w.velocity_n;
  acceleration_n = w.acceleration_n;
}

WaterAt Seaway::water_at(const Vec3& p_n, double t) const {
  return SeaSnapshot(*this, t, p_n.head<2>()).water_at(p_n);
}

SeaSnapshot::SeaSnapshot(const Seaway& sea, double t, const Vec2& ref_ne)
    : params_(&sea.params()), ref_ne_(ref_ne) {
  const std::vector<WaveComponent>& c = sea.components();
  const size_t n = c.size();
  for (auto* v : {&a_, &k_, &kn_, &ke_, &hn_, &he_, &omega_, &phase_})
    v->resize(n);
  for (size_t i = 0; i < n; ++i) {
    a_[i] = c[i].amplitude;
    k_[i] = c[i].k;
    kn_[i] = c[i].k * c[i].heading_n.x();
    ke_[i] = c[i].k * c[i].heading_n.y();
    hn_[i] = c[i].heading_n.x();
    he_[i] = c[i].heading_n.y();
    omega_[i] = c[i].omega;
    phase_[i] = std::remainder(c[i].omega * t - c[i].k * c[i].heading_n.dot(ref_ne) + c[i].phase,
                               2.0 * kPi);
    crest_ += c[i].amplitude;
  }
}

double SeaSnapshot::elevation(const Vec2& ne) const {
  const double dn = ne.x() - ref_ne_.x(), de = ne.y() - ref_ne_.y();
  const size_t n = a_.size();
  const double *a = a_.data(), *kn = kn_.data(), *ke = ke_.data(), *ph = phase_.data();
  double eta = 0.0;
#pragma omp simd reduction(+ : eta)
  for (size_t i = 0; i < n; ++i) {
    double sn, cs;
    sincos_reduced(ph[i] - kn[i] * dn - ke[i] * de, sn, cs);
    eta += a[i] * cs;
  }
  return eta;
}

double SeaSnapshot::dynamic_head(const Vec3& p_n) const {
  // Below the mean surface the head decays as e^{−kζ}; above it it is held at its surface value.
  const double zeta = std::max(p_n.z(), 0.0);
  const double dn = p_n.x() - ref_ne_.x(), de = p_n.y() - ref_ne_.y();
  const size_t n = a_.size();
  const double *a = a_.data(), *k = k_.data(), *kn = kn_.data(), *ke = ke_.data(),
               *ph = phase_.data();
  double h = 0.0;
#pragma omp simd reduction(+ : h)
  for (size_t i = 0; i < n; ++i) {
    double sn, cs;
    sincos_reduced(ph[i] - kn[i] * dn - ke[i] * de, sn, cs);
    h += a[i] * exp_nonpositive(-k[i] * zeta) * cs;
  }
  return h;
}

WaterAt SeaSnapshot::water_at(const Vec3& p_n) const {
  // The kinematics' decay e^{−kζ} below the mean surface and its linear extrapolation 1 − kζ
  // above it (ζ < 0: a floe on a crest; Rodenbusch & Forristall's extrapolation, which keeps the
  // second-order mean drift of a particle, Stokes's ω k a², where holding the surface value would
  // not): e^{−k ζ₊} + k ζ₋ with ζ₊ = max(ζ, 0), ζ₋ = max(−ζ, 0).
  const double zeta = std::max(p_n.z(), 0.0), above = std::max(-p_n.z(), 0.0);
  const double dn = p_n.x() - ref_ne_.x(), de = p_n.y() - ref_ne_.y();
  const size_t n = a_.size();
  const double *a = a_.data(), *k = k_.data(), *kn = kn_.data(), *ke = ke_.data(), *hn = hn_.data(),
               *he = he_.data(), *om = omega_.data(), *ph = phase_.data();
  // η = Σ a cos θ, ∇η = Σ a k sin θ · heading (θ falls along the heading); the orbital motion
  // u = ω a e^{−kζ} cos θ along the heading, w_down = ω a e^{−kζ} sin θ, and ∂/∂t of both.
  double eta = 0.0, gn = 0.0, ge = 0.0, un = 0.0, ue = 0.0, w = 0.0, an = 0.0, ae = 0.0, az = 0.0;
#pragma omp simd reduction(+ : eta, gn, ge, un, ue, w, an, ae, az)
  for (size_t i = 0; i < n; ++i) {
    double sn, cs;
    sincos_reduced(ph[i] - kn[i] * dn - ke[i] * de, sn, cs);
    const double wa = om[i] * a[i] * (exp_nonpositive(-k[i] * zeta) + k[i] * above);
    eta += a[i] * cs;
    gn += a[i] * kn[i] * sn;
    ge += a[i] * ke[i] * sn;
    un += wa * cs * hn[i];
    ue += wa * cs * he[i];
    w += wa * sn;
    an -= om[i] * wa * sn * hn[i];
    ae -= om[i] * wa * sn * he[i];
    az += om[i] * wa * cs;
  }
  WaterAt out;
  out.eta = eta;
  out.slope_ne = Vec2(gn, ge);
  out.velocity_n = Vec3(un, ue, w);
  out.acceleration_n = Vec3(an, ae, az);
  return out;
}

Seaway Seaway::attenuated(const Vec2& ne, double edge_north, const IceAttenuation& att) const {
  Seaway s = *this;
  const double d = ne.x() - edge_north;
  if (!(d > 0.0)) return s;
  for (WaveComponent& c : s.c_) {
    const double path = d / std::max(c.heading_n.x(), 0.1);
    c.amplitude *= std::exp(-0.5 * att.alpha(2.0 * kPi / c.omega) * path);
  }
  const double m0_open = m0();
  if (m0_open > 0.0) s.p_.hs *= std::sqrt(s.m0() / m0_open);
  return s;
}

}  // namespace iceload::sim
