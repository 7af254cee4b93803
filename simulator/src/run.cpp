#include "iceload/simulator/run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <optional>
#include <set>

#include "iceload/estimator/toml_reader.hpp"
#include "iceload/rundir/atomic.hpp"
#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/scene.hpp"
#include "iceload/simulator/hull.hpp"
#include "iceload/simulator/random.hpp"
#include "ship_physics.hpp"

namespace iceload::sim {

namespace {

std::string mounting_toml(const SimOptions& o, const std::vector<Vec3>& mounting) {
  std::string s =
      "# True IMU mounting (installation + misalignment), degrees; vessel.toml has the nominal.\n";
  for (size_t i = 0; i < mounting.size(); ++i) {
    const Vec3 a = mounting[i] * kRadToDeg;
    const Vec3 m = (mounting[i] - o.vessel.imus[i].installation) * kRadToDeg;
    s += fmt::format("\n[[imu]]\nfile = {}\ninstallation = [{}, {}, {}]\n",
                     toml_quoted(o.vessel.imus[i].file.generic_string()), a.x(), a.y(), a.z());
    s += fmt::format("misalignment = [{}, {}, {}]\n", m.x(), m.y(), m.z());
  }
  return s;
}

// The scene's water surface (rundir/scene.hpp, docs/render.md): η on a north/east grid 4 m apart
// (31 points to the 126 m wavelength of a 9 s swell), ±260 m about CO snapped to the grid's
// lattice (so the points stay fixed on the sea from frame to frame): 131 × 131 points, enough
// for the report's plan view (±1.1 L by ±1.96 L, 242 m at worst for Oden) and side view (water up
// to 248 m beyond CO) at any heading.
constexpr double kSceneWaterSpacing = 4.0;  // m
constexpr int kSceneWaterHalf = 65;         // points either side of the centre

rundir::WaterGrid scene_water(const Seaway& sea, const Vec3& co_n, double t) {
  rundir::WaterGrid g;
  g.spacing = kSceneWaterSpacing;
  g.rows = g.cols = 2 * kSceneWaterHalf + 1;
  const Vec2 centre = (co_n.head<2>() / g.spacing).array().round() * g.spacing;
  g.origin_ne = centre - double(kSceneWaterHalf) * g.spacing * Vec2::Ones();
  g.eta.resize(size_t(g.rows) * size_t(g.cols));
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j)
      g.eta[size_t(i) * size_t(g.cols) + size_t(j)] = sea.elevation(g.point(i, j), t);
  }
  return g;
}

}  // namespace

VesselParams told_vessel(const SimOptions& o) {
  VesselParams v = o.vessel;
  // The speed log is the simulator's sensor ([sensors]): told where it is when it logs.
  v.speed_log = SpeedLogMount{};
  if (o.sensors.speed_log) {
    v.speed_log.present = true;
    v.speed_log.file = rundir::kSpeedLogFile;
    v.speed_log.lever_arm_b = o.sensors.speed_log_lever_arm_b;
  }
  const MassProperties mp = mass_properties(v, o.hull);
  const Hydrostatics hs = hydrostatics(make_hull_mesh(v, o.hull));
  SeakeepingParams& k = v.seakeeping;
  k.present = true;
  k.gm_transverse = hs.gm_transverse;  // the stability booklet's GM_T (the hull's own)
  k.shaft_depth = o.hull.shaft_depth;  // geometry of the drawings
  k.wind_centre_height = o.hull.wind_centre_height;
  if (o.truth.model == TruthModel::estimator) {
    // The roll model of the hull as simulated: its mass properties and damping.
    k.roll_inertia = mp.inertia.x();
    k.pitch_inertia = mp.inertia.y();
    k.added_inertia_roll = o.hull.added_inertia_roll;
    k.added_inertia_pitch = o.hull.added_inertia_pitch;
    k.roll_damping_ratio = o.hull.roll_damping_ratio;
    k.roll_drag_coefficient = o.hull.roll_drag_coefficient;
  } else {
    // What an operator has: the roll period of the IMO IS Code 2008 (Part A, 2.3.4),
    // T = 2 C B / √GM, C = 0.373 + 0.023 B/d − 0.043 L_wl/100, for the roll inertia with added
    // inertia, I (1 + a) = m g GM (T / 2π)² = m (C B)² g / π², split with a nominal a = 0.2;
    // pitch k_yy = 0.25 L_oa with a nominal A55 = I_yy; a nominal linear roll damping of 10 % of
    // critical and no quadratic term (docs/scenarios.md, "What the estimator is told").
    const ShipParticulars& s = v.ship;
    const double C = 0.373 + 0.023 * s.beam / s.draught - 0.043 * s.length_waterline / 100.0;
    const double roll_total = s.mass * (C * s.beam) * (C * s.beam) * v.env.gravity / (kPi * kPi);
    k.added_inertia_roll = 0.2;
    k.roll_inertia = roll_total / (1.0 + k.added_inertia_roll);
    const double kyy = 0.25 * s.length_overall;
    k.pitch_inertia = s.mass * kyy * kyy;
    k.added_inertia_pitch = 1.0;
    k.roll_damping_ratio = 0.10;
    k.roll_drag_coefficient = 0.0;
    // The surveyed lever arms: the true ones plus the survey's error (stream 7 of the seed).
    Rng survey(stream_seed(o.run.seed, 7));
    const double sd = o.truth.survey_sigma;
    auto surveyed = [&](Vec3& l) {
      for (int i = 0; i < 3; ++i)
        l[i] += sd * survey.normal();
    };
    for (ImuMount& m : v.imus)
      surveyed(m.lever_arm_b);
    surveyed(v.gnss.lever_arm_b);
    if (v.speed_log.present) surveyed(v.speed_log.lever_arm_b);  // after the others' draws
  }
  v.gnss.has_origin = true;
  v.gnss.origin_lat_deg = o.sensors.origin_lat;
  v.gnss.origin_lon_deg = o.sensors.origin_lon;
  v.gnss.origin_alt = o.sensors.origin_alt;
  return v;
}

VesselParams true_vessel(const SimOptions& o) {
  SimOptions shared = o;
  shared.truth.model = TruthModel::estimator;  // no survey error, the hull's own roll model
  return told_vessel(shared);
}

RunSummary run_simulation(const SimOptions& o, const std::filesystem::path& dir,
                          const ProgressFn& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  World world(o);  // validates before anything is written
  std::filesystem::create_directories(dir / rundir::kSensorsDir);
  std::filesystem::create_directories(dir / rundir::kTruthDir);
  const std::string comment = fmt::format("iceload simulate, seed {}", o.run.seed);
  // The injected faults, each noted in the file it changes (the scenario's [faults] syntax).
  const std::vector<FaultNote> faults = describe_faults(o.sensors.faults);
  auto noted = [&](FaultLog log, int imu_index) {
    std::string c = comment;
    for (const FaultNote& f : faults) {
      if (f.log == log && f.imu == imu_index) c += "\nfault injected: " + f.text;
    }
    return c;
  };

  std::vector<std::unique_ptr<CsvWriter>> imu;
  for (size_t i = 0; i < o.vessel.imus.size(); ++i) {
    const ImuMount& m = o.vessel.imus[i];
    std::filesystem::create_directories((dir / m.file).parent_path());
    imu.push_back(std::make_unique<CsvWriter>(dir / m.file, rundir::imu_columns(),
                                              noted(FaultLog::imu, static_cast<int>(i))));
  }
  std::vector<std::string> gnss_columns = rundir::gnss_columns();
  for (const std::string& c : rundir::gnss_quality_columns())
    gnss_columns.push_back(c);
  CsvWriter gnss(dir / rundir::kGnssFile, gnss_columns, noted(FaultLog::gnss, -1));
  CsvWriter heading(dir / rundir::kHeadingFile, rundir::heading_columns(),
                    noted(FaultLog::heading, -1));
  CsvWriter wind(dir / rundir::kWindFile, rundir::wind_columns(), comment);
  std::vector<std::string> prop_columns = rundir::propulsion_columns();
  const bool shafts_logged = o.truth.model == TruthModel::independent;
  if (shafts_logged) {
    for (const std::string& c : rundir::propulsion_shaft_columns())
      prop_columns.push_back(c);
  }
  CsvWriter prop(dir / rundir::kPropulsionFile, prop_columns, noted(FaultLog::propulsion, -1));
  std::optional<CsvWriter> speed_log;  // only when the ship has one
  if (o.sensors.speed_log) {
    speed_log.emplace(dir / rundir::kSpeedLogFile, rundir::speed_log_columns(), comment);
  }
  // The truth rows are World::Samples' motion and loads, in the columns' order (checked by
  // tests/simulator/test_truth_columns.cpp against motion_columns() and load_columns()).
  CsvWriter motion(dir / rundir::kTruthMotionFile, rundir::truth_motion_columns(), comment);
  std::vector<std::string> load_columns = rundir::truth_load_columns();
  if (shafts_logged) {
    for (const std::string& c : rundir::truth_rudder_columns())
      load_columns.push_back(c);
  }
  const bool waves_logged = o.waves.enabled;
  if (waves_logged) {
    for (const std::string& c : rundir::truth_wave_columns())
      load_columns.push_back(c);
  }
  CsvWriter loads(dir / rundir::kTruthLoadsFile, load_columns, comment);

  RunSummary sum;
  const long steps = std::lround(o.run.duration * o.run.physics_rate);
  const long progress_every = std::max(1L, std::lround(o.run.physics_rate));
  std::array<double, 48> row{};  // the widest: t, 37 loads, 3 rudder and 6 wave columns
  long truth_rows = 0;
  // The scene for the report (rundir/scene.hpp), at its own rate.
  std::optional<rundir::SceneRecorder> scene;
  std::set<int> declared;
  if (o.run.scene_rate > 0.0) {
    scene.emplace(dir, 1.0 / o.run.scene_rate);
    scene->set_hull(world.mesh().vertices, world.mesh().triangles);
  }
  for (long n = 0; n < steps; ++n) {
    world.step();
    if (scene && scene->frame_due(world.time())) {
      const HullState& h = world.hull();
      scene->begin_frame(world.time(), h.p_n, h.euler);
      world.for_each_floe([&](const World::FloeView& f) {
        if (declared.insert(f.id).second) scene->add_floe(f.id, *f.polygon_f, f.thickness);
        scene->floe(f.id, f.c_n, f.q_nf, f.in_contact);
      });
      if (const Seaway* sea = world.seaway()) scene->water(scene_water(*sea, h.p_n, world.time()));
    }
    const Samples& s = world.samples();
    const double t = world.time();
    row[0] = t;
    if (s.imu_due) {
      for (size_t i = 0; i < s.imu.size(); ++i) {
        std::copy(s.imu[i].begin(), s.imu[i].end(), row.begin() + 1);
        imu[i]->row(std::span<const double>(row.data(), 7));
      }
    }
    if (s.gnss_due) {
      std::copy(s.gnss.begin(), s.gnss.end(), row.begin() + 1);
      row[4] = s.gnss_fix_quality;
      row[5] = s.gnss_hdop;
      gnss.row(std::span<const double>(row.data(), 6));
    }
    if (s.heading_due) {
      row[1] = s.heading;
      heading.row(std::span<const double>(row.data(), 2));
    }
    if (s.wind_due) {
      std::copy(s.wind.begin(), s.wind.end(), row.begin() + 1);
      wind.row(std::span<const double>(row.data(), 3));
    }
    if (s.propulsion_due) {
      std::copy(s.propulsion.begin(), s.propulsion.end(), row.begin() + 1);
      std::copy(s.shaft.begin(), s.shaft.end(), row.begin() + 7);
      prop.row(std::span<const double>(row.data(), shafts_logged ? 11 : 7));
    }
    if (s.speed_log_due && speed_log) {
      std::copy(s.speed_log.begin(), s.speed_log.end(), row.begin() + 1);
      speed_log->row(std::span<const double>(row.data(), 3));
    }
    if (s.truth_due) {
      std::copy(s.motion.begin(), s.motion.end(), row.begin() + 1);
      motion.row(std::span<const double>(row.data(), 1 + s.motion.size()));
      std::copy(s.loads.begin(), s.loads.end(), row.begin() + 1);
      size_t width = 1 + s.loads.size();
      if (shafts_logged) {
        std::copy(s.rudder.begin(), s.rudder.end(), row.begin() + static_cast<long>(width));
        width += s.rudder.size();
      }
      if (waves_logged) {
        std::copy(s.wave.begin(), s.wave.end(), row.begin() + static_cast<long>(width));
        width += s.wave.size();
      }
      loads.row(std::span<const double>(row.data(), width));
      for (int d = 0; d < 6; ++d) {
        sum.mean_ice[d] += s.loads[d];
        sum.mean_hydro[d] += s.loads[6 + d];
        sum.mean_prop[d] += s.loads[12 + d];
        sum.mean_wind[d] += s.loads[18 + d];
      }
      sum.mean_speed += s.motion[6];
      ++truth_rows;
    }
    if ((n + 1) % progress_every == 0) {
      sum.max_active_floes = std::max(sum.max_active_floes, world.field_stats().active_floes);
      if (progress) progress(t, o.run.duration);
    }
  }
  if (truth_rows > 0) {
    const double inv = 1.0 / static_cast<double>(truth_rows);
    sum.mean_ice *= inv, sum.mean_hydro *= inv, sum.mean_prop *= inv, sum.mean_wind *= inv;
    sum.mean_speed *= inv;
  }
  rundir::AtomicFile vessel(dir / rundir::kVesselFile);
  vessel.write(vessel_to_toml(told_vessel(o)));
  rundir::AtomicFile mounting(dir / rundir::kImuMountingFile);
  mounting.write(mounting_toml(o, world.imu_mounting()));
  // The truth's own description beside the truth: the ship as built and, with the independent
  // truth, the physics it obeys.
  rundir::AtomicFile truth_vessel(dir / rundir::kTruthVesselFile);
  std::optional<rundir::AtomicFile> truth_ship;
  if (o.truth.model == TruthModel::independent) {
    truth_vessel.write(
        "# The simulated ship as built: particulars, mass properties, lever arms as mounted. Its\n"
        "# [hydrodynamics], [wind] and [propulsion] coefficients are the told nominal ones; the\n"
        "# physics the truth obeys is truth/ship.toml.\n");
    truth_ship.emplace(dir / rundir::kTruthShipFile);
    truth_ship->write(ship_physics_toml(make_ship_physics(o, world.mesh()), o.truth));
  }
  truth_vessel.write(vessel_to_toml(true_vessel(o)));
  if (scene) scene->commit();
  for (auto& w : imu)
    w->commit();
  gnss.commit();
  heading.commit();
  wind.commit();
  prop.commit();
  if (speed_log) speed_log->commit();
  motion.commit();
  loads.commit();
  vessel.commit();
  mounting.commit();
  truth_vessel.commit();
  if (truth_ship) truth_ship->commit();
  sum.simulated = world.time();
  sum.steps = steps;
  sum.field = world.field_stats();
  sum.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return sum;
}

}  // namespace iceload::sim
