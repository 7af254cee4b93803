// The truth's own physics: which model the simulated ship obeys, and the parameters of the
// independent one (the scenario's `[truth]` tables; docs/scenarios.md, docs/simulator.md "The
// truth's ship"). Defaults are derived from the simulated hull; every value here is what only the
// simulation knows — the estimator is told the scenario's `[vessel]` (the ship's particulars and
// the paper's nominal coefficients), never these.
#pragma once

#include <optional>
#include <vector>

#include "iceload/simulator/mmg.hpp"
#include "iceload/simulator/wind_blendermann.hpp"

namespace iceload::sim {

enum class TruthModel {
  // The simulator's own published models: MMG manoeuvring with Holtrop–Mennen resistance, the
  // Ka 4-70/19A ducted propeller with Holtrop's wake and a loading-dependent thrust deduction, the
  // MMG rudders in the slipstream, Blendermann's wind coefficients, and the current.
  independent,
  // The estimator's own told models (eqs. (34)–(38) with `[vessel]`'s coefficients): what the
  // testbed used before, kept so that the sensing part of the error can be measured alone.
  estimator,
};

// Hull manoeuvring and resistance (MMG + Holtrop–Mennen 1982).
struct TruthHullParams {
  MmgLinearDerivatives linear_derivatives = MmgLinearDerivatives::kijima_1990;
  // The Yoshimura–Masumoto nonlinear regressions are evaluated at L/B = max(L/B, this): Oden's
  // L/B ≈ 3.0 lies below their database (4.5–6.9), where two of them change sign (Y′_vvv, X′_vv);
  // the database's edge is used instead of an extrapolation (docs/simulator.md). 0: none.
  double nonlinear_min_length_beam = 4.5;
  double resistance_factor = 1.0;  // multiplies Holtrop's R_T (a documented knob for sweeps)
};

// Propulsion: the ducted propellers and the hull–propeller–rudder interaction.
struct TruthPropulsionParams {
  std::optional<double> wake_fraction;     // constant w; absent: Holtrop twin-screw at each speed
  std::optional<double> thrust_deduction;  // constant t; absent: Holtrop + the loading term
  // t = t_H(u) + k (s − s_ow), s = 1 − u_a/u_j, u_j = √(u_a² + 8T/(πρD²)) the far-wake jet speed of
  // momentum theory, s_ow its value at open-water self-propulsion at the same speed: t rises with
  // the thrust loading (in ice, at bollard pull). k is an assumption (docs/simulator.md).
  double thrust_deduction_loading = 0.2;
  double rudder_span = 5.5;           // m, H_R of each rudder (the aspect ratio is H_R²/A_R)
  double astern_thrust_factor = 1.0;  // DuctedSeriesCurves: astern = mirrored curve × this
  double astern_torque_factor = 1.0;
};

// A uniform current, where the water goes (NED), with an optional slow meander of its direction:
// direction_to + meander_amplitude · sin(2π t / meander_period).
struct CurrentParams {
  double speed = 0.0;              // m/s
  double direction_to = 0.0;       // rad, true, where the current sets
  double meander_amplitude = 0.0;  // rad
  double meander_period = 3600.0;  // s
};

struct TruthParams {
  TruthModel model = TruthModel::independent;
  // The operator's survey of the IMU and GNSS antenna positions: each lever arm told to the
  // estimator is the true one plus N(0, σ²) per axis (independent mode; stream 7 of the seed).
  double survey_sigma = 0.05;  // m
  TruthHullParams hull;
  TruthPropulsionParams propulsion;
  BlendermannParams wind;  // areas, length and ship type: Blendermann's research vessel
  CurrentParams current;
};

struct SimOptions;

// The independent truth straight ahead in calm open water, self-propelled at one speed: what
// `iceload ship` tabulates and plots beside the told model.
struct SelfPropulsionPoint {
  double speed = 0.0;             // m/s through the water
  double resistance = 0.0;        // N, Holtrop × resistance_factor
  double wake_fraction = 0.0;     // w
  double thrust_deduction = 0.0;  // t (open water: t_H)
  double pitch_ratio = 0.0;       // P/D of both shafts at the autopilot's rpm
  double shaft_thrust = 0.0;      // N, each shaft
  double shaft_torque = 0.0;      // N m, each shaft
  double shaft_power = 0.0;       // W, each shaft
};
// At each speed (> 0): the pitch at which both propellers at `autopilot.shaft_rpm` balance the
// resistance, (1 − t) 2T = R (bisection within the pitch limits). InputError for a speed ≤ 0.
std::vector<SelfPropulsionPoint> truth_self_propulsion(const SimOptions& options,
                                                       const std::vector<double>& speeds);

}  // namespace iceload::sim
