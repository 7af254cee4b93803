// Draws a recorded scene frame off-screen: the hull, the floes (shaded by thickness or by
// contact), the water surface (translucent so the hull below the waterline shows: the plane
// z = 0 in calm water; in waves the frame's recorded surface z = −η, shaded by elevation and
// slope, and the plane beyond it), and arrows (ice load). NED world: x north, y east, z down.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>
#include <vector>

#include "iceload/estimator/geometry.hpp"
#include "iceload/render/image.hpp"
#include "iceload/render/scene_recording.hpp"

namespace iceload::render {

class OsMesaContext;

using Mat4 = Eigen::Matrix4d;

struct Camera {
  Vec3 eye_n = Vec3(0.0, 0.0, -100.0);
  Vec3 target_n = Vec3::Zero();
  Vec3 up_n = Vec3(1.0, 0.0, 0.0);
  bool orthographic = true;
  double half_height = 100.0;       // m, orthographic: half the visible height at the target
  double fov_y = 40.0 * kDegToRad;  // perspective: vertical field of view
  double near_m = 1.0, far_m = 5000.0;

  Mat4 view() const;                     // NED → eye (OpenGL convention: looks along −z)
  Mat4 projection(double aspect) const;  // eye → clip
  // Pixel coordinates (x right, y down, pixel centres at +0.5) of a NED point.
  Vec2 project(const Vec3& p_n, int width, int height) const;
};

// Camera presets. L is the ship's length (m), from which distances are chosen.
// Plan view: straight down on CO, heading-up (bow at the top) unless north_up.
Camera plan_camera(const SceneFrame& frame, double half_height_m, bool north_up = false);
// Side view: from starboard, 8° above the horizon, orthographic, bow to the right.
Camera side_camera(const SceneFrame& frame, double L);
// Bow close-up: perspective from ahead, to starboard and above, looking at the stem.
Camera bow_camera(const SceneFrame& frame, double L);

enum class FloeShading { thickness, contact };

struct Arrow {
  Vec3 from_n = Vec3::Zero();
  Vec3 to_n = Vec3::Zero();
  Rgb color{1.0, 0.1, 0.1};
  double width_px = 6.0;  // shaft width in output pixels
};

struct SceneStyle {
  FloeShading shading = FloeShading::thickness;
  double thickness_min = 0.3, thickness_max = 1.5;  // m, ends of the thickness colour ramp
  Rgb hull{0.78, 0.15, 0.12};                       // Oden red
  Rgb water{0.05, 0.18, 0.32};                      // calm water, and the mean surface in waves
  double water_alpha = 0.8;
  // Waves (a frame with a water grid): coloured from `water` towards `crest` above the mean
  // surface and towards `trough` below it, fully at ±wave_scale; lit by the surface's normal
  // with its slopes exaggerated wave_relief times (a swell's slopes are a few degrees).
  Rgb crest{0.30, 0.52, 0.66};
  Rgb trough{0.01, 0.06, 0.14};
  double wave_scale = 1.5;   // m
  double wave_relief = 6.0;  // slope exaggeration of the shading (not of the geometry)
  Rgb sky{0.80, 0.86, 0.92};
};

// Colour of a floe of thickness h (pale grey-white thin → blue-white thick) or in contact (amber).
Rgb floe_color(const SceneStyle& style, double h, bool contact);

class SceneRenderer {
 public:
  // Output size in pixels; the scene is drawn at `supersample` times that in each direction and
  // box-filtered down (antialiasing).
  SceneRenderer(int width, int height, int supersample = 2);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  Image render(const SceneRecording& scene, const SceneFrame& frame, const Camera& camera,
               std::span<const Arrow> arrows = {}, const SceneStyle& style = {});
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_, supersample_;
  std::unique_ptr<OsMesaContext> context_;
  // Scratch vertex arrays reused between frames.
  std::vector<float> positions_, normals_, colors_;
  std::vector<unsigned> indices_;  // the wave surface's triangles
};

}  // namespace iceload::render
