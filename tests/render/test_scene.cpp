// Scene rendering from known cameras: the hull lands where the geometry says, floes show as
// the expected number of blobs, the recording round-trips.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "iceload/estimator/error.hpp"
#include "iceload/render/scene_renderer.hpp"
#include "render/scene_fixtures.hpp"

namespace iceload::render {
namespace {

namespace fs = std::filesystem;
using test::box_hull;
using test::floe_at;
using test::square_floe;

bool is_hull_red(const uint8_t* p) {
  return p[0] > 115 && p[1] < 90 && p[2] < 90;
}
bool is_floe_white(const uint8_t* p) {
  return p[0] > 150 && p[1] > 150 && p[2] > 150;
}
bool is_amber(const uint8_t* p) {
  return p[0] > 180 && p[1] > 100 && p[1] < 190 && p[2] < 90;
}

struct Blob {
  double area = 0, cx = 0, cy = 0, sxx = 0, syy = 0, sxy = 0;
};

// Pixel count, centroid and second moments of the pixels that satisfy `in`.
Blob measure(const Image& img, const std::function<bool(const uint8_t*)>& in) {
  Blob b;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (!in(img.pixel(x, y))) continue;
      b.area += 1;
      b.cx += x + 0.5;
      b.cy += y + 0.5;
    }
  }
  if (b.area == 0) return b;
  b.cx /= b.area;
  b.cy /= b.area;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (!in(img.pixel(x, y))) continue;
      const double dx = x + 0.5 - b.cx, dy = y + 0.5 - b.cy;
      b.sxx += dx * dx;
      b.syy += dy * dy;
      b.sxy += dx * dy;
    }
  }
  return b;
}

// 4-connected components of the pixels that satisfy `in`.
int count_blobs(const Image& img, const std::function<bool(const uint8_t*)>& in) {
  std::vector<int> label(size_t(img.width) * size_t(img.height), 0);
  int n = 0;
  std::vector<std::pair<int, int>> stack;
  for (int y0 = 0; y0 < img.height; ++y0) {
    for (int x0 = 0; x0 < img.width; ++x0) {
      if (label[size_t(y0) * size_t(img.width) + size_t(x0)] || !in(img.pixel(x0, y0))) continue;
      ++n;
      stack.push_back({x0, y0});
      label[size_t(y0) * size_t(img.width) + size_t(x0)] = n;
      while (!stack.empty()) {
        auto [x, y] = stack.back();
        stack.pop_back();
        const int nb[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[1] < 0 || q[0] >= img.width || q[1] >= img.height) continue;
          const size_t k = size_t(q[1]) * size_t(img.width) + size_t(q[0]);
          if (label[k] || !in(img.pixel(q[0], q[1]))) continue;
          label[k] = n;
          stack.push_back({q[0], q[1]});
        }
      }
    }
  }
  return n;
}

constexpr double kL = 100.0, kB = 20.0, kFreeboard = 5.0, kDraught = 8.0;

SceneRecording box_scene() {
  SceneRecording s;
  s.hull = box_hull(kL, kB, kFreeboard, kDraught);
  return s;
}

SceneFrame ship_frame(double yaw) {
  SceneFrame f;
  f.t = 10.0;
  f.p_n = Vec3(1200.0, -800.0, 0.0);  // far from the origin: geometry is sent camera-relative
  f.euler = Vec3(0.0, 0.0, yaw);
  return f;
}

TEST(SceneRenderer, PlanViewPutsTheHullWhereTheGeometrySays) {
  const int W = 640, H = 360;
  SceneRenderer renderer(W, H, 2);
  const SceneRecording scene = box_scene();
  const double yaw = 30.0 * kDegToRad;
  const SceneFrame frame = ship_frame(yaw);
  const Camera cam = plan_camera(frame, 100.0, /*north_up=*/true);
  const Image img = renderer.render(scene, frame, cam);
  const double px_per_m = H / 200.0;

  const Blob hull = measure(img, is_hull_red);
  const double expected_area = kL * kB * px_per_m * px_per_m;
  // Antialiased edges: each pixel the outline crosses can fall on either side of the colour
  // threshold, so at most half a pixel of area per pixel of perimeter is in doubt.
  const double perimeter_px = 2.0 * (kL + kB) * px_per_m;
  EXPECT_NEAR(hull.area, expected_area, 0.5 * perimeter_px);
  // The camera is centred on CO: the blob centroid is the image centre (symmetric box; half a
  // pixel for the asymmetric threshold at the edges).
  EXPECT_NEAR(hull.cx, W / 2.0, 0.5);
  EXPECT_NEAR(hull.cy, H / 2.0, 0.5);
  // North up, east right: the long axis points at the heading, 30° clockwise from up. Principal
  // axis of the pixel moments; a degree for the pixel grid's aliasing of the outline.
  const double axis = 0.5 * std::atan2(2.0 * hull.sxy, hull.sxx - hull.syy);  // image x from y-down
  const double heading_from_up = axis + kPi / 2.0;
  EXPECT_NEAR(heading_from_up * kRadToDeg, 30.0, 1.0);
  // The projection the tests and report use agrees: the bow projects onto the blob's far end.
  const Vec2 bow =
      cam.project(frame.p_n + R_nb_from_euler(frame.euler) * Vec3(kL / 2, 0, -kFreeboard), W, H);
  EXPECT_NEAR(bow.x(), W / 2.0 + kL / 2 * px_per_m * std::sin(yaw), 1e-9);
  EXPECT_NEAR(bow.y(), H / 2.0 - kL / 2 * px_per_m * std::cos(yaw), 1e-9);
  EXPECT_TRUE(
      is_hull_red(img.pixel(int(bow.x() - 3 * std::sin(yaw)), int(bow.y() + 3 * std::cos(yaw)))));
}

TEST(SceneRenderer, SideViewShowsTheFreeboardAboveTheWater) {
  const int W = 640, H = 360;
  SceneRenderer renderer(W, H, 2);
  const SceneRecording scene = box_scene();
  const SceneFrame frame = ship_frame(0.0);
  const Camera cam = side_camera(frame, kL);
  const Image img = renderer.render(scene, frame, cam);
  write_png(img, fs::path(ICELOAD_BINARY_DIR) / "test_render_side.png");  // to look at
  // Under the translucent water the hull is no longer red: the red region is the freeboard.
  int top = H, bottom = -1, left = W, right = -1;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (!is_hull_red(img.pixel(x, y))) continue;
      top = std::min(top, y), bottom = std::max(bottom, y);
      left = std::min(left, x), right = std::max(right, x);
    }
  }
  // The red region's extent is that of the projected above-water box (corners z ∈ {−5, 0}).
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner((i & 1) ? kL / 2 : -kL / 2, (i & 2) ? kB / 2 : -kB / 2,
                      (i & 4) ? 0.0 : -kFreeboard);
    const Vec2 px = cam.project(frame.p_n + corner, W, H);
    x0 = std::min(x0, px.x()), x1 = std::max(x1, px.x());
    y0 = std::min(y0, px.y()), y1 = std::max(y1, px.y());
  }
  // A pixel either way: the colour threshold on antialiased edges.
  EXPECT_NEAR(left, x0, 1.0);
  EXPECT_NEAR(right + 1, x1, 1.0);
  EXPECT_NEAR(top, y0, 1.0);
  EXPECT_NEAR(bottom + 1, y1, 1.0);
  // Bow to the right from starboard.
  EXPECT_GT(cam.project(frame.p_n + Vec3(kL / 2, 0, 0), W, H).x(), W / 2.0);
}

TEST(SceneRenderer, ShowsOneBlobPerFloe) {
  const int W = 640, H = 360;
  SceneRenderer renderer(W, H, 2);
  SceneRecording scene = box_scene();
  SceneFrame frame = ship_frame(0.0);
  // Five 10 m floes ahead and abeam, 15 m apart or more (≥ 27 px at 1.8 px/m: never touching).
  const double n0 = frame.p_n.x(), e0 = frame.p_n.y();
  const double pos[5][2] = {{80, -60}, {80, -30}, {80, 0}, {-70, 60}, {0, 80}};
  for (int k = 0; k < 5; ++k) {
    scene.floes.push_back(square_floe(k, 10.0, 0.5 + 0.2 * k));
    frame.floes.push_back(floe_at(k, n0 + pos[k][0], e0 + pos[k][1], 0.5 + 0.2 * k, k == 2));
  }
  const Camera cam = plan_camera(frame, 100.0, true);
  const Image img = renderer.render(scene, frame, cam);
  write_png(img, fs::path(ICELOAD_BINARY_DIR) / "test_render_floes.png");  // to look at
  EXPECT_EQ(count_blobs(img, is_floe_white), 5);

  // Contact shading: the one floe in contact is amber, the others stay white.
  SceneStyle style;
  style.shading = FloeShading::contact;
  const Image by_contact = renderer.render(scene, frame, cam, {}, style);
  EXPECT_EQ(count_blobs(by_contact, is_floe_white), 4);
  EXPECT_EQ(count_blobs(by_contact, is_amber), 1);
  // A floe is 10 m square: 18 × 18 px; same edge allowance as for the hull.
  const Blob amber = measure(by_contact, is_amber);
  EXPECT_NEAR(amber.area, 18.0 * 18.0, 0.5 * 4 * 18.0);
  const Vec2 c = cam.project(frame.floes[2].c_n, W, H);
  EXPECT_NEAR(amber.cx, c.x(), 0.5);
  EXPECT_NEAR(amber.cy, c.y(), 0.5);
}

TEST(SceneRenderer, ArrowsAreDrawnOverTheScene) {
  const int W = 320, H = 180;
  SceneRenderer renderer(W, H, 2);
  const SceneRecording scene = box_scene();
  const SceneFrame frame = ship_frame(0.0);
  const Camera cam = plan_camera(frame, 100.0, true);
  const Arrow arrow{frame.p_n + Vec3(0, 0, -6), frame.p_n + Vec3(0, 60, -6), {0.1, 0.9, 0.1}, 6.0};
  const Image img = renderer.render(scene, frame, cam, std::span(&arrow, 1));
  const Vec2 mid = cam.project(frame.p_n + Vec3(0, 30, -6), W, H);
  const uint8_t* p = img.pixel(int(mid.x()), int(mid.y()));
  EXPECT_GT(p[1], 200);
  EXPECT_LT(p[0], 60);
}

// A long-crested regular wave travelling north on a 4 m grid ±260 m about `centre`:
// η = a cos(2π (n − crest_n) / λ), a crest at n = crest_n.
WaterGrid regular_wave(const Vec2& centre, double a, double lambda, double crest_n) {
  WaterGrid g;
  g.spacing = 4.0;
  g.rows = g.cols = 131;
  g.origin_ne = centre - Vec2(260.0, 260.0);
  for (int i = 0; i < g.rows; ++i) {
    for (int j = 0; j < g.cols; ++j)
      g.eta.push_back(a * std::cos(2.0 * kPi * (g.point(i, j).x() - crest_n) / lambda));
  }
  return g;
}

int brightness(const uint8_t* p) {
  return int(p[0]) + int(p[1]) + int(p[2]);
}

TEST(SceneRenderer, WavesShadeTheWaterByElevationAndSlope) {
  const int W = 640, H = 360;
  SceneRenderer renderer(W, H, 2);
  const SceneRecording scene = box_scene();
  const SceneFrame calm = ship_frame(0.0);
  SceneFrame waves = calm;
  const double n0 = calm.p_n.x(), e0 = calm.p_n.y(), lambda = 60.0;
  waves.water = regular_wave(calm.p_n.head<2>(), 1.5, lambda, n0);
  const Camera cam = plan_camera(calm, 100.0, true);  // n0 ± 100 m, e0 ± 178 m
  const Image still = renderer.render(scene, calm, cam);
  const Image img = renderer.render(scene, waves, cam);
  write_png(img, fs::path(ICELOAD_BINARY_DIR) / "test_render_waves_plan.png");  // to look at
  auto at = [&](const Image& im, double n, double e) {
    const Vec2 px = cam.project(Vec3(n, e, 0.0), W, H);
    EXPECT_TRUE(px.x() >= 0 && px.y() >= 0 && px.x() < W && px.y() < H) << n << " " << e;
    return im.pixel(std::clamp(int(px.x()), 0, W - 1), std::clamp(int(px.y()), 0, H - 1));
  };
  // Clear of the hull (100 × 20 m about CO), 100 m east: crests at n0 + k λ, troughs half-way.
  const double e = e0 + 100.0;
  for (const double k : {-1.0, 1.0}) {
    const double crest_n = n0 + k * lambda, trough_n = n0 + 0.5 * k * lambda;
    const uint8_t* crest = at(img, crest_n, e);
    const uint8_t* trough = at(img, trough_n, e);
    // calm: the same water everywhere
    const int calm_water = brightness(at(still, crest_n, e));
    EXPECT_EQ(brightness(at(still, trough_n, e)), calm_water);
    // waves: crests light, troughs dark (style: crest and trough colours at ±1.5 m)
    EXPECT_GT(brightness(crest), brightness(trough) + 150) << k;
    EXPECT_GT(brightness(crest), calm_water + 60) << k;
    EXPECT_LT(brightness(trough), calm_water - 40) << k;
    // slopes at the mean surface: lit where the surface faces the light (north-east, above),
    // dark where it faces away. η falls northwards a quarter wave north of a crest.
    const uint8_t* facing = at(img, crest_n + 0.25 * lambda, e);
    const uint8_t* away = at(img, crest_n - 0.25 * lambda, e);
    EXPECT_GT(brightness(facing), brightness(away) + 10) << k;
  }
  // The water region (clear of the hull's outline) differs from calm nearly everywhere but on
  // the lines where η = 0 and the slope's lighting balances.
  int water = 0, differ = 0;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (std::abs(x - W / 2) < 25 && std::abs(y - H / 2) < 100) continue;  // the hull ±5 px
      ++water;
      const uint8_t *a = img.pixel(x, y), *b = still.pixel(x, y);
      const int d = std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
      if (d > 12) ++differ;
    }
  }
  EXPECT_GT(differ, 0.75 * water) << differ << " of " << water;
  // The hull is drawn over the water as in calm water: the same red deck (the edge allowance of
  // PlanViewPutsTheHullWhereTheGeometrySays: the water beside the edges has changed colour).
  const Blob hull_calm = measure(still, is_hull_red), hull_waves = measure(img, is_hull_red);
  EXPECT_NEAR(hull_waves.area, hull_calm.area, 0.5 * 2.0 * (kL + kB) * H / 200.0);
  EXPECT_NEAR(hull_waves.cx, hull_calm.cx, 0.5);
  EXPECT_NEAR(hull_waves.cy, hull_calm.cy, 0.5);
}

TEST(SceneRenderer, SideViewWaterlineFollowsTheWaves) {
  const int W = 640, H = 360;
  SceneRenderer renderer(W, H, 2);
  const SceneRecording scene = box_scene();
  const SceneFrame calm = ship_frame(0.0);
  SceneFrame waves = calm;
  // λ = 2 L: a crest at the bow, a trough at the stern.
  const double n0 = calm.p_n.x(), e0 = calm.p_n.y(), a = 1.5, lambda = 2.0 * kL;
  waves.water = regular_wave(calm.p_n.head<2>(), a, lambda, n0 + kL / 2);
  const Camera cam = side_camera(calm, kL);
  const Image still = renderer.render(scene, calm, cam);
  const Image img = renderer.render(scene, waves, cam);
  write_png(img, fs::path(ICELOAD_BINARY_DIR) / "test_render_waves_side.png");  // to look at
  // The lowest red pixel of the column through (n, starboard side): the waterline there.
  auto waterline = [&](const Image& im, double n) {
    const int x = int(cam.project(Vec3(n, e0 + kB / 2, 0.0), W, H).x());
    int bottom = -1;
    for (int y = 0; y < H; ++y) {
      if (is_hull_red(im.pixel(x, y))) bottom = y;
    }
    return bottom + 1;
  };
  for (const double dn : {-0.45 * kL, -0.2 * kL, 0.0, 0.2 * kL, 0.45 * kL}) {
    const double n = n0 + dn;
    const double eta = a * std::cos(2.0 * kPi * (dn - kL / 2) / lambda);
    const double y_calm = cam.project(Vec3(n, e0 + kB / 2, 0.0), W, H).y();
    const double y_wave = cam.project(Vec3(n, e0 + kB / 2, -eta), W, H).y();
    EXPECT_NEAR(waterline(still, n), y_calm, 1.0) << dn;
    EXPECT_NEAR(waterline(img, n), y_wave, 1.5) << dn;
  }
  // at the bow the crest hides 8 px of freeboard, at the stern the trough bares as much
  EXPECT_LT(waterline(img, n0 + 0.45 * kL), waterline(still, n0 + 0.45 * kL) - 6);
  EXPECT_GT(waterline(img, n0 - 0.45 * kL), waterline(still, n0 - 0.45 * kL) + 6);
}

TEST(SceneRecording, RoundTripsThroughTheRunDirectory) {
  const fs::path run = fs::path(ICELOAD_BINARY_DIR) / "test_render_scene_rt";
  fs::remove_all(run);
  fs::create_directories(run);
  const Mesh hull = box_hull(kL, kB, kFreeboard, kDraught);
  {
    SceneRecorder rec(run, 0.5);
    rec.set_hull(hull.vertices, hull.triangles);
    const FloeShape a = square_floe(7, 10.0, 0.9);
    rec.add_floe(a.id, a.polygon_f, a.thickness);
    int frames = 0;
    for (int step = 0; step <= 100; ++step) {  // 1 s at 100 Hz, a frame every 0.5 s
      const double t = 0.01 * step;
      if (!rec.frame_due(t)) continue;
      ++frames;
      rec.begin_frame(t, Vec3(t, 2 * t, 0.1), Vec3(0.01, 0.02, 0.3));
      rec.floe(7, Vec3(50, 3, 0.3), Eigen::Quaterniond(Eigen::AngleAxisd(t, Vec3::UnitZ())),
               step == 50);
      if (step == 50) rec.contact(Vec3(45, 3, 0), Vec3(-1e5, 0, 0));
    }
    EXPECT_EQ(frames, 3);                     // t = 0, 0.5, 1.0
    EXPECT_FALSE(fs::exists(run / "scene"));  // nothing in place before commit
    rec.commit();
  }
  const SceneRecording s = read_scene(run / "scene");
  ASSERT_EQ(s.frames.size(), 3u);
  EXPECT_EQ(s.hull.vertices.size(), 8u);
  EXPECT_EQ(s.hull.triangles.size(), 12u);
  ASSERT_NE(s.floe(7), nullptr);
  EXPECT_EQ(s.floe(7)->polygon_f.size(), 4u);
  EXPECT_DOUBLE_EQ(s.frames[1].t, 0.5);
  EXPECT_DOUBLE_EQ(s.frames[1].p_n.y(), 1.0);
  ASSERT_EQ(s.frames[1].floes.size(), 1u);
  EXPECT_TRUE(s.frames[1].floes[0].contact);
  EXPECT_NEAR(s.frames[1].floes[0].q_nf.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Vec3::UnitZ()))),
              0.0, 1e-12);
  ASSERT_EQ(s.frames[1].contacts.size(), 1u);
  EXPECT_DOUBLE_EQ(s.frames[1].contacts[0].force_n.x(), -1e5);
  // Wanted times keep the nearest frames only.
  const std::vector<double> wanted{0.9, 0.1};
  const SceneRecording some = read_scene(run / "scene", wanted);
  ASSERT_EQ(some.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(some.frames[0].t, 0.0);
  EXPECT_DOUBLE_EQ(some.frames[1].t, 1.0);
}

TEST(SceneRecording, UncommittedRecorderLeavesNothing) {
  const fs::path run = fs::path(ICELOAD_BINARY_DIR) / "test_render_scene_abort";
  fs::remove_all(run);
  fs::create_directories(run);
  {
    SceneRecorder rec(run, 1.0);
    rec.begin_frame(0.0, Vec3::Zero(), Vec3::Zero());
  }
  EXPECT_FALSE(fs::exists(run / "scene"));
  EXPECT_FALSE(fs::exists(run / "scene.tmp"));
}

TEST(SceneRecording, BadFilesNameTheFileAndColumn) {
  const fs::path run = fs::path(ICELOAD_BINARY_DIR) / "test_render_scene_bad";
  fs::remove_all(run);
  fs::create_directories(run);
  {
    SceneRecorder rec(run, 1.0);
    const Mesh hull = box_hull(kL, kB, kFreeboard, kDraught);
    rec.set_hull(hull.vertices, hull.triangles);
    rec.begin_frame(0.0, Vec3::Zero(), Vec3::Zero());
    rec.commit();
  }
  std::ofstream(run / "scene" / "floes.csv") << "id,thickness,x\n1,0.5,2\n";
  try {
    read_scene(run / "scene");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("floes.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'y'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace iceload::render
