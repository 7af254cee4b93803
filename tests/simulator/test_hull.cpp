// Hull geometry and hydrostatics: the mesh, its displacement and the free-floating hull's
// equilibrium and natural periods.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "iceload/simulator/hull.hpp"
#include "sim_support.hpp"

namespace iceload::sim {
namespace {

TEST(Hull, MeshIsClosedAndOutward) {
  const HullMesh mesh = make_hull_mesh(oden_vessel(), HullParams{});
  // Every directed edge must meet its reverse exactly once: a closed, consistently oriented mesh.
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k)
      ++edges[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1) << e.first << "-" << e.second;
    EXPECT_EQ(edges.count({e.second, e.first}), 1u) << e.first << "-" << e.second;
  }
  double vol6 = 0.0;
  for (const auto& t : mesh.triangles) {
    vol6 += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  EXPECT_GT(vol6, 0.0);
  double xmin = 1e9, xmax = -1e9;
  for (const Vec3& p : mesh.vertices)
    xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
  EXPECT_NEAR(xmax - xmin, 107.75, 1e-9);  // L_oa, by construction
}

TEST(Hull, DisplacementAndBuoyancyAtDesignDraught) {
  const VesselParams v = oden_vessel();
  const HullMesh mesh = make_hull_mesh(v, HullParams{});
  const Hydrostatics hs = hydrostatics(mesh);
  // The fullness is bisected to 60 iterations: volume matches to round-off.
  EXPECT_NEAR(hs.volume, v.ship.mass / v.env.water_density, 1e-6);
  // CO above the centre of buoyancy: no trimming moment; mirror-symmetric mesh: no heel.
  EXPECT_NEAR(hs.centre_of_buoyancy.x(), 0.0, 1e-9);
  EXPECT_NEAR(hs.centre_of_buoyancy.y(), 0.0, 1e-12);
  // Pressure integration (the simulator's restoring load) agrees with the volume integral.
  const Vec6 tau =
      pressure_load(mesh, Vec3::Zero(), Mat3::Identity(), v.env.water_density, v.env.gravity);
  const double W = v.ship.mass * v.env.gravity;
  EXPECT_NEAR(tau[2], -W, 1e-9 * W);
  EXPECT_NEAR(tau[0], 0.0, 1e-9 * W);
  EXPECT_NEAR(tau[3], 0.0, 1e-9 * W);  // N m: an arm of 1e-9 m
  EXPECT_NEAR(tau[4], 0.0, 1e-9 * W);
  // Plausible Oden figures (not asserted tighter: the lines are an assumption).
  EXPECT_GT(hs.gm_transverse, 2.0);
  EXPECT_LT(hs.gm_transverse, 10.0);
  EXPECT_GT(hs.waterplane_area, 0.6 * 94.0 * 31.2);
}

TEST(Hull, PressureLoadMatchesWaterplaneStiffness) {
  // Heave stiffness from the pressure load equals ρ g A_wp (analytic for a wall-sided waterline
  // band; the flare makes the band non-wall-sided, so a 1 cm step is used: relative 1e-3).
  const VesselParams v = oden_vessel();
  const HullMesh mesh = make_hull_mesh(v, HullParams{});
  const Hydrostatics hs = hydrostatics(mesh);
  const double rho = v.env.water_density, g = v.env.gravity, dz = 0.005;
  const double kz = -(pressure_load(mesh, Vec3(0, 0, dz), Mat3::Identity(), rho, g)[2] -
                      pressure_load(mesh, Vec3(0, 0, -dz), Mat3::Identity(), rho, g)[2]) /
                    (2 * dz);
  EXPECT_NEAR(kz, rho * g * hs.waterplane_area, 1e-3 * kz);
  // Roll stiffness ρ g ∇ GM_T (small angle; second order in the angle).
  const double a = 1e-3;
  const double K = pressure_load(mesh, Vec3::Zero(), rot_x(a), rho, g)[3];
  EXPECT_NEAR(-K / a, rho * g * hs.volume * hs.gm_transverse, 2e-3 * std::abs(K / a));
}

TEST(Hull, FloatsLevelAtDesignDraught) {
  SimOptions o = test::calm_options(0.0);
  o.run.initial_depth = -0.3;  // released 30 cm high (heave excites pitch: x_F ≠ 0)
  World w(o);
  for (int k = 0; k < 6000; ++k)
    w.step();  // 60 s: ≥ 6 heave and roll periods with damping
  // ±1 cm (the tolerance); angles within 0.01° after the transient decays.
  EXPECT_NEAR(w.hull().p_n.z(), 0.0, 0.01);
  EXPECT_NEAR(w.hull().euler.x(), 0.0, 0.01 * kDegToRad);
  EXPECT_NEAR(w.hull().euler.y(), 0.0, 0.01 * kDegToRad);
}

// Period of a free oscillation from upward zero crossings of x(t) − x_eq.
double measured_period(World& w, int dof, int steps) {
  std::vector<double> crossings;
  auto value = [&] { return dof == 0 ? w.hull().p_n.z() : w.hull().euler[dof - 1]; };
  double prev = value();
  for (int k = 0; k < steps; ++k) {
    w.step();
    const double x = value();
    if (prev < 0.0 && x >= 0.0) crossings.push_back(w.time() - w.dt() * x / (x - prev));
    prev = x;
  }
  if (crossings.size() < 3) return 0.0;
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(Hull, NaturalPeriodsMatchAnalytic) {
  // Undamped small oscillations: T = 2π √((M + A)/C).
  const test::NaturalPeriods T = test::natural_periods(oden_vessel(), HullParams{});
  const double T_heave = T.heave, T_roll = T.roll, T_pitch = T.pitch;
  SimOptions o = test::calm_options(0.0);
  o.hull.heave_damping_ratio = o.hull.roll_damping_ratio = o.hull.pitch_damping_ratio = 0.0;
  o.hull.heave_drag_coefficient = o.hull.roll_drag_coefficient = 0.0;
  {
    SimOptions oh = o;
    oh.run.initial_depth = 0.05;
    World w(oh);
    EXPECT_NEAR(measured_period(w, 0, 4000), T_heave, 0.05 * T_heave);  // the 5 %
  }
  {
    SimOptions orl = o;
    orl.run.initial_roll = 1.0 * kDegToRad;
    World w(orl);
    EXPECT_NEAR(measured_period(w, 1, 5000), T_roll, 0.05 * T_roll);
  }
  {
    SimOptions op = o;
    op.run.initial_pitch = 0.1 * kDegToRad;
    World w(op);
    EXPECT_NEAR(measured_period(w, 2, 4000), T_pitch, 0.05 * T_pitch);
  }
  RecordProperty("T_heave", std::to_string(T_heave));
  RecordProperty("T_roll", std::to_string(T_roll));
  RecordProperty("T_pitch", std::to_string(T_pitch));
}

}  // namespace
}  // namespace iceload::sim
