// The loads of the hull's own state and of the air about it: hydrostatic restoring (pressure over
// the wetted mesh plus gravity), the hydrodynamic load (surge, sway, yaw by the truth's model —
// MMG + Holtrop, or eq. (36) with `[truth] model = "estimator"` —; linear and quadratic damping in
// heave, roll and pitch) and the wind load (Blendermann, or eqs. (37)-(38)). Stateless.
#pragma once

#include <optional>

#include "iceload/simulator/hull.hpp"
#include "iceload/simulator/options.hpp"
#include "iceload/simulator/seaway.hpp"
#include "iceload/simulator/state.hpp"
#include "ship_physics.hpp"

namespace iceload::sim {

// Read-only: the hull's geometry and mass, and the damping coefficients derived from them.
struct HullForceModel {
  VesselParams vessel;
  double wind_centre_height = 0.0;  // m above CO
  HullMesh mesh;
  MassProperties
      mass;  // added mass in surge, sway, yaw: the truth model's (MMG's when independent)
  Hydrostatics hydrostatics;
  double c_heave = 0.0, c_roll = 0.0, c_pitch = 0.0;  // linear damping, N s/m, N m s
  double c_heave_quad = 0.0, k_roll_quad = 0.0;       // quadratic drag, N s²/m², N m s²
  std::optional<ShipPhysics> ship;                    // the independent truth (absent: estimator)
  double bow_length_95 = 0.0;  // L_BWL: the waterline from the stem to 95 % of the beam, m (mesh)
};

class HullForces {
 public:
  explicit HullForces(const SimOptions& opt);
  // Hydrostatic pressure and gravity at the hull's pose, body axes about CO.
  Vec6 restoring(const HullState& s) const;
  // The waves' load: the incident waves' pressure (Froude–Krylov: the still-water depth plus the
  // waves' dynamic head, integrated on the wetted surface under the wave, minus the hydrostatic
  // load of restoring(), so that the two are not counted twice) plus the mean added resistance
  // in head seas (mean_added_resistance). Body axes about CO.
  Vec6 waves(const HullState& s, const SeaSnapshot& sea) const;
  // The hydrodynamic load on the water-relative velocity (current_b: the current at the hull,
  // body axes), with the added-mass terms of the current (Fossen 2021, §10.3) when it flows.
  // With waves, `wave` is the water's orbital motion at the hull's centre of buoyancy (body axes):
  // the radiation terms (added-mass Coriolis and Munk, heave damping) then act on the velocity
  // relative to it and the added mass follows the water's acceleration (the long-wave part of
  // diffraction), so that a hull riding a long swell feels no false Munk moment.
  struct WaveKinematics {
    Vec3 velocity_b = Vec3::Zero(), acceleration_b = Vec3::Zero();
  };
  Vec6 hydro(const HullState& s, const Vec3& current_b, const WaveKinematics* wave = nullptr) const;
  // The mean added resistance in waves, STAwave-1 (ITTC 7.5-04-01-01.1): R = ρ g H_s² B
  // √(B / L_BWL) / 16 for waves within ±45° of the bow, 0 outside the method's range (a lower
  // bound there); N, positive (it acts astern).
  double mean_added_resistance(const HullState& s, const SeawayParams& sea) const;
  // The orbital motion at the still-water centre of buoyancy.
  WaveKinematics wave_kinematics(const HullState& s, const SeaSnapshot& sea) const;
  // The wind load on the air velocity relative to CO (body axes), with the roll and pitch moments
  // of the wind-area centre height.
  Vec6 wind(const Vec3& air_b) const;
  const HullForceModel& model() const { return model_; }

 private:
  const HullForceModel model_;
};

}  // namespace iceload::sim
