#include "iceload/estimator/vessel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "iceload/estimator/model_parameters.hpp"
#include "iceload/estimator/toml_reader.hpp"

namespace iceload {

VesselParams oden_vessel() {
  VesselParams v;
  // Table 1 lever arms; Table 2 nominal installation angles (roll, pitch, yaw).
  const std::array<Vec3, 4> lever = {Vec3(1.60, 0.97, -0.6), Vec3(33.0, -1.25, 5.0),
                                     Vec3(-15.2, -10.0, 7.0), Vec3(-47.81, 3.975, 1.0)};
  const std::array<Vec3, 4> install = {Vec3(180, 0, 90), Vec3(0, 0, 180), Vec3(0, 0, 180),
                                       Vec3(180, 0, 90)};
  for (int k = 0; k < 4; ++k) {
    v.imus.push_back({fmt::format("sensors/imu{}.csv", k + 1), lever[k], install[k] * kDegToRad});
  }
  // Antenna on the mast above the bridge (assumption: Oden's antenna position is not published).
  v.gnss.lever_arm_b = Vec3(10.0, 0.0, -30.0);
  return v;
}

namespace {

// [model_uncertainty]: parameters (keys of model_parameters()), sigma, and the correlation
// matrix row by row (n × n numbers, symmetric, unit diagonal).
void read_model_uncertainty(TomlTable& root, VesselParams& v) {
  TomlTable t = root.table("model_uncertainty");
  ModelUncertainty& u = v.model_uncertainty;
  u.present = true;
  u.source = "identified";
  t.require("parameters");
  t.require("sigma");
  t.read("source", u.source);
  t.read("parameters", u.names);
  std::vector<double> sigma, corr;
  t.read("sigma", sigma, 0.0, 1e9);
  const size_t n = u.names.size();
  for (const std::string& name : u.names)
    if (!model_parameter_info(name)) {
      std::string known;
      for (const ModelParameterInfo& p : model_parameters())
        known += (known.empty() ? "" : ", ") + std::string(p.key);
      t.fail("parameters", fmt::format("unknown parameter '{}' (known: {})", name, known));
    }
  if (sigma.size() != n)
    t.fail("sigma", fmt::format("{} values for {} parameters", sigma.size(), n));
  if (t.has("correlation")) {
    t.read("correlation", corr, -1.0, 1.0);
    if (corr.size() != n * n)
      t.fail("correlation",
             fmt::format("{} values, expected {} × {} = {}", corr.size(), n, n, n * n));
  }
  const auto N = static_cast<Eigen::Index>(n);
  u.covariance = Eigen::MatrixXd::Zero(N, N);
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = 0; j < N; ++j) {
      const double r = corr.empty() ? (i == j ? 1.0 : 0.0) : corr[static_cast<size_t>(i * N + j)];
      if (i == j && std::abs(r - 1.0) > 1e-9) t.fail("correlation", "the diagonal must be 1");
      if (!corr.empty() && std::abs(r - corr[static_cast<size_t>(j * N + i)]) > 1e-9)
        t.fail("correlation", "must be symmetric");
      u.covariance(i, j) = r * sigma[static_cast<size_t>(i)] * sigma[static_cast<size_t>(j)];
    }
  t.finish();
}

}  // namespace

void read_vessel_model(TomlTable& root, VesselParams& v) {
  TomlTable env = root.table("environment");
  env.read("gravity", v.env.gravity, 9.7, 9.9);
  env.read("water_density", v.env.water_density, 900.0, 1100.0);
  env.read("air_density", v.env.air_density, 0.5, 2.0);
  env.read("water_viscosity", v.env.water_viscosity, 1e-7, 1e-4);
  env.finish();

  TomlTable ship = root.table("ship");
  ship.read("name", v.ship.name);
  ship.read("mass", v.ship.mass, 1.0, 1e10);
  ship.read("length_overall", v.ship.length_overall, 1.0, 500.0);
  ship.read("length_waterline", v.ship.length_waterline, 1.0, 500.0);
  ship.read("beam", v.ship.beam, 0.5, 100.0);
  ship.read("draught", v.ship.draught, 0.1, 30.0);
  ship.read("added_mass_surge", v.ship.added_mass_surge, 0.0, 10.0);
  ship.read("added_mass_sway", v.ship.added_mass_sway, 0.0, 10.0);
  ship.read("yaw_radius_of_gyration", v.ship.yaw_radius_of_gyration, 0.1, 200.0);
  ship.read("added_inertia_yaw", v.ship.added_inertia_yaw, 0.0, 10.0);
  ship.finish();

  TomlTable hydro = root.table("hydrodynamics");
  hydro.read("wetted_surface", v.hydro.wetted_surface, 0.0, 1e5);
  hydro.read("form_factor", v.hydro.form_factor, 0.0, 2.0);
  hydro.read("wave_resistance_coefficient", v.hydro.wave_resistance, 0.0, 1.0);
  hydro.read("lateral_area", v.hydro.lateral_area, 0.0, 1e5);
  hydro.read("crossflow_drag", v.hydro.crossflow_drag, 0.0, 5.0);
  hydro.read("yaw_drag", v.hydro.yaw_drag, 0.0, 5.0);
  hydro.read("surge_time_constant", v.hydro.surge_time_constant, 1.0, 1e6);
  hydro.read("sway_time_constant", v.hydro.sway_time_constant, 1.0, 1e6);
  hydro.read("yaw_time_constant", v.hydro.yaw_time_constant, 1.0, 1e6);
  hydro.read("min_reynolds", v.hydro.min_reynolds, 1e3, 1e9);
  hydro.finish();

  TomlTable wind = root.table("wind");
  wind.read("area_x", v.wind.area_x, 0.0, 1e5);
  wind.read("area_y", v.wind.area_y, 0.0, 1e5);
  wind.read("cx", v.wind.cx, 0.0, 5.0);
  wind.read("cy", v.wind.cy, 0.0, 5.0);
  wind.read("cn", v.wind.cn, 0.0, 5.0);
  wind.finish();

  TomlTable prop = root.table("propulsion");
  PropulsionParams& p = v.propulsion;
  prop.read("diameter", p.diameter, 0.1, 20.0);
  prop.read("blades", p.blades, 2, 7);
  prop.read("area_ratio", p.area_ratio, 0.3, 1.05);
  prop.read("wake_fraction", p.wake_fraction, 0.0, 0.9);
  prop.read("thrust_deduction", p.thrust_deduction, -0.5, 0.9);
  prop.read("shaft_y", p.shaft_y, 0.0, 50.0);
  prop.read("rudder_x", p.rudder_x, -500.0, 500.0);
  prop.read("rudder_area", p.rudder_area, 0.0, 500.0);
  prop.read("rudder_lift_slope", p.rudder_lift_slope, 0.0, 10.0);
  prop.read("rudder_drag_min", p.rudder_drag_min, 0.0, 2.0);
  prop.read("rudder_drag_max", p.rudder_drag_max, 0.0, 5.0);
  prop.read("rudder_inflow_factor", p.rudder_inflow_factor, 0.0, 2.0);
  prop.read("pitch_offset", p.pitch_offset, -0.5, 0.5);
  prop.finish();

  if (root.has("seakeeping")) {
    TomlTable sk = root.table("seakeeping");
    SeakeepingParams& k = v.seakeeping;
    k.present = true;
    sk.require("roll_inertia");
    sk.require("gm_transverse");
    sk.read("roll_inertia", k.roll_inertia, 1.0, 1e15);
    sk.read("pitch_inertia", k.pitch_inertia, 0.0, 1e15);
    sk.read("added_inertia_roll", k.added_inertia_roll, 0.0, 10.0);
    sk.read("added_inertia_pitch", k.added_inertia_pitch, 0.0, 10.0);
    sk.read("gm_transverse", k.gm_transverse, 1e-3, 100.0);
    sk.read("roll_damping_ratio", k.roll_damping_ratio, 0.0, 2.0);
    sk.read("roll_drag_coefficient", k.roll_drag_coefficient, 0.0, 10.0);
    sk.read("shaft_depth", k.shaft_depth, -50.0, 50.0);
    sk.read("wind_centre_height", k.wind_centre_height, -50.0, 100.0);
    sk.finish();
  }
  if (root.has("model_uncertainty")) read_model_uncertainty(root, v);
  TomlTable gnss = root.table("gnss");
  gnss.read_vec3("lever_arm", v.gnss.lever_arm_b);
  if (gnss.has("origin")) {
    Vec3 origin;
    gnss.read_vec3("origin", origin);
    if (std::abs(origin.x()) > 90.0) gnss.fail("origin", "latitude must be within ±90°");
    if (std::abs(origin.y()) > 180.0) gnss.fail("origin", "longitude must be within ±180°");
    v.gnss.has_origin = true;
    v.gnss.origin_lat_deg = origin.x();
    v.gnss.origin_lon_deg = origin.y();
    v.gnss.origin_alt = origin.z();
  }
  gnss.finish();
}

namespace {

// [speed_log] (optional): the log's file and its transducer's lever arm (required in the table).
void read_speed_log(TomlTable& root, VesselParams& v) {
  if (!root.has("speed_log")) return;
  TomlTable t = root.table("speed_log");
  SpeedLogMount m;
  m.present = true;
  std::string file = m.file.generic_string();
  t.require("lever_arm");
  t.read("file", file);
  if (file.empty()) t.fail("file", "must not be empty");
  m.file = file;
  t.read_vec3("lever_arm", m.lever_arm_b);
  t.finish();
  v.speed_log = m;
}

// [limits] (optional): the plausibility limits; keys present override the defaults.
void read_limits(TomlTable& root, VesselParams& v) {
  TomlTable t = root.table("limits");
  SensorLimits& l = v.limits;
  t.read("accel_range", l.accel_range, 1e-3, 1e5);
  t.read("angular_rate_max", l.angular_rate_max, 1e-3, 1e4);
  t.read("rpm_max", l.rpm_max, 1e-3, 1e6);
  t.read("pitch_ratio_max", l.pitch_ratio_max, 1e-3, 100.0);
  t.read("rudder_max_deg", l.rudder_max_deg, 1e-3, 180.0);
  t.read("wind_speed_max", l.wind_speed_max, 1e-3, 1e3);
  t.read("altitude_max", l.altitude_max, 1e-3, 1e6);
  t.read("hdop_max", l.hdop_max, 0.1, 100.0);
  t.read("water_speed_max", l.water_speed_max, 1e-3, 1e3);
  t.read("heading_min_deg", l.heading_min_deg, -360.0, 360.0);
  t.read("heading_max_deg", l.heading_max_deg, -360.0, 720.0);
  if (l.heading_max_deg <= l.heading_min_deg)
    t.fail("heading_max_deg", "must be above heading_min_deg");
  t.read("gnss_timeout", l.gnss_timeout, 1e-3, 1e6);
  t.read("heading_timeout", l.heading_timeout, 1e-3, 1e6);
  t.read("wind_timeout", l.wind_timeout, 1e-3, 1e6);
  t.read("propulsion_timeout", l.propulsion_timeout, 1e-3, 1e6);
  t.finish();
}

void read_vessel(TomlTable& root, VesselParams& v) {
  read_vessel_model(root, v);
  root.require("imu");
  read_imu_layout(root, v);
  read_speed_log(root, v);
  read_limits(root, v);
  root.finish();
}

}  // namespace

void read_imu_layout(TomlTable& root, VesselParams& v) {
  v.imus.clear();
  for (TomlTable& t : root.array_of_tables("imu")) {
    ImuMount m;
    std::string file;
    t.require("file");
    t.require("lever_arm");
    t.read("file", file);
    if (file.empty()) t.fail("file", "must not be empty");
    m.file = file;
    t.read_vec3("lever_arm", m.lever_arm_b);
    Vec3 install_deg = Vec3::Zero();
    t.read_vec3("installation", install_deg);
    m.installation = install_deg * kDegToRad;
    t.finish();
    v.imus.push_back(m);
  }
  if (v.imus.size() < 3) {
    root.fail("imu", fmt::format("{} IMU(s) given, at least 3 are needed", v.imus.size()));
  }
}

VesselParams parse_vessel_toml_string(std::string_view text, const std::string& source_name) {
  const toml::table doc = parse_toml_text(text, source_name);
  TomlTable root(doc, source_name, "");
  VesselParams v;
  read_vessel(root, v);
  return v;
}

VesselParams parse_vessel_toml(const std::filesystem::path& file) {
  const toml::table doc = parse_toml_file(file.string());
  TomlTable root(doc, file.string(), "");
  VesselParams v;
  read_vessel(root, v);
  return v;
}

std::string vessel_to_toml(const VesselParams& v) {
  std::string s;
  auto out = std::back_inserter(s);
  fmt::format_to(out,
                 "# iceload vessel description (SI; angles in degrees). Schema: README.md\n\n");
  fmt::format_to(out, "[environment]\ngravity = {}\nwater_density = {}\nair_density = {}\n",
                 v.env.gravity, v.env.water_density, v.env.air_density);
  fmt::format_to(out, "water_viscosity = {}\n\n", v.env.water_viscosity);
  const ShipParticulars& sh = v.ship;
  fmt::format_to(out, "[ship]\nname = {}\nmass = {}\nlength_overall = {}\n", toml_quoted(sh.name),
                 sh.mass, sh.length_overall);
  fmt::format_to(out, "length_waterline = {}\nbeam = {}\ndraught = {}\n", sh.length_waterline,
                 sh.beam, sh.draught);
  fmt::format_to(out, "added_mass_surge = {}\nadded_mass_sway = {}\n", sh.added_mass_surge,
                 sh.added_mass_sway);
  fmt::format_to(out, "yaw_radius_of_gyration = {}\nadded_inertia_yaw = {}\n\n",
                 sh.yaw_radius_of_gyration, sh.added_inertia_yaw);
  const HydroParams& h = v.hydro;
  fmt::format_to(out, "[hydrodynamics]\nwetted_surface = {}\nform_factor = {}\n", h.wetted_surface,
                 h.form_factor);
  if (h.wave_resistance != 0.0)
    fmt::format_to(out, "wave_resistance_coefficient = {}\n", h.wave_resistance);
  fmt::format_to(out, "lateral_area = {}\ncrossflow_drag = {}\nyaw_drag = {}\n", h.lateral_area,
                 h.crossflow_drag, h.yaw_drag);
  fmt::format_to(out, "surge_time_constant = {}\nsway_time_constant = {}\n", h.surge_time_constant,
                 h.sway_time_constant);
  fmt::format_to(out, "yaw_time_constant = {}\nmin_reynolds = {}\n\n", h.yaw_time_constant,
                 h.min_reynolds);
  const WindParams& w = v.wind;
  fmt::format_to(out, "[wind]\narea_x = {}\narea_y = {}\ncx = {}\ncy = {}\ncn = {}\n\n", w.area_x,
                 w.area_y, w.cx, w.cy, w.cn);
  const PropulsionParams& p = v.propulsion;
  fmt::format_to(out, "[propulsion]\ndiameter = {}\nblades = {}\narea_ratio = {}\n", p.diameter,
                 p.blades, p.area_ratio);
  fmt::format_to(out, "wake_fraction = {}\nthrust_deduction = {}\nshaft_y = {}\n", p.wake_fraction,
                 p.thrust_deduction, p.shaft_y);
  fmt::format_to(out, "rudder_x = {}\nrudder_area = {}\nrudder_lift_slope = {}\n", p.rudder_x,
                 p.rudder_area, p.rudder_lift_slope);
  fmt::format_to(out, "rudder_drag_min = {}\nrudder_drag_max = {}\nrudder_inflow_factor = {}\n",
                 p.rudder_drag_min, p.rudder_drag_max, p.rudder_inflow_factor);
  if (p.pitch_offset != 0.0) fmt::format_to(out, "pitch_offset = {}\n", p.pitch_offset);
  fmt::format_to(out, "\n");
  const Vec3& g = v.gnss.lever_arm_b;
  if (v.seakeeping.present) {
    const SeakeepingParams& k = v.seakeeping;
    fmt::format_to(out,
                   "[seakeeping]\nroll_inertia = {}\npitch_inertia = {}\nadded_inertia_roll = {}\n"
                   "added_inertia_pitch = {}\ngm_transverse = {}\nroll_damping_ratio = {}\n"
                   "roll_drag_coefficient = {}\nshaft_depth = {}\nwind_centre_height = {}\n\n",
                   k.roll_inertia, k.pitch_inertia, k.added_inertia_roll, k.added_inertia_pitch,
                   k.gm_transverse, k.roll_damping_ratio, k.roll_drag_coefficient, k.shaft_depth,
                   k.wind_centre_height);
  }
  if (v.model_uncertainty.present) {
    const ModelUncertainty& u = v.model_uncertainty;
    const auto n = u.covariance.rows();
    fmt::format_to(out, "[model_uncertainty]\nsource = {}\nparameters = [", toml_quoted(u.source));
    for (Eigen::Index i = 0; i < n; ++i)
      fmt::format_to(out, "{}{}", i ? ", " : "", toml_quoted(u.names[static_cast<size_t>(i)]));
    fmt::format_to(out, "]\nsigma = [");
    const Eigen::VectorXd sd = u.covariance.diagonal().cwiseSqrt();
    for (Eigen::Index i = 0; i < n; ++i)
      fmt::format_to(out, "{}{}", i ? ", " : "", sd(i));
    fmt::format_to(out, "]\n# correlation matrix, row by row\ncorrelation = [");
    for (Eigen::Index i = 0; i < n; ++i) {
      fmt::format_to(out, "\n ");
      for (Eigen::Index j = 0; j < n; ++j) {
        const double r = i == j                       ? 1.0
                         : sd(i) > 0.0 && sd(j) > 0.0 ? u.covariance(i, j) / (sd(i) * sd(j))
                                                      : 0.0;
        fmt::format_to(out, " {:.6f},", std::clamp(r, -1.0, 1.0));
      }
    }
    fmt::format_to(out, "\n]\n\n");
  }
  fmt::format_to(out, "[gnss]\nlever_arm = [{}, {}, {}]\n", g.x(), g.y(), g.z());
  if (v.gnss.has_origin) {
    fmt::format_to(out, "origin = [{}, {}, {}]\n", v.gnss.origin_lat_deg, v.gnss.origin_lon_deg,
                   v.gnss.origin_alt);
  }
  {
    const SensorLimits& l = v.limits;
    fmt::format_to(out,
                   "\n[limits]\naccel_range = {}\nangular_rate_max = {}\nrpm_max = {}\n"
                   "pitch_ratio_max = {}\nrudder_max_deg = {}\nwind_speed_max = {}\n"
                   "altitude_max = {}\nhdop_max = {}\nwater_speed_max = {}\nheading_min_deg = {}\n"
                   "heading_max_deg = {}\ngnss_timeout = {}\nheading_timeout = {}\n"
                   "wind_timeout = {}\npropulsion_timeout = {}\n",
                   l.accel_range, l.angular_rate_max, l.rpm_max, l.pitch_ratio_max,
                   l.rudder_max_deg, l.wind_speed_max, l.altitude_max, l.hdop_max,
                   l.water_speed_max, l.heading_min_deg, l.heading_max_deg, l.gnss_timeout,
                   l.heading_timeout, l.wind_timeout, l.propulsion_timeout);
  }
  if (v.speed_log.present) {
    const SpeedLogMount& m = v.speed_log;
    fmt::format_to(out, "\n[speed_log]\nfile = {}\nlever_arm = [{}, {}, {}]\n",
                   toml_quoted(m.file.generic_string()), m.lever_arm_b.x(), m.lever_arm_b.y(),
                   m.lever_arm_b.z());
  }
  for (const ImuMount& m : v.imus) {
    const Vec3 a = m.installation * kRadToDeg;
    fmt::format_to(out, "\n[[imu]]\nfile = {}\nlever_arm = [{}, {}, {}]\n",
                   toml_quoted(m.file.generic_string()), m.lever_arm_b.x(), m.lever_arm_b.y(),
                   m.lever_arm_b.z());
    fmt::format_to(out, "installation = [{:.12g}, {:.12g}, {:.12g}]\n", a.x(), a.y(), a.z());
  }
  return s;
}

}  // namespace iceload
