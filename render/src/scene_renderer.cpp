// Fixed-function GL (OSMesa compatibility context): CPU-built vertex arrays in world coordinates
// relative to the camera target (float precision far from the origin), one draw call per layer.
#include "iceload/render/scene_renderer.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>

#include "iceload/render/osmesa_context.hpp"

namespace iceload::render {

namespace {

Mat4 translation(const Vec3& t) {
  Mat4 T = Mat4::Identity();
  T.block<3, 1>(0, 3) = t;
  return T;
}

// Appends one vertex to the scratch arrays.
struct Batch {
  std::vector<float>& p;
  std::vector<float>& n;
  std::vector<float>& c;
  void vertex(const Vec3& pos, const Vec3& normal, const Rgb& col) {
    p.insert(p.end(), {float(pos.x()), float(pos.y()), float(pos.z())});
    n.insert(n.end(), {float(normal.x()), float(normal.y()), float(normal.z())});
    c.insert(c.end(), {float(col.r), float(col.g), float(col.b)});
  }
  // Wound counter-clockwise about `normal`: two-sided lighting takes a clockwise (back) face's
  // normal as reversed.
  void triangle(const Vec3& a, const Vec3& b, const Vec3& d, const Vec3& normal, const Rgb& col) {
    const bool ccw = (b - a).cross(d - a).dot(normal) >= 0.0;
    vertex(a, normal, col);
    vertex(ccw ? b : d, normal, col);
    vertex(ccw ? d : b, normal, col);
  }
  void clear() {
    p.clear();
    n.clear();
    c.clear();
  }
};

void draw(const Batch& b, bool lit) {
  if (b.p.empty()) return;
  if (lit) {
    glEnable(GL_LIGHTING);
  } else {
    glDisable(GL_LIGHTING);
  }
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, b.p.data());
  glNormalPointer(GL_FLOAT, 0, b.n.data());
  glColorPointer(3, GL_FLOAT, 0, b.c.data());
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(b.p.size() / 3));
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_COLOR_ARRAY);
}

// The flat water z = 0 (relative to `origin`) outside the north/east rectangle [n0, n1] × [e0, e1]
// (relative too) out to 4 km: four quads, as triangles, appended to `p`.
void water_plane_around(std::vector<float>& p, const Vec3& origin, double n0, double n1, double e0,
                        double e1) {
  const double ext = 4000.0, z = -origin.z();
  auto quad = [&](double a0, double a1, double b0, double b1) {
    const double q[6][2] = {{a0, b0}, {a1, b0}, {a1, b1}, {a0, b0}, {a1, b1}, {a0, b1}};
    for (const auto& v : q)
      p.insert(p.end(), {float(v[0]), float(v[1]), float(z)});
  };
  quad(-ext, n0, -ext, ext);  // south
  quad(n1, ext, -ext, ext);   // north
  quad(n0, n1, -ext, e0);     // west
  quad(n0, n1, e1, ext);      // east
}

// The wave surface of a frame's water grid (z = −η), smooth-shaded triangles coloured by η and
// lit by the surface's normal (slopes × wave_relief; the flat surface lit 1), translucent. A
// depth pass first, so that only the nearest layer of the surface is blended (where the view
// grazes it, a ray may cross it more than once). Then the flat plane around the grid, as in calm
// water.
void draw_waves(const rundir::WaterGrid& g, const Vec3& origin, const SceneStyle& style,
                std::vector<float>& pos, std::vector<float>& col, std::vector<unsigned>& idx) {
  const int R = g.rows, C = g.cols;
  pos.clear();
  col.clear();
  idx.clear();
  const Vec3 light = Vec3(0.35, 0.25, -1.0).normalized();  // as GL_LIGHT0 for the solids
  const double ambient = 0.42, diffuse = 0.62;
  const double flat = ambient + diffuse * -light.z();  // the level surface's (normal −z)
  const float alpha = float(style.water_alpha);
  auto mix = [](const Rgb& a, const Rgb& b, double s) {
    return Rgb{a.r + s * (b.r - a.r), a.g + s * (b.g - a.g), a.b + s * (b.b - a.b)};
  };
  for (int i = 0; i < R; ++i) {
    for (int j = 0; j < C; ++j) {
      const double eta = g.at(i, j);
      const Vec2 ne = g.point(i, j);
      pos.insert(pos.end(), {float(ne.x() - origin.x()), float(ne.y() - origin.y()),
                             float(-eta - origin.z())});
      // slopes by central differences (one-sided at the edges)
      const int i0 = std::max(i - 1, 0), i1 = std::min(i + 1, R - 1);
      const int j0 = std::max(j - 1, 0), j1 = std::min(j + 1, C - 1);
      const double dn = (g.at(i1, j) - g.at(i0, j)) / ((i1 - i0) * g.spacing);
      const double de = (g.at(i, j1) - g.at(i, j0)) / ((j1 - j0) * g.spacing);
      const Vec3 up = Vec3(-style.wave_relief * dn, -style.wave_relief * de, -1.0).normalized();
      const double shade = (ambient + diffuse * std::max(0.0, up.dot(light))) / flat;
      const double s = std::clamp(eta / style.wave_scale, -1.0, 1.0);
      const Rgb c =
          s >= 0.0 ? mix(style.water, style.crest, s) : mix(style.water, style.trough, -s);
      col.insert(col.end(), {float(std::min(1.0, c.r * shade)), float(std::min(1.0, c.g * shade)),
                             float(std::min(1.0, c.b * shade)), alpha});
    }
  }
  for (int i = 0; i + 1 < R; ++i) {
    for (int j = 0; j + 1 < C; ++j) {
      const unsigned a = unsigned(i * C + j), b = a + 1, c = a + unsigned(C), d = c + 1;
      idx.insert(idx.end(), {a, b, d, a, d, c});
    }
  }
  glDisable(GL_LIGHTING);
  glDisable(GL_COLOR_MATERIAL);
  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, pos.data());
  // depth pass: the surface's nearest layer into the depth buffer
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glDrawElements(GL_TRIANGLES, GLsizei(idx.size()), GL_UNSIGNED_INT, idx.data());
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  // colour pass: that layer blended, smooth-shaded
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  glShadeModel(GL_SMOOTH);
  glEnableClientState(GL_COLOR_ARRAY);
  glColorPointer(4, GL_FLOAT, 0, col.data());
  glDrawElements(GL_TRIANGLES, GLsizei(idx.size()), GL_UNSIGNED_INT, idx.data());
  glDisableClientState(GL_COLOR_ARRAY);
  glShadeModel(GL_FLAT);
  // the flat water beyond the grid, and a skirt from the grid's border down (or up) to it: where
  // the edge is not at z = 0 the view would otherwise see through the step
  const Vec2 sw = g.point(0, 0), ne = g.point(R - 1, C - 1);
  pos.clear();
  water_plane_around(pos, origin, sw.x() - origin.x(), ne.x() - origin.x(), sw.y() - origin.y(),
                     ne.y() - origin.y());
  auto skirt = [&](int i0, int j0, int di, int dj, int n) {
    for (int k = 0; k + 1 < n; ++k) {
      const int ia = i0 + k * di, ja = j0 + k * dj, ib = ia + di, jb = ja + dj;
      const Vec2 a = g.point(ia, ja) - origin.head<2>(), b = g.point(ib, jb) - origin.head<2>();
      const float za = float(-g.at(ia, ja) - origin.z()), zb = float(-g.at(ib, jb) - origin.z());
      const float z0 = float(-origin.z());
      const float q[6][3] = {{float(a.x()), float(a.y()), za}, {float(b.x()), float(b.y()), zb},
                             {float(b.x()), float(b.y()), z0}, {float(a.x()), float(a.y()), za},
                             {float(b.x()), float(b.y()), z0}, {float(a.x()), float(a.y()), z0}};
      for (const auto& v : q)
        pos.insert(pos.end(), {v[0], v[1], v[2]});
    }
  };
  skirt(0, 0, 0, 1, C);      // south
  skirt(R - 1, 0, 0, 1, C);  // north
  skirt(0, 0, 1, 0, R);      // west
  skirt(0, C - 1, 1, 0, R);  // east
  glColor4f(float(style.water.r), float(style.water.g), float(style.water.b), alpha);
  glVertexPointer(3, GL_FLOAT, 0, pos.data());
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(pos.size() / 3));
  glDisableClientState(GL_VERTEX_ARRAY);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Camera

Mat4 Camera::view() const {
  const Vec3 f = (target_n - eye_n).normalized();
  const Vec3 s = f.cross(up_n).normalized();
  const Vec3 u = s.cross(f);
  Mat4 V = Mat4::Identity();
  V.block<1, 3>(0, 0) = s.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V(0, 3) = -s.dot(eye_n);
  V(1, 3) = -u.dot(eye_n);
  V(2, 3) = f.dot(eye_n);
  return V;
}

Mat4 Camera::projection(double aspect) const {
  Mat4 P = Mat4::Zero();
  const double n = near_m, f = far_m;
  if (orthographic) {
    const double hh = half_height, hw = half_height * aspect;
    P(0, 0) = 1.0 / hw;
    P(1, 1) = 1.0 / hh;
    P(2, 2) = -2.0 / (f - n);
    P(2, 3) = -(f + n) / (f - n);
    P(3, 3) = 1.0;
  } else {
    const double c = 1.0 / std::tan(0.5 * fov_y);
    P(0, 0) = c / aspect;
    P(1, 1) = c;
    P(2, 2) = (f + n) / (n - f);
    P(2, 3) = 2.0 * f * n / (n - f);
    P(3, 2) = -1.0;
  }
  return P;
}

Vec2 Camera::project(const Vec3& p_n, int width, int height) const {
  const Eigen::Vector4d clip =
      projection(double(width) / height) * view() * Eigen::Vector4d(p_n.x(), p_n.y(), p_n.z(), 1.0);
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return {0.5 * (x + 1.0) * width, 0.5 * (1.0 - y) * height};
}

Camera plan_camera(const SceneFrame& frame, double half_height_m, bool north_up) {
  Camera c;
  c.target_n = Vec3(frame.p_n.x(), frame.p_n.y(), 0.0);
  c.eye_n = c.target_n + Vec3(0.0, 0.0, -500.0);
  const double psi = north_up ? 0.0 : frame.euler.z();
  c.up_n = Vec3(std::cos(psi), std::sin(psi), 0.0);
  c.orthographic = true;
  c.half_height = half_height_m;
  c.near_m = 1.0;
  c.far_m = 1000.0;
  return c;
}

Camera side_camera(const SceneFrame& frame, double L) {
  Camera c;
  const double psi = frame.euler.z();
  const Vec3 starboard(-std::sin(psi), std::cos(psi), 0.0);
  // 8° above the horizon: a level orthographic camera sees the water plane edge-on.
  const double elevation = 8.0 * kDegToRad;
  c.target_n = Vec3(frame.p_n.x(), frame.p_n.y(), -2.0);
  c.eye_n =
      c.target_n + 600.0 * (std::cos(elevation) * starboard - std::sin(elevation) * Vec3::UnitZ());
  c.up_n = Vec3(0.0, 0.0, -1.0);
  c.orthographic = true;
  c.half_height = 0.32 * L;
  c.near_m = 1.0;
  c.far_m = 1500.0;
  return c;
}

Camera bow_camera(const SceneFrame& frame, double L) {
  Camera c;
  const Mat3 R = rot_z(frame.euler.z());
  const Vec3 p(frame.p_n.x(), frame.p_n.y(), 0.0);
  c.target_n = p + R * Vec3(0.45 * L, 0.0, 0.0);
  c.eye_n = p + R * Vec3(0.95 * L, 0.40 * L, -0.25 * L);
  c.up_n = Vec3(0.0, 0.0, -1.0);
  c.orthographic = false;
  c.fov_y = 45.0 * kDegToRad;
  c.near_m = 2.0;
  c.far_m = 3000.0;
  return c;
}

Rgb floe_color(const SceneStyle& style, double h, bool contact) {
  if (style.shading == FloeShading::contact) {
    return contact ? Rgb{1.0, 0.62, 0.10} : Rgb{0.88, 0.91, 0.94};
  }
  const double s =
      std::clamp((h - style.thickness_min) / (style.thickness_max - style.thickness_min), 0.0, 1.0);
  // thin: near white; thick: pale blue
  return {0.97 - 0.37 * s, 0.98 - 0.20 * s, 1.0 - 0.02 * s};
}

// ---------------------------------------------------------------------------------------------
// Renderer

SceneRenderer::SceneRenderer(int width, int height, int supersample)
    : width_(width),
      height_(height),
      supersample_(std::max(1, supersample)),
      context_(std::make_unique<OsMesaContext>(width * supersample_, height * supersample_)) {}

SceneRenderer::~SceneRenderer() = default;

Image SceneRenderer::render(const SceneRecording& scene, const SceneFrame& frame,
                            const Camera& camera, std::span<const Arrow> arrows,
                            const SceneStyle& style) {
  context_->make_current();
  const int W = context_->width(), H = context_->height();
  const Vec3 origin = camera.target_n;  // geometry is sent relative to it

  // set up: viewport, matrices, light
  glViewport(0, 0, W, H);
  glClearColor(float(style.sky.r), float(style.sky.g), float(style.sky.b), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glMatrixMode(GL_PROJECTION);
  const Mat4 P = camera.projection(double(W) / H);
  glLoadMatrixd(P.data());
  glMatrixMode(GL_MODELVIEW);
  const Mat4 V = camera.view() * translation(origin);
  glLoadMatrixd(V.data());
  const GLfloat light_dir[4] = {0.35f, 0.25f, -1.0f, 0.0f};  // towards the light: up, from SW
  const GLfloat ambient[4] = {0.42f, 0.42f, 0.45f, 1.0f};
  const GLfloat diffuse[4] = {0.62f, 0.62f, 0.60f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glEnable(GL_LIGHT0);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glShadeModel(GL_FLAT);

  Batch batch{positions_, normals_, colors_};

  // hull: body mesh to NED, face normals from the winding (outward)
  batch.clear();
  {
    const Mat3 R_nb = R_nb_from_euler(frame.euler);
    const Vec3 p = frame.p_n - origin;
    for (const auto& tri : scene.hull.triangles) {
      const Vec3 a = p + R_nb * scene.hull.vertices[size_t(tri[0])];
      const Vec3 b = p + R_nb * scene.hull.vertices[size_t(tri[1])];
      const Vec3 d = p + R_nb * scene.hull.vertices[size_t(tri[2])];
      const Vec3 nrm = (b - a).cross(d - a);
      const double len = nrm.norm();
      if (len <= 0.0) continue;
      batch.triangle(a, b, d, nrm / len, style.hull);
    }
  }
  draw(batch, true);

  // floes: top face and sides of each prism (the bottom is under water)
  batch.clear();
  for (const FloePose& f : frame.floes) {
    const FloeShape* shape = scene.floe(f.id);
    if (!shape || shape->polygon_f.size() < 3) continue;
    const Mat3 R = f.q_nf.toRotationMatrix();
    const Vec3 c = f.c_n - origin;
    const Rgb col = floe_color(style, shape->thickness, f.contact);
    const Rgb side{col.r * 0.85, col.g * 0.85, col.b * 0.88};
    const double hz = 0.5 * shape->thickness;
    const auto& poly = shape->polygon_f;
    const size_t m = poly.size();
    auto top = [&](size_t i) { return Vec3(c + R * Vec3(poly[i].x(), poly[i].y(), -hz)); };
    auto bot = [&](size_t i) { return Vec3(c + R * Vec3(poly[i].x(), poly[i].y(), hz)); };
    const Vec3 up = R * Vec3(0.0, 0.0, -1.0);
    const Vec3 t0 = top(0);
    for (size_t i = 1; i + 1 < m; ++i)
      batch.triangle(t0, top(i), top(i + 1), up, col);
    for (size_t i = 0; i < m; ++i) {
      const size_t j = (i + 1) % m;
      const Vec2 e = poly[j] - poly[i];
      Vec2 n2(e.y(), -e.x());
      if (n2.dot(poly[i] + poly[j]) < 0.0) n2 = -n2;  // outward from the centroid (convex)
      const Vec3 nrm = R * Vec3(n2.x(), n2.y(), 0.0).normalized();
      const Vec3 a = top(i), b = top(j), d = bot(j), g = bot(i);
      batch.triangle(a, b, d, nrm, side);
      batch.triangle(a, d, g, nrm, side);
    }
  }
  draw(batch, true);

  // water: translucent, after the opaque layers: the plane z = 0 in calm water, without writing
  // depth; in waves the recorded surface, then the plane beyond it
  batch.clear();
  if (!frame.water.empty()) {
    draw_waves(frame.water, origin, style, positions_, colors_, indices_);
  } else {
    const double ext = 4000.0;
    const Vec3 z(0.0, 0.0, -origin.z());
    const Vec3 nrm(0.0, 0.0, -1.0);
    const Vec3 a = z + Vec3(-ext, -ext, 0.0), b = z + Vec3(ext, -ext, 0.0);
    const Vec3 d = z + Vec3(ext, ext, 0.0), g = z + Vec3(-ext, ext, 0.0);
    batch.triangle(a, b, d, nrm, style.water);
    batch.triangle(a, d, g, nrm, style.water);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glDisable(GL_LIGHTING);
    glDisable(GL_COLOR_MATERIAL);
    glColor4f(float(style.water.r), float(style.water.g), float(style.water.b),
              float(style.water_alpha));
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, batch.p.data());
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glDisableClientState(GL_VERTEX_ARRAY);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  // arrows: ribbons facing the camera, drawn over everything
  batch.clear();
  for (const Arrow& a : arrows) {
    const Vec3 from = a.from_n - origin, to = a.to_n - origin;
    const Vec3 d = to - from;
    const double len = d.norm();
    if (len <= 1e-9) continue;
    const Vec3 view_dir =
        camera.orthographic ? Vec3(camera.target_n - camera.eye_n) : Vec3(a.from_n - camera.eye_n);
    Vec3 side = d.cross(view_dir);
    if (side.norm() < 1e-9) continue;  // pointing at the camera
    side.normalize();
    const double m_per_px = camera.orthographic
                                ? 2.0 * camera.half_height / height_
                                : 2.0 * std::tan(0.5 * camera.fov_y) * view_dir.norm() / height_;
    const double w = 0.5 * a.width_px * m_per_px;
    const double head = std::min(0.35 * len, 4.5 * a.width_px * m_per_px);
    const Vec3 u = d / len, base = to - head * u;
    const Vec3 nrm = -view_dir.normalized();
    batch.triangle(from + w * side, base + w * side, base - w * side, nrm, a.color);
    batch.triangle(from + w * side, base - w * side, from - w * side, nrm, a.color);
    batch.triangle(base + 2.6 * w * side, to, base - 2.6 * w * side, nrm, a.color);
  }
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_COLOR_MATERIAL);
  draw(batch, false);
  glFinish();

  // resolve: box filter the supersampled buffer, flip to row 0 at the top
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgba.resize(size_t(width_) * size_t(height_) * 4);
  const uint8_t* src = context_->pixels();
  const int s = supersample_;
  const int norm = s * s;
  for (int y = 0; y < height_; ++y) {
    uint8_t* out = img.rgba.data() + size_t(y) * size_t(width_) * 4;
    const int sy0 = (height_ - 1 - y) * s;
    for (int x = 0; x < width_; ++x) {
      int acc[3] = {0, 0, 0};
      for (int dy = 0; dy < s; ++dy) {
        const uint8_t* row = src + (size_t(sy0 + dy) * size_t(W) + size_t(x * s)) * 4;
        for (int dx = 0; dx < s; ++dx) {
          acc[0] += row[4 * dx];
          acc[1] += row[4 * dx + 1];
          acc[2] += row[4 * dx + 2];
        }
      }
      out[4 * x] = uint8_t((acc[0] + norm / 2) / norm);
      out[4 * x + 1] = uint8_t((acc[1] + norm / 2) / norm);
      out[4 * x + 2] = uint8_t((acc[2] + norm / 2) / norm);
      out[4 * x + 3] = 255;
    }
  }
  return img;
}

}  // namespace iceload::render
