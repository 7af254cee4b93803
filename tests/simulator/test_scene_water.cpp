// The scene's water grid (RUN/scene/water.csv, docs/render.md) as the simulator records it: in a
// run with waves, the World's seaway at every grid point at the frame's time, on a grid about CO;
// in calm water no water file at all.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "iceload/rundir/scene.hpp"
#include "iceload/simulator/run.hpp"
#include "sim_support.hpp"

namespace iceload::sim {
namespace {

namespace fs = std::filesystem;

SimOptions scene_options(bool waves) {
  SimOptions o = test::calm_options(6.0);
  o.run.duration = 2.0;
  o.run.scene_rate = 1.0;  // frames at 0.01 s and 1.01 s
  o.waves.enabled = waves;
  o.waves.sea.hs = 2.0;
  o.waves.sea.tp = 9.0;
  o.waves.sea.direction = 30.0 * kDegToRad;
  o.waves.sea.spreading = 4.0;  // short-crested: η varies along both axes of the grid
  return o;
}

TEST(SceneWater, WavesRunRecordsTheSeawayOnTheGrid) {
  const SimOptions o = scene_options(true);
  const fs::path dir = test::temp_dir("waves");
  run_simulation(o, dir);
  const rundir::SceneRecording s = rundir::read_scene(dir / "scene");
  ASSERT_GE(s.frames.size(), 2u);
  // The same options give the same seaway (drawn once from the wave seed).
  const World world(o);
  const Seaway* sea = world.seaway();
  ASSERT_NE(sea, nullptr);
  for (const rundir::SceneFrame& f : s.frames) {
    const rundir::WaterGrid& g = f.water;
    ASSERT_FALSE(g.empty()) << f.t;
    EXPECT_EQ(g.rows, 131);
    EXPECT_EQ(g.cols, 131);
    EXPECT_EQ(g.spacing, 4.0);
    // centred on CO rounded to the 4 m lattice: ±260 m about a point within 2 m of CO
    const Vec2 centre = g.point(65, 65);
    EXPECT_LE(std::abs(centre.x() - f.p_n.x()), 2.0) << f.t;
    EXPECT_LE(std::abs(centre.y() - f.p_n.y()), 2.0) << f.t;
    EXPECT_EQ(std::remainder(centre.x(), 4.0), 0.0);
    EXPECT_EQ(std::remainder(centre.y(), 4.0), 0.0);
    EXPECT_NEAR((g.point(130, 130) - g.point(0, 0)).x(), 520.0, 1e-9);
    double worst = 0.0, largest = 0.0;
    for (int i = 0; i < g.rows; ++i) {
      for (int j = 0; j < g.cols; ++j) {
        const double want = sea->elevation(g.point(i, j), f.t);
        worst = std::max(worst, std::abs(g.at(i, j) - want));
        largest = std::max(largest, std::abs(want));
      }
    }
    // written to the millimetre
    EXPECT_LE(worst, 0.5e-3 + 1e-9) << f.t;
    EXPECT_GT(largest, 1.0) << f.t;  // H_s 2 m over half a kilometre: a real sea
  }
  // The frames are a second apart: the sea has moved.
  EXPECT_NE(s.frames[0].water.eta, s.frames[1].water.eta);
  fs::remove_all(dir);
}

TEST(SceneWater, CalmRunHasNoWaterFile) {
  const fs::path dir = test::temp_dir("calm");
  run_simulation(scene_options(false), dir);
  EXPECT_TRUE(fs::exists(dir / "scene" / "hull_poses.csv"));
  EXPECT_FALSE(fs::exists(dir / "scene" / "water.csv"));
  const World world(scene_options(false));
  EXPECT_EQ(world.seaway(), nullptr);
  for (const rundir::SceneFrame& f : rundir::read_scene(dir / "scene").frames)
    EXPECT_TRUE(f.water.empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace iceload::sim
