// The run directory's contract (README, "The run directory"): the names of its files, relative
// to the run directory, and the columns of every table. One definition each: the simulator
// writes, the estimator reads and writes, scoring and render read through these.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace iceload::rundir {

// The six degrees of freedom in body axes, in this order everywhere: forces X, Y, Z (N) and
// moments K, M, N (N·m) about CO. Load columns are `<component>_<DoF>`.
inline constexpr std::array<const char*, 6> kDofNames = {"X", "Y", "Z", "K", "M", "N"};
inline constexpr bool is_moment(int dof) {
  return dof >= 3;
}

// ---- file names ------------------------------------------------------------------------------
inline constexpr const char* kSensorsDir = "sensors";
inline constexpr const char* kGnssFile = "sensors/gnss.csv";
inline constexpr const char* kHeadingFile = "sensors/heading.csv";
inline constexpr const char* kWindFile = "sensors/wind.csv";
inline constexpr const char* kPropulsionFile = "sensors/propulsion.csv";
// Optional: the speed log (Doppler or electromagnetic), the hull's speed through the water.
inline constexpr const char* kSpeedLogFile = "sensors/speed_log.csv";
// The UTC of t = 0 of a run imported from a real ship's logs (rundir/utc.hpp).
inline constexpr const char* kUtcStartFile = "sensors/utc_start.txt";
inline constexpr const char* kVesselFile = "vessel.toml";  // what the estimator is told
// `iceload identify`'s result in a closed loop: the told model fitted to the open water, and the
// fit's report (iceload/identification/identify.hpp).
inline constexpr const char* kIdentifiedVesselFile = "vessel.identified.toml";
inline constexpr const char* kIdentificationFile = "identification.txt";
inline constexpr const char* kTruthDir = "truth";
inline constexpr const char* kTruthMotionFile = "truth/motion.csv";
inline constexpr const char* kTruthLoadsFile = "truth/loads.csv";
inline constexpr const char* kTruthVesselFile = "truth/vessel.toml";  // the simulated ship
inline constexpr const char* kTruthShipFile = "truth/ship.toml";  // the independent truth's physics
inline constexpr const char* kImuMountingFile = "truth/imu_mounting.toml";
inline constexpr const char* kEstimateFile = "estimate.csv";
inline constexpr const char* kEstimateNpyFile =
    "estimate.npy";  // `-o estimate.npy`: rundir/npy.hpp
inline constexpr const char* kMetricsFile = "metrics.json";
inline constexpr const char* kScenarioFile = "scenario.toml";  // closed loop: a copy of the input
inline constexpr const char* kSceneDir = "scene";              // rundir/scene.hpp
inline constexpr const char* kReportDir = "report";            // render's HTML report
// `iceload run --compare`: compare/<name>/estimate.csv and metrics.json for each of these (the
// last three when the scenario identifies its ship: told the identified vessel).
inline constexpr const char* kCompareDir = "compare";
inline constexpr std::array<const char*, 6> kCompareNames = {
    "paper", "aided", "smoothed", "paper_identified", "aided_identified", "smoothed_identified"};
// The default name of the k-th IMU's log (k from 1); vessel.toml's [[imu]] file says which.
std::string imu_file(int k);

// ---- columns (each list starts with "t", seconds) --------------------------------------------
const std::vector<std::string>& imu_columns();   // t,fx,fy,fz,wx,wy,wz
const std::vector<std::string>& gnss_columns();  // t,lat,lon,alt
// Optional columns of gnss.csv after those, as a receiver's GGA sentence gives them: the fix
// quality indicator (0 no fix, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, 6 estimated, …) and the
// HDOP. Either may be absent; the simulator writes both.
const std::vector<std::string>& gnss_quality_columns();  // fix_quality,hdop
const std::vector<std::string>& heading_columns();       // t,heading
const std::vector<std::string>& wind_columns();          // t,speed,angle
const std::vector<std::string>& propulsion_columns();    // t,rpm_port,...,rudder_stbd
// Optional columns of propulsion.csv after those: shaft torque (N m) and shaft power (W) per
// shaft, as torque meters log them (the simulator writes them with its independent truth).
const std::vector<std::string>& propulsion_shaft_columns();  // torque_port,...,power_stbd
// speed_log.csv: the water-relative velocity of the log's position along and across the hull,
// m/s, in body axes (+ forward, + to starboard).
const std::vector<std::string>& speed_log_columns();  // t,speed_along,speed_across
// truth/motion.csv: t, position NED, Euler angles, body velocity and rates, acceleration of CO
// and angular acceleration in body axes.
const std::vector<std::string>& truth_motion_columns();
// truth/loads.csv: t, ice_*, hydro_*, prop_*, wind_*, restoring_*, added_mass_* (6 DoFs each),
// contacts.
const std::vector<std::string>& truth_load_columns();
// Optional columns of truth/loads.csv after those: the rudders' share of prop_X, prop_Y, prop_N
// (the simulator writes them with its independent truth).
const std::vector<std::string>& truth_rudder_columns();  // rudder_X, rudder_Y, rudder_N
// After those, with the scenario's [waves]: the incident waves' Froude–Krylov load, part of the
// total the hull feels (a load of its own, like ice_*: Newton's law sums every component).
const std::vector<std::string>& truth_wave_columns();  // wave_X … wave_N
inline constexpr std::array<const char*, 6> kTruthLoadComponents = {
    "ice", "hydro", "prop", "wind", "restoring", "added_mass"};

// estimate.csv: t, the motion with the truth's names, the measured tilt and accelerations, then
// inertia_*, prop_*, hydro_*, wind_*, ice_* for the estimated DoFs and, with `uncertainty`,
// ice_sigma_* and nis_gnss, nis_heading, nis_load, imus; last, always, `quality` (a bit field).
// With `utc`, a column `utc` (Unix s: the run's sensors/utc_start.txt plus t) follows `t`.
std::vector<std::string> estimate_columns(const std::array<bool, 6>& dofs, bool uncertainty,
                                          bool utc = false);
inline constexpr std::array<const char*, 5> kEstimateLoadComponents = {"inertia", "prop", "hydro",
                                                                       "wind", "ice"};
// The motion columns estimate.csv shares with truth/motion.csv (t first), then the estimate's own.
const std::vector<std::string>& estimate_motion_columns();

// `<component>_<DoF>`, e.g. load_column("ice", 0) == "ice_X".
std::string load_column(const char* component, int dof);

}  // namespace iceload::rundir
