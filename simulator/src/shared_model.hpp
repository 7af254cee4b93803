// `[truth] model = "estimator"`: the truth obeys the estimator's own told models, eqs. (34)–(38)
// with the scenario's `[vessel]` coefficients — the testbed as it was before it had a ship of its
// own, kept so that the sensing part of the estimator's error can be measured alone. The one
// place where the simulator calls the estimator's load formulas; the independent truth is
// ship_physics.hpp.
#pragma once

#include "iceload/estimator/propulsion_state.hpp"
#include "iceload/estimator/vessel.hpp"

namespace iceload::sim {

// Eq. (36): X, Y, N at surge u, sway v and heading rate ψ̇.
Vec3 shared_hull_force(const VesselParams& V, double u, double v, double psi_dot);
// Eqs. (37)–(38) at the relative wind speed and the angle it comes from (rad, from the bow).
Vec3 shared_wind_force(const VesselParams& V, double speed, double from_angle);
// Eqs. (34)–(35): X, Y, N of both propeller–rudder units (the open B-series).
Vec3 shared_propulsion_force(const VesselParams& V, const PropulsionState& act, double u);
// Thrust of one shaft (N) at rpm, pitch ratio and advance speed (the open B-series).
double shared_shaft_thrust(const VesselParams& V, double rpm, double pd, double u_a);

}  // namespace iceload::sim
