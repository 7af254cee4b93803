// The metocean environment the hull moves in (wind and current, later waves): the wind, whose
// speed and direction fluctuate about their means as first-order Gauss–Markov processes (gusts),
// and a uniform current with an optional slow meander of its direction. The water moves with
// the current; the ice is carried in it (the contacts run in the water's frame, World).
#pragma once

#include <optional>
#include "iceload/simulator/options.hpp"

#include "iceload/simulator/random.hpp"
#include "iceload/simulator/seaway.hpp"
#include "iceload/simulator/state.hpp"

namespace iceload::sim {

// Read-only: the wind field and the gusts' discrete-time coefficients for one substep.
struct MetoceanModel {
  WindFieldParams wind;
  bool gusts = true;                      // false: the mean wind (noise-free runs)
  double phi_speed = 0.0, q_speed = 0.0;  // x_{k+1} = φ x_k + q w_k, m/s
  double phi_dir = 0.0, q_dir = 0.0;      // rad
  CurrentParams current;
  std::optional<Seaway> seaway;  // [waves]: drawn once from the wave seed (stream 10)
  double dt = 0.01;              // s, one substep
};

struct MetoceanState {
  double gust = 0.0;                   // m/s, added to the mean speed
  double dir_gust = 0.0;               // rad, added to the mean direction
  double t = 0.0;                      // s, time of the current's phase
  Vec3 current_n = Vec3::Zero();       // m/s, where the water goes, NED
  Vec3 water_offset_n = Vec3::Zero();  // m, ∫ current dt: the water frame's origin, NED
};

class Metocean {
 public:
  // The gusts start from their stationary distribution (stream 1 of the run's seed).
  Metocean(const SimOptions& opt, double dt);
  // One substep of the gusts and of the current.
  void advance();
  // The true wind velocity, NED (where the air goes), m/s.
  Vec3 wind_n() const;
  // The current (NED, m/s) and how far the water has moved since t = 0 (m), after the substep.
  const Vec3& current_n() const { return state_.current_n; }
  const Vec3& water_offset_n() const { return state_.water_offset_n; }
  // The seaway, or null in calm water.
  const Seaway* seaway() const { return model_.seaway ? &*model_.seaway : nullptr; }
  const MetoceanModel& model() const { return model_; }
  const MetoceanState& state() const { return state_; }

 private:
  const MetoceanModel model_;
  MetoceanState state_;
  Rng rng_;
};

// Air velocity relative to the point l_b of the hull, body axes.
Vec3 relative_wind_b(const HullState& s, const Vec3& wind_n, const Vec3& l_b);
// Velocity of the point l_b of the hull through the water (current_n: where the water goes),
// body axes: v_b + ω_b × l_b − R_nbᵀ c_n (the hull's ν_r = ν − ν_c of Fossen 2021, §10.3, at l_b).
Vec3 through_water_b(const HullState& s, const Vec3& current_n, const Vec3& l_b);

}  // namespace iceload::sim
