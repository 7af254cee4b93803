#include "metocean.hpp"

#include <algorithm>
#include <cmath>

namespace iceload::sim {

namespace {

MetoceanModel make_model(const SimOptions& opt, double dt) {
  MetoceanModel m;
  m.wind = opt.wind;
  m.gusts = !opt.sensors.noise_free;
  // First-order Gauss–Markov: φ = e^(−Δt/τ), q = σ √(1 − φ²) keeps the variance σ².
  m.phi_speed = std::exp(-dt / m.wind.gust_time);
  m.phi_dir = std::exp(-dt / m.wind.direction_time);
  m.q_speed = m.wind.gust_sigma * std::sqrt(1.0 - m.phi_speed * m.phi_speed);
  m.q_dir = m.wind.direction_sigma * std::sqrt(1.0 - m.phi_dir * m.phi_dir);
  m.current = opt.truth.current;
  if (opt.waves.enabled) {
    const uint64_t seed =
        opt.waves.seed > 0 ? static_cast<uint64_t>(opt.waves.seed) : stream_seed(opt.run.seed, 10);
    m.seaway.emplace(opt.waves.sea, seed, opt.vessel.env.gravity);
  }
  m.dt = dt;
  return m;
}

Vec3 current_at(const CurrentParams& c, double t) {
  if (c.speed == 0.0) return Vec3::Zero();
  const double to =
      c.direction_to + c.meander_amplitude * std::sin(2.0 * kPi * t / c.meander_period);
  return c.speed * Vec3(std::cos(to), std::sin(to), 0.0);
}

}  // namespace

Metocean::Metocean(const SimOptions& opt, double dt)
    : model_(make_model(opt, dt)), rng_(stream_seed(opt.run.seed, 1)) {
  if (model_.gusts) {
    state_.gust = model_.wind.gust_sigma * rng_.normal();
    state_.dir_gust = model_.wind.direction_sigma * rng_.normal();
  }
  state_.current_n = current_at(model_.current, 0.0);
}

void Metocean::advance() {
  // current: the water moves on (midpoint rule over the substep)
  if (model_.current.speed != 0.0) {
    const double dt = model_.dt;
    state_.water_offset_n += dt * current_at(model_.current, state_.t + 0.5 * dt);
    state_.t += dt;
    state_.current_n = current_at(model_.current, state_.t);
  }
  if (!model_.gusts) return;
  state_.gust = model_.phi_speed * state_.gust + model_.q_speed * rng_.normal();
  state_.dir_gust = model_.phi_dir * state_.dir_gust + model_.q_dir * rng_.normal();
}

Vec3 Metocean::wind_n() const {
  const double speed = std::max(0.0, model_.wind.mean_speed + state_.gust);
  const double from = model_.wind.direction_from + state_.dir_gust;
  return -speed * Vec3(std::cos(from), std::sin(from), 0.0);  // blows towards
}

Vec3 relative_wind_b(const HullState& s, const Vec3& wind_n, const Vec3& l_b) {
  return s.R_nb.transpose() * wind_n - (s.v_b + s.omega_b.cross(l_b));
}

Vec3 through_water_b(const HullState& s, const Vec3& current_n, const Vec3& l_b) {
  return s.v_b + s.omega_b.cross(l_b) - s.R_nb.transpose() * current_n;
}

}  // namespace iceload::sim
