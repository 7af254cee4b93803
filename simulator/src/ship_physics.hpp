// The truth's own ship (`[truth] model = "independent"`): hull manoeuvring forces by the MMG
// standard method on top of Holtrop–Mennen resistance, the Ka 4-70/19A ducted propellers with
// Holtrop's twin-screw wake and a loading-dependent thrust deduction, the MMG rudders in the
// propeller slipstream, and Blendermann's wind load. Every force acts on the water-relative
// velocity (the current is the caller's). Read-only, built once from the simulated hull; nothing
// here calls or copies the estimator's told models (docs/simulator.md, "The truth's ship").
//
// Origins: the models are about midship (x = 0 at L_wl/2). iceload's body origin CO sits above
// the centre of buoyancy, lcb forward of midship, so midship is at body x = x_midship (< 0 for a
// positive lcb); every moment is moved to CO here.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "iceload/estimator/propulsion_state.hpp"
#include "iceload/simulator/ducted_propeller.hpp"
#include "iceload/simulator/holtrop.hpp"
#include "iceload/simulator/options.hpp"

namespace iceload::sim {

// One substep of the propulsion block: the loads and what the shafts log.
struct ShipPropulsion {
  Vec3 xyn = Vec3::Zero();                  // propellers and rudders: X, Y (N), N (N m) about CO
  Vec3 rudder = Vec3::Zero();               // the rudders' share of xyn
  std::array<PropellerForces, 2> shafts{};  // port, starboard
  double thrust_deduction = 0.0;            // t used
  double wake_fraction = 0.0;               // w used
};

struct ShipPhysics {
  double rho = 1025.0;       // kg/m³
  double rho_air = 1.225;    // kg/m³
  double length = 0.0;       // L = L_wl of the mesh, m (every regression's L)
  double beam = 0.0;         // B at the waterline, m
  double draught = 0.0;      // d, m
  double x_midship = 0.0;    // body x of midship, m
  HullForm form;             // Holtrop's inputs, from the mesh
  MmgHullCoefficients hull;  // MMG, linear (Kijima or Clarke) and nonlinear (Yoshimura–Masumoto)
  MmgLowSpeed low_speed;
  MmgRudderParams rudders;  // x_R, y_R about midship
  DuctedPropellerParams propeller;
  std::array<double, 2> shaft_y{0.0, 0.0};  // m, port, starboard (body y)
  TruthHullParams hull_options;
  TruthPropulsionParams propulsion_options;
  BlendermannParams wind;
  // Holtrop's R_T, w, t and the open-water jet term on a speed grid (0, du, …), for speed and
  // for a force that is exactly zero at rest; linear between the nodes, R ∝ u² beyond the last.
  double table_du = 0.05;  // m/s
  std::vector<double> resistance, wake, deduction, jet_open_water;

  // Calm-water resistance R(|u|) ≥ 0 of the table (Holtrop × resistance_factor), N.
  double resistance_at(double speed) const;
  double wake_at(double speed) const;                  // w (constant when told so)
  double open_water_deduction_at(double speed) const;  // t_H
  // The loading-dependent thrust deduction at surge u with thrust T per shaft (TruthPropulsion).
  double thrust_deduction(double u, double thrust_per_shaft) const;
  // Hull: MMG X_H, Y_H, N_H with −R(u) in X, water-relative u, v of CO and yaw rate r; about CO.
  Vec3 hull_force(double u, double v, double r) const;
  // Propellers and rudders at the actuators' state.
  ShipPropulsion propulsion_force(const PropulsionState& act, double u, double v, double r) const;
  // Shaft thrust (N) of one propeller at rpm, pitch ratio and advance speed.
  double shaft_thrust(double rpm, double pd, double u_a) const;
  // Blendermann's wind load about CO for the air velocity relative to the hull, body axes.
  Vec3 wind_force(const Vec3& air_b) const;
};

// From the hull mesh floating at its design draught, the vessel's geometry (propeller, shafts,
// rudders: what the operator knows too) and the scenario's [truth] tables.
ShipPhysics make_ship_physics(const SimOptions& opt, const HullMesh& mesh);

// The truth's description written to truth/ship.toml (independent model only).
std::string ship_physics_toml(const ShipPhysics& p, const TruthParams& t);

// The MMG added masses in surge, sway and yaw (kg, kg, kg m²) of the ship physics.
Vec3 mmg_added_masses(const ShipPhysics& p);

}  // namespace iceload::sim
