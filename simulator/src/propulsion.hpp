// Propulsion and the autopilot: the ship's controller (PI speed loop with resistance feed-forward
// setting the pitch of constant-speed shafts, PID heading loop setting both rudders, 10 Hz), the
// rate-limited actuators, and the propulsion load: the truth's ducted propellers and MMG rudders
// (ship_physics.hpp), or eqs. (34)-(35) with `[truth] model = "estimator"`.
#pragma once

#include <array>

#include <optional>

#include "iceload/simulator/options.hpp"
#include "iceload/simulator/state.hpp"
#include "ship_physics.hpp"

namespace iceload::sim {

// Read-only: the vessel, the autopilot's gains and limits, the controller's period.
struct PropulsionModel {
  VesselParams vessel;
  AutopilotParams autopilot;
  std::optional<ShipPhysics> ship;  // the independent truth (absent: the estimator's model)
  double shaft_depth = 0.0;         // m below CO
  double dt = 0.01;                 // s, one substep
  int control_every = 10;           // substeps per controller update
};

struct PropulsionControlState {
  PropulsionState actuators;  // shaft speeds, pitches, rudder angles
  std::array<double, 2> pd_cmd{0.0, 0.0};
  double rudder_cmd = 0.0;        // rad
  double speed_integral = 0.0;    // m/s (PI speed loop)
  double heading_integral = 0.0;  // rad s (PID heading loop)
  double zigzag_side = 0.0;       // +1 / −1: the side the zig-zag's rudder is on (0: not begun)
  double zigzag_heading0 = 0.0;   // rad, the heading when the zig-zag began
  // What the shafts measured over the last substep (independent truth only; zero otherwise).
  std::array<PropellerForces, 2> shafts{};
  Vec3 rudder_xyn = Vec3::Zero();  // the rudders' share of the load, X, Y, N
  bool has_shafts = false;
};

class Propulsion {
 public:
  // The pitches are trimmed for steady open-water speed at the run's initial speed.
  Propulsion(const SimOptions& opt, const std::optional<ShipPhysics>& ship, double dt,
             int control_every);
  // Substep k at time t: the controller when due, then one substep of every actuator's slew.
  void control(long k, double t, const HullState& s);
  // The propellers' and rudders' load on the water-relative velocity (current_b: body axes), with
  // the roll and pitch moments of the shaft depth, body axes about CO; keeps the shafts' torque.
  Vec6 load(const HullState& s, const Vec3& current_b);
  // The pitch ratio at which both shafts at `rpm` give the shaft thrust `thrust` (N) at the
  // advance speed u_a (m/s), by bisection within the pitch limits.
  double solve_pitch(double thrust, double rpm, double u_a) const;
  // The ship's own feed-forward: the straight-ahead resistance at u and the shaft thrust that
  // balances it (through its wake fraction and thrust deduction).
  double open_water_resistance(double u) const;
  double balancing_shaft_thrust(double resistance, double u) const;
  double advance_speed(double u) const;

 private:
  // The zig-zag trial's rudder command at time t and heading (AutopilotParams::zigzag_*).
  double zigzag(double t, double heading);

 public:
  const PropulsionState& actuators() const { return state_.actuators; }
  const PropulsionModel& model() const { return model_; }
  const PropulsionControlState& state() const { return state_; }

 private:
  const PropulsionModel model_;
  PropulsionControlState state_;
};

}  // namespace iceload::sim
