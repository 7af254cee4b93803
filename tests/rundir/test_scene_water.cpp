// The scene recording's water grid (RUN/scene/water.csv, rundir/scene.hpp): written only when a
// frame has one, read back to the millimetre, and a malformed file refused naming file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "iceload/rundir/error.hpp"
#include "iceload/rundir/scene.hpp"
#include "rundir/temp_dir.hpp"

namespace iceload::rundir {
namespace {

namespace fs = std::filesystem;

// A small closed hull (a tetrahedron): the recorder needs one.
void set_tetrahedron(SceneRecorder& rec) {
  const std::vector<Eigen::Vector3d> v{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<std::array<int, 3>> t{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  rec.set_hull(v, t);
}

// A 5 × 7 grid 4 m apart from (n0, e0), η = a cos(k n − ω t) + b sin(k e) + 1e-4 (j + 1)
// (the last term below the file's millimetre: the written value is η rounded).
WaterGrid grid_at(double t, double n0, double e0) {
  WaterGrid g;
  g.origin_ne = {n0, e0};
  g.spacing = 4.0;
  g.rows = 5;
  g.cols = 7;
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j) {
      const Eigen::Vector2d p = g.point(i, j);
      g.eta.push_back(1.3 * std::cos(0.05 * p.x() - 0.7 * t) + 0.4 * std::sin(0.08 * p.y()) +
                      1e-4 * (j + 1));
    }
  }
  return g;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Records frames at t = 0, 1, 2 (water at 0 and 2 when `waves`) and commits.
void record(const fs::path& run, bool waves) {
  SceneRecorder rec(run, 1.0);
  set_tetrahedron(rec);
  for (int k = 0; k < 3; ++k) {
    const double t = k;
    ASSERT_TRUE(rec.frame_due(t));
    rec.begin_frame(t, Eigen::Vector3d(1000.0 + 6.0 * t, -500.0, 0.0), Eigen::Vector3d::Zero());
    if (waves && k != 1) rec.water(grid_at(t, 988.0 + 4.0 * k, -512.0));
  }
  rec.commit();
}

TEST(SceneWater, RoundTripsToTheMillimetre) {
  const test::TempDir dir("scene_water_rt");
  record(dir.path(), true);
  const SceneRecording s = read_scene(dir.path() / "scene");
  ASSERT_EQ(s.frames.size(), 3u);
  EXPECT_TRUE(s.frames[1].water.empty());  // a frame without a grid has none
  for (int k : {0, 2}) {
    const WaterGrid& g = s.frames[size_t(k)].water;
    const WaterGrid want = grid_at(k, 988.0 + 4.0 * k, -512.0);
    ASSERT_EQ(g.rows, want.rows);
    ASSERT_EQ(g.cols, want.cols);
    ASSERT_EQ(g.eta.size(), want.eta.size());
    EXPECT_DOUBLE_EQ(g.spacing, 4.0);
    EXPECT_DOUBLE_EQ(g.origin_ne.x(), want.origin_ne.x());
    EXPECT_DOUBLE_EQ(g.origin_ne.y(), want.origin_ne.y());
    for (size_t n = 0; n < g.eta.size(); ++n) {
      // written to the millimetre: the rounded value exactly, so within half a millimetre
      EXPECT_EQ(g.eta[n], std::round(1000.0 * want.eta[n]) / 1000.0) << n;
      EXPECT_LE(std::abs(g.eta[n] - want.eta[n]), 0.5e-3 + 1e-12) << n;
    }
    EXPECT_DOUBLE_EQ(g.point(4, 6).x(), want.point(4, 6).x());
    EXPECT_DOUBLE_EQ(g.point(4, 6).y(), want.point(4, 6).y());
  }
  // Wanted times: the kept frames keep their grids.
  const std::vector<double> wanted{1.9};
  const SceneRecording some = read_scene(dir.path() / "scene", wanted);
  ASSERT_EQ(some.frames.size(), 1u);
  EXPECT_EQ(some.frames[0].water.rows, 5);
  EXPECT_EQ(some.frames[0].water.eta.size(), 35u);
}

TEST(SceneWater, CalmRecordingHasNoWaterFileAndIsAsBefore) {
  const test::TempDir calm("scene_water_calm"), waves("scene_water_waves");
  record(calm.path(), false);
  record(waves.path(), true);
  EXPECT_FALSE(fs::exists(calm.path() / "scene" / "water.csv"));
  EXPECT_TRUE(fs::exists(waves.path() / "scene" / "water.csv"));
  // Everything but water.csv is the same file with and without the grids.
  for (const char* f : {"hull_vertices.csv", "hull_triangles.csv", "floes.csv", "hull_poses.csv",
                        "floe_poses.csv", "contacts.csv"}) {
    EXPECT_EQ(slurp(calm.path() / "scene" / f), slurp(waves.path() / "scene" / f)) << f;
  }
  const SceneRecording s = read_scene(calm.path() / "scene");
  for (const SceneFrame& f : s.frames)
    EXPECT_TRUE(f.water.empty());
}

TEST(SceneWater, RecorderRefusesAMalformedGrid) {
  const test::TempDir dir("scene_water_misuse");
  SceneRecorder rec(dir.path(), 1.0);
  set_tetrahedron(rec);
  EXPECT_THROW(rec.water(grid_at(0.0, 0.0, 0.0)), std::logic_error);  // before begin_frame
  rec.begin_frame(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  WaterGrid bad = grid_at(0.0, 0.0, 0.0);
  bad.eta.pop_back();
  EXPECT_THROW(rec.water(bad), std::invalid_argument);
  bad = grid_at(0.0, 0.0, 0.0);
  bad.spacing = 0.0;
  EXPECT_THROW(rec.water(bad), std::invalid_argument);
  rec.water(grid_at(0.0, 0.0, 0.0));
  EXPECT_THROW(rec.water(grid_at(0.0, 0.0, 0.0)), std::logic_error);  // twice in a frame
  rec.begin_frame(1.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  WaterGrid wider = grid_at(1.0, 0.0, 0.0);
  wider.cols = 5;
  wider.rows = 7;  // the same count, other columns: water.csv has one header
  EXPECT_THROW(rec.water(wider), std::invalid_argument);
}

// The error read_scene raises on a scene whose water.csv is `text` ("" when it reads).
std::string water_error(const std::string& name, const std::string& text) {
  const test::TempDir dir(name);
  record(dir.path(), false);  // frames at t = 0, 1, 2
  std::ofstream(dir.path() / "scene" / "water.csv") << text;
  try {
    read_scene(dir.path() / "scene");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneWater, MalformedWaterFileIsRefusedNamingFileAndLine) {
  const std::string head = "# a comment\nt,n,e,spacing,eta_0,eta_1,eta_2\n";
  // well formed: two frames of 2 × 3 points
  EXPECT_EQ(water_error("scene_water_ok", head + "0,10,20,4,0.1,0.2,0.3\n0,14,20,4,0.1,0.2,0.3\n"
                                                 "2,10,20,4,0.1,0.2,0.3\n2,14,20,4,0.1,0.2,0.3\n"),
            "");
  struct Case {
    const char* name;
    std::string text;
    const char* where;  // file:line
    const char* what;   // a word of the message
  };
  const Case cases[] = {
      {"number", head + "0,10,20,4,0.1,x,0.3\n0,14,20,4,0.1,0.2,0.3\n", "water.csv:3", "eta_1"},
      {"short", head + "0,10,20,4,0.1,0.2,0.3\n0,14,20,4,0.1\n", "water.csv:4", ""},
      {"nan", head + "0,10,20,4,0.1,nan,0.3\n0,14,20,4,0.1,0.2,0.3\n", "water.csv:3", ""},
      {"north", head + "0,10,20,4,0.1,0.2,0.3\n0,15,20,4,0.1,0.2,0.3\n", "water.csv:4", "'n'"},
      {"east", head + "0,10,20,4,0.1,0.2,0.3\n0,14,21,4,0.1,0.2,0.3\n", "water.csv:4", "'e'"},
      {"spacing", head + "0,10,20,4,0.1,0.2,0.3\n0,14,20,5,0.1,0.2,0.3\n", "water.csv:4",
       "'spacing'"},
      {"zero", head + "0,10,20,0,0.1,0.2,0.3\n0,10,20,0,0.1,0.2,0.3\n", "water.csv:3", "'spacing'"},
      {"one_row", head + "0,10,20,4,0.1,0.2,0.3\n1,10,20,4,0.1,0.2,0.3\n1,14,20,4,0,0,0\n",
       "water.csv:3", "1 row"},
      {"time", head + "0.5,10,20,4,0.1,0.2,0.3\n0.5,14,20,4,0.1,0.2,0.3\n", "water.csv:3",
       "frame time"},
      {"order",
       head + "2,10,20,4,0.1,0.2,0.3\n2,14,20,4,0.1,0.2,0.3\n1,10,20,4,0,0,0\n1,14,20,4,0,0,0\n",
       "water.csv:5", "decreases"},
      {"columns", "t,n,e,spacing,eta_0\n0,10,20,4,0.1\n0,14,20,4,0.1\n", "water.csv:1", "eta_1"},
      {"missing", "t,n,e,eta_0,eta_1\n0,10,20,0.1,0.2\n", "water.csv:1", "'spacing'"},
  };
  for (const Case& c : cases) {
    const std::string e = water_error(std::string("scene_water_") + c.name, c.text);
    EXPECT_NE(e.find(c.where), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.what), std::string::npos) << c.name << ": " << e;
  }
}

}  // namespace
}  // namespace iceload::rundir
