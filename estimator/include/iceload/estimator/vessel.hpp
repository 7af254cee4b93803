// What the estimator is told about the ship: `vessel.toml` of the run directory.
// Every field is SI; the file uses degrees only for angles (see README, "vessel.toml schema").
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/limits.hpp"

namespace iceload {

struct Environment {
  double gravity = 9.81;            // m/s²
  double water_density = 1025.0;    // kg/m³
  double air_density = 1.225;       // kg/m³
  double water_viscosity = 1.0e-6;  // m²/s, kinematic
};

struct ShipParticulars {
  std::string name = "Oden";
  double mass = 13.0e6;                   // kg (displacement 13 000 t at 8.5 m)
  double length_overall = 107.75;         // m
  double length_waterline = 94.0;         // m
  double beam = 31.2;                     // m
  double draught = 8.5;                   // m
  double added_mass_surge = 0.10;         // fraction of mass: M_11 = 1.1 m (paper §3.4)
  double added_mass_sway = 1.00;          // fraction of mass: M_22 = 2.0 m (paper §3.4)
  double yaw_radius_of_gyration = 26.94;  // m, ≈ 0.25 L_oa (paper-notes)
  double added_inertia_yaw = 0.50;        // fraction of rigid-body I_z (assumption, documented)

  double surge_mass() const { return (1.0 + added_mass_surge) * mass; }
  double sway_mass() const { return (1.0 + added_mass_sway) * mass; }
  double yaw_inertia_rigid() const {
    return mass * yaw_radius_of_gyration * yaw_radius_of_gyration;
  }
  double yaw_inertia() const { return (1.0 + added_inertia_yaw) * yaw_inertia_rigid(); }
};

// Eq. (36) parameters. Linear damping in Fossen's time-constant form, X_u = −M_11 / T_surge.
// Beyond the paper, a wave-making term for an identified resistance curve (`iceload identify`):
//   R(u) = ½ ρ S u|u| [(1 + k) C_F(Rn) + C_W Fn²] + (M_11 / T_surge) u,   Fn = u / √(g L_wl),
// three coefficients that enter R linearly. The paper's model has C_W = 0.
struct HydroParams {
  double wetted_surface = 2850.0;      // m², Denny–Mumford estimate (paper-notes)
  double form_factor = 0.1;            // k
  double wave_resistance = 0.0;        // C_W of the Fn² term (iceload; 0 in the paper)
  double lateral_area = 942.8;         // A_Y, m²
  double crossflow_drag = 0.6;         // C_DY = c · sin γ |sin γ|
  double yaw_drag = 0.1;               // C_DZ = c · sin 2γ
  double surge_time_constant = 200.0;  // s
  double sway_time_constant = 60.0;    // s
  double yaw_time_constant = 5.0;      // s: full rudder then turns Oden at ≈ 1.6°/s at 6 m/s,
                                       // a turning circle of ≈ 2 L (icebreaker-like)
  double min_reynolds = 1.0e5;         // ITTC-57 line is used for Rn ≥ this (clamped below)
};

// Eqs. (37)–(38) parameters.
struct WindParams {
  double area_x = 750.0;   // A_X^wind, m²
  double area_y = 1250.0;  // A_Y^wind, m²
  double cx = 0.8;         // C_WX = −cx cos γ_w
  double cy = 0.8;         // C_WY = −cy sin γ_w   (wind from starboard pushes to port)
  double cn = 0.1;         // C_WZ = −cn sin 2γ_w
};

// Eqs. (34)–(35): two controllable-pitch propellers, each with a rudder in its slipstream.
struct PropulsionParams {
  double diameter = 4.8;           // m
  int blades = 4;                  // Z
  double area_ratio = 0.60;        // A_E/A_0
  double wake_fraction = 0.10;     // w: u_a = (1 − w) u
  double thrust_deduction = 0.0;   // t: surge force (1 − t) T  (paper: 0)
  double shaft_y = 2.9;            // m, |y| of each shaft (TCG of eq. (35))
  double rudder_x = -46.0;         // m, x of the rudders (−LCG of eq. (35))
  double rudder_area = 28.0;       // A_f, m² per rudder
  double rudder_lift_slope = 2.0;  // dC_L/dδ at δ = 0, 1/rad: C_L = (slope/2) sin 2δ
  double rudder_drag_min = 0.02;   // C_D = min + max · sin²δ
  double rudder_drag_max = 1.0;
  double rudder_inflow_factor = 0.5;  // k_r: u_r = u_a + k_r (u_s − u_a)
  // Beyond the paper: the series is read at the effective pitch sign(P/D) max(|P/D| − δ, 0), a CP
  // propeller's offset between the indicated and the hydrodynamic pitch (identified from open
  // water; 0 in the paper).
  double pitch_offset = 0.0;  // δ
};

// Beyond the paper (its §3.4 has surge, sway and yaw only): what the aided pipeline needs to
// estimate the roll ice moment K through the hydrostatic restoring, and the roll/pitch inertia of
// the Coriolis terms. Optional: without a [seakeeping] table K is not estimated.
struct SeakeepingParams {
  bool present = false;
  double roll_inertia = 0.0;           // I_xx, rigid body about CO, kg m²
  double pitch_inertia = 0.0;          // I_yy, kg m²
  double added_inertia_roll = 0.0;     // A44 / I_xx
  double added_inertia_pitch = 0.0;    // A55 / I_yy
  double gm_transverse = 0.0;          // GM_T, m: K = −m g GM_T sin φ
  double roll_damping_ratio = 0.0;     // linear roll damping, fraction of critical
  double roll_drag_coefficient = 0.0;  // K = −½ ρ C L_WL B⁴/32 |p| p
  double shaft_depth = 0.0;            // m below CO where thrust and rudder forces act (K = −z Y)
  double wind_centre_height = 0.0;     // m above CO of the lateral wind force (K = h Y)
};

struct ImuMount {
  std::filesystem::path file;        // relative to the run directory
  Vec3 lever_arm_b = Vec3::Zero();   // m, body axes from CO
  Vec3 installation = Vec3::Zero();  // rad, (roll, pitch, yaw) of sensor axes: f_b = R(·) f_s
};

struct GnssMount {
  Vec3 lever_arm_b = Vec3::Zero();  // m, antenna position in body axes from CO
  bool has_origin = false;          // geodetic origin of local NED; else the first fix
  double origin_lat_deg = 0.0, origin_lon_deg = 0.0, origin_alt = 0.0;
};

// Optional: a speed log (Doppler or electromagnetic), the hull's velocity through the water at
// its transducer, along and across the hull (README, "The run directory": speed_log.csv).
struct SpeedLogMount {
  bool present = false;
  std::filesystem::path file = "sensors/speed_log.csv";  // relative to the run directory
  Vec3 lever_arm_b = Vec3::Zero();                       // m, transducer in body axes from CO
};

// How well the load models' parameters are known: a covariance over named parameters (the keys
// of ModelParameter), from `iceload identify` or a documented prior on the told model. The aided
// pipeline adds its effect on the loads to ice_sigma (README, "[model_uncertainty]").
struct ModelUncertainty {
  bool present = false;            // false: the aided pipeline uses the told-model prior
  std::string source;              // "identified" or "prior"
  std::vector<std::string> names;  // dotted vessel.toml keys, e.g. "propulsion.thrust_deduction"
  Eigen::MatrixXd covariance;      // of those parameters, in their vessel.toml units
};

struct VesselParams {
  Environment env;
  ShipParticulars ship;
  HydroParams hydro;
  WindParams wind;
  PropulsionParams propulsion;
  SeakeepingParams seakeeping;
  ModelUncertainty model_uncertainty;
  GnssMount gnss;
  SpeedLogMount speed_log;
  SensorLimits limits;  // [limits]: plausibility of the readings (limits.hpp)
  std::vector<ImuMount> imus;
};

// The Oden defaults with the Table 1 lever arms and Table 2 nominal installation angles.
VesselParams oden_vessel();

// Parse and validate; throws InputError naming file, line and key (unknown key, wrong type,
// out-of-range value, missing required key).
VesselParams parse_vessel_toml(const std::filesystem::path& file);
VesselParams parse_vessel_toml_string(std::string_view text, const std::string& source_name);

class TomlTable;
// The tables of vessel.toml without the IMUs ([environment], [ship], [hydrodynamics], [wind],
// [propulsion], [gnss]) read onto `v`: keys present override, absent keep their value. For
// embedding vessel descriptions (and model overrides) in other files; the caller finishes `t`.
void read_vessel_model(TomlTable& t, VesselParams& v);
// The [[imu]] array of tables, replacing v.imus (at least three).
void read_imu_layout(TomlTable& t, VesselParams& v);

// Write the file the parser reads (round-trips every field).
std::string vessel_to_toml(const VesselParams& vessel);

}  // namespace iceload
