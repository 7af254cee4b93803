// Everything a simulation run is made of, as plain structs with documented defaults (the Oden
// marginal-ice-zone case). Parsing lives apart (scenario.hpp); validation of user input happens
// there, and World checks its invariants again.
#pragma once

#include <cstdint>
#include <vector>

#include "iceload/estimator/vessel.hpp"
#include "iceload/simulator/hull.hpp"
#include "iceload/simulator/ice_field.hpp"
#include "iceload/simulator/seaway.hpp"
#include "iceload/simulator/sensors.hpp"
#include "iceload/simulator/truth.hpp"

namespace iceload::sim {

// A piecewise-constant command: value `value` from time `t` on (entries sorted by t).
struct CommandPoint {
  double t = 0.0;
  double value = 0.0;
};
double command_at(const std::vector<CommandPoint>& schedule, double t);

struct AutopilotParams {
  std::vector<CommandPoint> speed{{0.0, 6.0}};    // m/s
  std::vector<CommandPoint> heading{{0.0, 0.0}};  // rad, true
  std::vector<CommandPoint> rudder;  // rad; when given, a manual rudder schedule replaces the
                                     // heading loop (manoeuvring trials)
  double shaft_rpm = 150.0;          // rev/min, constant-speed shafts (the pitch controls thrust)
  double rpm_rate = 10.0;            // rev/min/s
  double pd_min = -1.0, pd_max = 1.4;
  double pd_rate = 0.08;              // 1/s: full ahead to full astern in ≈ 30 s
  double speed_time_constant = 25.0;  // s, closed-loop surge response
  double speed_integral_time = 60.0;  // s
  double rudder_max = 35.0 * kDegToRad;
  double rudder_rate = 2.3 * kDegToRad;  // rad/s (SOLAS: 35° → 30° other side in 28 s)
  double heading_kp = 3.0;               // rudder rad per rad of heading error
  double heading_kd = 60.0;              // s: rudder rad per rad/s of yaw rate
  double heading_ki = 0.02;              // 1/s
  // Zig-zag trial (IMO MSC.137(76)): from zigzag_start the rudder goes to +zigzag_rudder, and is
  // put over to the other side each time the heading has changed by zigzag_heading from the
  // heading at the start (0: no trial; it replaces the heading loop and any rudder schedule).
  double zigzag_rudder = 0.0;   // rad
  double zigzag_heading = 0.0;  // rad
  double zigzag_start = 0.0;    // s
  // Manoeuvring trials keep the engine setting (IMO MSC.137(76)): the pitch stays at its trim
  // for the initial speed and the speed loop is off.
  bool hold_pitch = false;
};

struct WindFieldParams {
  double mean_speed = 8.0;                    // m/s at anemometer height
  double direction_from = 270.0 * kDegToRad;  // true direction the wind comes from, rad
  double gust_sigma = 1.0;                    // m/s, Gauss–Markov speed fluctuation
  double gust_time = 20.0;                    // s
  double direction_sigma = 5.0 * kDegToRad;   // Gauss–Markov direction fluctuation
  double direction_time = 60.0;               // s
};

struct RunParams {
  double duration = 120.0;      // s
  double physics_rate = 100.0;  // Hz, hull and Bullet substep
  double truth_rate = 100.0;    // Hz (must divide the physics rate)
  uint64_t seed = 1;
  double initial_speed = 6.0;    // m/s surge at t = 0 (steady: propellers trimmed for it)
  double initial_heading = 0.0;  // rad
  double initial_depth = 0.0;    // m, CO below the still-water surface (0: design draught)
  double initial_roll = 0.0;     // rad
  double initial_pitch = 0.0;    // rad
  double scene_rate = 0.1;       // Hz, frames of RUN/scene/ for the report (0: none)
};

// Bullet settings (see docs/simulator.md for why these keep a dense field stable).
struct SolverParams {
  double contact_rate = 50.0;  // Hz, Bullet steps (divides the physics rate); the hull's
                               // ice load is held over the substeps of a contact step
  int iterations = 10;
  double split_impulse_threshold = -0.01;  // m: deeper penetrations are pushed out by split impulse
  double erp = 0.2;
  double linear_sleep = 0.15;     // m/s: an island slower than this for 2 s sleeps
  double angular_sleep = 0.10;    // rad/s
  bool polyhedral_floes = false;  // SAT/clipping manifolds for floes (slower; GJK otherwise)
  double margin = 0.04;           // m, collision margin of floes
  // Exact separating-axis pre-tests before Bullet's GJK for floe–floe and hull-piece–floe pairs
  // (off: every pair goes to GJK; the results are the same to the bit, only slower).
  bool pretests = true;
  // The closest points of separated cores by a GJK warm-started from the pair's last separating
  // direction (Bullet's btGjkEpaSolver2), else by Bullet's btGjkPairDetector (an intersection test
  // and a GJK from a fixed axis on every call); overlapping cores go to btGjkPairDetector and its
  // EPA either way. The same contacts to GJK's round-off; the step ×1.15–1.3 faster in ice.
  bool warm_gjk = true;
};

struct SimOptions {
  // The ship's particulars, geometry and the paper's nominal coefficients: what the operator
  // knows, told to the estimator (vessel.toml, with the survey error of `truth`). The truth obeys
  // them only with `truth.model = estimator`.
  VesselParams vessel = oden_vessel();
  TruthParams truth;  // the truth's own physics (independent by default)
  HullParams hull;
  IceFieldParams ice;
  SensorParams sensors;
  AutopilotParams autopilot;
  WindFieldParams wind;
  WaveParams waves;  // calm water by default
  RunParams run;
  SolverParams solver;
};

}  // namespace iceload::sim
