#include "shared_model.hpp"

#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/load_models.hpp"

namespace iceload::sim {

Vec3 shared_hull_force(const VesselParams& V, double u, double v, double psi_dot) {
  return hydrodynamic_load(V, u, v, psi_dot);
}

Vec3 shared_wind_force(const VesselParams& V, double speed, double from_angle) {
  return wind_load(V, speed, from_angle);
}

Vec3 shared_propulsion_force(const VesselParams& V, const PropulsionState& act, double u) {
  return propulsion_load(V, BSeries::standard(), act, u).tau;
}

double shared_shaft_thrust(const VesselParams& V, double rpm, double pd, double u_a) {
  return propeller_thrust(V.propulsion, V.env, BSeries::standard(), rpm, pd, u_a);
}

}  // namespace iceload::sim
