#include "iceload/simulator/ice_field.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "iceload/estimator/error.hpp"
#include "iceload/simulator/random.hpp"

namespace iceload::sim {

namespace {

double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Andrew's monotone chain; counter-clockwise, no collinear points.
std::vector<Vec2> convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0)
      --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0)
      --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// Power-law number density ∝ d^−α on [a, b], by inversion.
double sample_size(Rng& rng, double a, double b, double alpha) {
  const double u = rng.uniform();
  if (std::abs(alpha - 1.0) < 1e-9) return a * std::pow(b / a, u);
  const double e = 1.0 - alpha;
  return std::pow(std::pow(a, e) + u * (std::pow(b, e) - std::pow(a, e)), 1.0 / e);
}

// A random convex polygon of area π d²/4 about its centroid.
std::vector<Vec2> random_polygon(Rng& rng, const IceFieldParams& p, double d) {
  const int n =
      rng.uniform_int(std::max(3, p.vertices_min), std::max(p.vertices_min, p.vertices_max));
  const double phase = rng.uniform(0.0, 2.0 * kPi);
  std::vector<Vec2> pts;
  for (int k = 0; k < n; ++k) {
    const double th = phase + 2.0 * kPi * (k + 0.8 * (rng.uniform() - 0.5)) / n;
    const double r = 0.5 * d * (1.0 + 0.3 * (2.0 * rng.uniform() - 1.0));
    pts.emplace_back(r * std::cos(th), r * std::sin(th));
  }
  std::vector<Vec2> hull = convex_hull(pts);
  const PolygonMoments m = polygon_moments(hull);
  const double scale = std::sqrt(0.25 * kPi * d * d / m.area);
  for (Vec2& v : hull)
    v = (v - m.centroid) * scale;
  return hull;
}

double circumradius(const std::vector<Vec2>& poly) {
  double r = 0.0;
  for (const Vec2& v : poly)
    r = std::max(r, v.norm());
  return r;
}

// Normal thickness truncated to ±2σ (and ≥ 0.1 m), by rejection.
double sample_thickness(Rng& rng, const IceFieldParams& p) {
  const double lo = std::max(0.1, p.thickness_mean - 2.0 * p.thickness_std);
  const double hi = p.thickness_mean + 2.0 * p.thickness_std;
  for (int k = 0; k < 64; ++k) {
    const double h = p.thickness_mean + p.thickness_std * rng.normal();
    if (h >= lo && h <= hi) return h;
  }
  return std::clamp(p.thickness_mean, lo, hi);
}

// ∫_a^b d^e dd.
double power_integral(double a, double b, double e) {
  if (std::abs(e + 1.0) < 1e-9) return std::log(b / a);
  return (std::pow(b, e + 1.0) - std::pow(a, e + 1.0)) / (e + 1.0);
}

// Mean floe area π E[d²]/4 of the power-law size distribution on [min, max].
double mean_floe_area(const IceFieldParams& p) {
  const double a = p.floe_size_min, b = p.floe_size_max, al = p.size_exponent;
  if (b - a < 1e-9 * b) return 0.25 * kPi * a * a;
  return 0.25 * kPi * power_integral(a, b, 2.0 - al) / power_integral(a, b, -al);
}

// Sutherland-Hodgman clip of a convex polygon to the half-plane n·x ≤ c (orientation kept).
std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& poly, const Vec2& n, double c) {
  std::vector<Vec2> out;
  const size_t m = poly.size();
  for (size_t k = 0; k < m; ++k) {
    const Vec2& a = poly[k];
    const Vec2& b = poly[(k + 1) % m];
    const double da = n.dot(a) - c, db = n.dot(b) - c;
    if (da <= 0.0) out.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0))
      out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

// Drops vertices of a convex counter-clockwise polygon while it has more than `max_vertices` or
// an edge shorter than `min_edge`, each time the vertex whose removal cuts the least area (the
// triangle with its neighbours). Removing a vertex of a convex polygon keeps it convex and
// inside the original.
void simplify_convex(std::vector<Vec2>& poly, int max_vertices, double min_edge) {
  while (poly.size() > 3) {
    const size_t m = poly.size();
    auto cut = [&](size_t k) {
      const Vec2& a = poly[(k + m - 1) % m];
      const Vec2& b = poly[(k + 1) % m];
      return 0.5 * std::abs(cross2(poly[k] - a, b - a));
    };
    size_t drop = m;
    if (static_cast<int>(m) > max_vertices) {
      drop = 0;
      for (size_t k = 1; k < m; ++k)
        if (cut(k) < cut(drop)) drop = k;
    } else {
      for (size_t k = 0; k < m && drop == m; ++k) {
        if ((poly[(k + 1) % m] - poly[k]).norm() < min_edge) {
          drop = cut(k) <= cut((k + 1) % m) ? k : (k + 1) % m;
        }
      }
    }
    if (drop == m) return;
    poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(drop));
  }
}

}  // namespace

double FloeSpec::area() const {
  return polygon_moments(polygon).area;
}

PolygonMoments polygon_moments(const std::vector<Vec2>& poly) {
  PolygonMoments m;
  double A = 0.0, cx = 0.0, cy = 0.0, ixx = 0.0, iyy = 0.0, ixy = 0.0;
  const size_t n = poly.size();
  for (size_t k = 0; k < n; ++k) {
    const Vec2& a = poly[k];
    const Vec2& b = poly[(k + 1) % n];
    const double c = cross2(a, b);
    A += 0.5 * c;
    cx += (a.x() + b.x()) * c / 6.0;
    cy += (a.y() + b.y()) * c / 6.0;
    ixx += (a.y() * a.y() + a.y() * b.y() + b.y() * b.y()) * c / 12.0;
    iyy += (a.x() * a.x() + a.x() * b.x() + b.x() * b.x()) * c / 12.0;
    ixy += (a.x() * b.y() + 2.0 * a.x() * a.y() + 2.0 * b.x() * b.y() + b.x() * a.y()) * c / 24.0;
  }
  m.area = A;
  if (A != 0.0) m.centroid = Vec2(cx / A, cy / A);
  // Parallel-axis shift to the centroid.
  m.Ixx = ixx - A * m.centroid.y() * m.centroid.y();
  m.Iyy = iyy - A * m.centroid.x() * m.centroid.x();
  m.Ixy = ixy - A * m.centroid.x() * m.centroid.y();
  return m;
}

bool polygons_overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double gap) {
  // Separating-axis test on the edge normals of both polygons, with the gap as clearance.
  for (const auto* poly : {&a, &b}) {
    const size_t n = poly->size();
    for (size_t k = 0; k < n; ++k) {
      const Vec2 e = (*poly)[(k + 1) % n] - (*poly)[k];
      const Vec2 axis = Vec2(e.y(), -e.x()).normalized();
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const Vec2& v : a) {
        const double s = axis.dot(v);
        amin = std::min(amin, s), amax = std::max(amax, s);
      }
      for (const Vec2& v : b) {
        const double s = axis.dot(v);
        bmin = std::min(bmin, s), bmax = std::max(bmax, s);
      }
      if (amax + gap <= bmin || bmax + gap <= amin) return false;
    }
  }
  return true;
}

namespace {

// A polygon prepared for polygons_overlap's test: its edge normals and its own extent along each,
// computed (when first needed) exactly as polygons_overlap computes them.
class SatPolygon {
 public:
  static constexpr size_t kMax = 16;  // larger polygons go to polygons_overlap itself
  // Refers to v's elements (which stay in place when the vector is moved).
  explicit SatPolygon(const std::vector<Vec2>& v) : v_(v.data()), n_(v.size()) {}
  std::span<const Vec2> vertices() const { return {v_, n_}; }
  size_t size() const { return n_; }
  // The unnormalised outward normal of edge k (cheap: to choose which axis to try first).
  Vec2 rough_normal(size_t k) const {
    const Vec2 e = v_[(k + 1) % n_] - v_[k];
    return Vec2(e.y(), -e.x());
  }
  // Whether q is inside, at least `depth` from every edge's line (either orientation).
  bool contains(const Vec2& q, double depth) const {
    int sign = 0;
    for (size_t k = 0; k < n_; ++k) {
      const Vec2 e = v_[(k + 1) % n_] - v_[k];
      const Vec2 w = q - v_[k];
      const double c = e.x() * w.y() - e.y() * w.x();  // |e| × distance from the edge's line
      const int sk = c > 0.0 ? 1 : -1;
      if (c * c <= depth * depth * e.squaredNorm() || (sign != 0 && sk != sign)) return false;
      sign = sk;
    }
    return n_ >= 3;
  }
  const Vec2& axis(size_t k) {
    prepare(k);
    return axis_[k];
  }
  double lo(size_t k) const { return lo_[k]; }  // after axis(k)
  double hi(size_t k) const { return hi_[k]; }
  void prepare_all() {
    for (size_t k = 0; k < size(); ++k)
      prepare(k);
  }

 private:
  void prepare(size_t k) {
    if (ready_[k]) return;
    const Vec2 e = v_[(k + 1) % n_] - v_[k];
    axis_[k] = Vec2(e.y(), -e.x()).normalized();
    double l = 1e300, h = -1e300;
    for (const Vec2& x : vertices()) {
      const double t = axis_[k].dot(x);
      l = std::min(l, t), h = std::max(h, t);
    }
    lo_[k] = l;
    hi_[k] = h;
    ready_[k] = true;
  }
  const Vec2* v_;
  size_t n_;
  std::array<Vec2, kMax> axis_;
  std::array<double, kMax> lo_{}, hi_{};
  std::array<bool, kMax> ready_{};
};

// polygons_overlap(a, b, gap) on prepared polygons: the same axes and the same arithmetic, so the
// same answer (overlap unless one of the axes separates them, whatever the order they are tried
// in). A common point inside both answers at once; otherwise the edge of each facing the other
// polygon's centre is tried first.
bool prepared_overlap(SatPolygon& a, const Vec2& ca, SatPolygon& b, const Vec2& cb, double gap) {
  auto separates = [&](SatPolygon& own, const SatPolygon& other, size_t k) {
    const Vec2& axis = own.axis(k);
    double lo = 1e300, hi = -1e300;
    for (const Vec2& x : other.vertices()) {
      const double t = axis.dot(x);
      lo = std::min(lo, t), hi = std::max(hi, t);
    }
    return own.hi(k) + gap <= lo || hi + gap <= own.lo(k);
  };
  auto facing = [](const SatPolygon& own, const Vec2& d) {
    size_t best = 0;
    double best_dot = own.rough_normal(0).dot(d);
    for (size_t k = 1; k < own.size(); ++k) {
      const double t = own.rough_normal(k).dot(d);
      if (t > best_dot) best = k, best_dot = t;
    }
    return best;
  };
  // A point at least 1 µm inside both is a proof of overlap: then along any unit axis each
  // interval reaches 1 µm past the point's projection on both sides, far beyond the round-off of
  // the projections (≈ 1e-11 m at 20 km from the origin), so no axis can separate them.
  for (const Vec2& q : {cb, ca, Vec2(0.5 * (ca + cb))}) {
    if (a.contains(q, 1e-6) && b.contains(q, 1e-6)) return true;
  }
  const size_t fa = facing(a, cb - ca), fb = facing(b, ca - cb);
  if (separates(a, b, fa) || separates(b, a, fb)) return false;
  for (size_t k = 0; k < a.size(); ++k) {
    if (k != fa && separates(a, b, k)) return false;
  }
  for (size_t k = 0; k < b.size(); ++k) {
    if (k != fb && separates(b, a, k)) return false;
  }
  return true;
}

}  // namespace

std::vector<FloeSpec> generate_tile(const IceFieldParams& p, uint64_t seed, int64_t i, int64_t j) {
  std::vector<FloeSpec> floes;
  if (!p.enabled || p.concentration <= 0.0) return floes;
  if (p.placement == FloePlacement::voronoi) {
    floes = generate_voronoi_tile(p, seed, i, j);
    std::erase_if(floes, [&](const FloeSpec& f) { return f.centre_ne.x() < p.edge_north; });
    return floes;
  }
  Rng rng(stream_seed(seed, 0x1CEF1E1Dull, static_cast<uint64_t>(i), static_cast<uint64_t>(j)));
  const double S = p.tile_size;
  const Vec2 origin(static_cast<double>(i) * S, static_cast<double>(j) * S);
  const double target = p.concentration * S * S;

  struct Placed {
    std::vector<Vec2> abs;
    Vec2 c;
    double r;
    SatPolygon sat;  // refers to abs
  };
  std::vector<Placed> placed;
  double covered = 0.0;

  auto thickness = [&]() { return sample_thickness(rng, p); };
  std::vector<Vec2> abs_buf, poly_buf;
  auto fits = [&](const std::vector<Vec2>& poly, double r, const Vec2& c) {
    if (c.x() - r < origin.x() + 0.5 * p.gap || c.x() + r > origin.x() + S - 0.5 * p.gap ||
        c.y() - r < origin.y() + 0.5 * p.gap || c.y() + r > origin.y() + S - 0.5 * p.gap) {
      return false;  // wholly inside the tile
    }
    std::vector<Vec2>& abs = abs_buf;  // reused: no allocation per candidate
    abs.resize(poly.size());
    for (size_t k = 0; k < poly.size(); ++k)
      abs[k] = c + poly[k];
    const bool prepared = abs.size() <= SatPolygon::kMax;
    SatPolygon sat(abs);
    for (Placed& q : placed) {
      if ((q.c - c).norm() >= q.r + r + p.gap) continue;
      if (prepared ? prepared_overlap(q.sat, q.c, sat, c, p.gap)
                   : polygons_overlap(q.abs, abs, p.gap)) {
        return false;
      }
    }
    return true;
  };
  auto place = [&](std::vector<Vec2> poly, double r, const Vec2& c) {
    std::vector<Vec2> abs(poly.size());
    for (size_t k = 0; k < poly.size(); ++k)
      abs[k] = c + poly[k];
    covered += polygon_moments(poly).area;
    floes.push_back({std::move(poly), c, thickness()});
    SatPolygon sat(abs);
    if (abs.size() <= SatPolygon::kMax) sat.prepare_all();
    placed.push_back({std::move(abs), c, r, sat});
  };
  // A floe of size d at up to `attempts` random positions; with `shrink`, where it does not fit
  // it is shrunk in 15 % steps (not below the minimum size) at the same position. Shrinking fills
  // the gaps between large floes that plain random sequential addition leaves (it jams at ≈ 0.55).
  auto try_place = [&](double d, int attempts, bool shrink) {
    const std::vector<Vec2> base = random_polygon(rng, p, d);
    for (int a = 0; a < attempts; ++a) {
      Vec2 c = origin + Vec2(rng.uniform(0.0, S), rng.uniform(0.0, S));
      if (shrink && !placed.empty() && (a % 2) == 1) {
        // Next to a placed floe: circumcircles overestimate polygons, so aim inside them.
        const Placed& q =
            placed[static_cast<size_t>(rng.uniform_int(0, static_cast<int>(placed.size()) - 1))];
        const double th = rng.uniform(0.0, 2.0 * kPi);
        const double dist = (q.r + 0.5 * d + p.gap) * rng.uniform(0.55, 1.0);
        c = q.c + dist * Vec2(std::cos(th), std::sin(th));
      }
      for (double f = 1.0; f * d >= p.floe_size_min * (1.0 - 1e-12); f *= 0.85) {
        std::vector<Vec2>& poly = poly_buf;  // reused: no allocation per trial
        poly.assign(base.begin(), base.end());
        for (Vec2& v : poly)
          v *= f;
        const double r = circumradius(poly);
        if (fits(poly, r, c)) {
          place(std::move(poly), r, c);
          return true;
        }
        if (!shrink) break;
      }
    }
    return false;
  };

  // Sizes for the target area, placed largest first.
  std::vector<double> sizes;
  for (double a = 0.0; a < target;) {
    const double d = sample_size(rng, p.floe_size_min, p.floe_size_max, p.size_exponent);
    sizes.push_back(d);
    a += 0.25 * kPi * d * d;
  }
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  for (double d : sizes) {
    if (covered >= target) break;
    try_place(d, 30, false);
  }
  // Fill the gaps with further draws until the concentration is met or nothing more fits.
  for (int failures = 0; covered < target && failures < 200;) {
    const double d = sample_size(rng, p.floe_size_min, p.floe_size_max, p.size_exponent);
    if (!try_place(d, 30, true)) ++failures;
  }
  // The ice edge: open water south of edge_north (floes are kept whole, by their centre).
  std::erase_if(floes, [&](const FloeSpec& f) { return f.centre_ne.x() < p.edge_north; });
  return floes;
}

double voronoi_concentration_limit(const IceFieldParams& p) {
  // λ taken at c = 1 (the most cells, the most perimeter): conservative for any c.
  const double sqrt_lambda = 1.0 / std::sqrt(mean_floe_area(p));
  return 1.0 - p.gap * (1.5 * 2.0 * sqrt_lambda + 2.0 / p.tile_size);
}

std::vector<FloeSpec> generate_voronoi_tile(const IceFieldParams& p, uint64_t seed, int64_t i,
                                            int64_t j) {
  std::vector<FloeSpec> floes;
  if (!p.enabled || p.concentration <= 0.0) return floes;
  // Its own stream (not the random placement's): the two placements are independent fields.
  Rng rng(stream_seed(seed, 0x7E55E11Aull, static_cast<uint64_t>(i), static_cast<uint64_t>(j)));
  const double S = p.tile_size;
  const Vec2 origin(static_cast<double>(i) * S, static_cast<double>(j) * S);
  const double c = p.concentration;

  // 1. Sizes for the target area, largest first.
  std::vector<double> sizes;
  double size_area = 0.0;
  while (size_area < c * S * S) {
    const double d = sample_size(rng, p.floe_size_min, p.floe_size_max, p.size_exponent);
    sizes.push_back(d);
    size_area += 0.25 * kPi * d * d;
  }
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  // 2. Disjoint seed disks (tile coordinates), wholly inside the tile, 60 tries each; a disk that
  // finds no room is left out (its area goes to the neighbouring cells).
  const double rho = std::min(1.0, std::sqrt(0.45 * S * S / size_area));
  struct Seed {
    Vec2 x;
    double w;  // power-diagram weight, r²
  };
  std::vector<Seed> seeds;
  for (double d : sizes) {
    const double r = std::min(0.5 * rho * d, 0.45 * S);
    for (int a = 0; a < 60; ++a) {
      const Vec2 x(rng.uniform(r, S - r), rng.uniform(r, S - r));
      bool free = true;
      for (const Seed& q : seeds) {
        const double rq = std::sqrt(q.w);
        if ((q.x - x).squaredNorm() < (r + rq) * (r + rq)) {
          free = false;
          break;
        }
      }
      if (free) {
        seeds.push_back({x, r * r});
        break;
      }
    }
  }
  // 3.-5. Power cells, inset by δ = gap/2: |x − p_k|² − w_k ≤ |x − p_m|² − w_m
  // ⇔ 2 (p_m − p_k)·x ≤ |p_m|² − |p_k|² + w_k − w_m; inset: the right side less δ |2 (p_m − p_k)|.
  const double delta = 0.5 * p.gap;
  std::vector<std::vector<Vec2>> cells;
  double inset_area = 0.0;
  for (size_t k = 0; k < seeds.size(); ++k) {
    std::vector<Vec2> cell = {Vec2(delta, delta), Vec2(S - delta, delta),
                              Vec2(S - delta, S - delta), Vec2(delta, S - delta)};
    for (size_t m = 0; m < seeds.size() && cell.size() >= 3; ++m) {
      if (m == k) continue;
      const Vec2 n = 2.0 * (seeds[m].x - seeds[k].x);
      const double rhs = seeds[m].x.squaredNorm() - seeds[k].x.squaredNorm() + seeds[k].w -
                         seeds[m].w - delta * n.norm();
      cell = clip_half_plane(cell, n, rhs);
    }
    if (cell.size() < 3) continue;  // inset away (a sliver narrower than the gap)
    simplify_convex(cell, std::max(3, p.cell_vertices_max), 0.05);
    const double A = polygon_moments(cell).area;
    if (!(A > 1e-6 * S * S)) continue;
    inset_area += A;
    cells.push_back(std::move(cell));
  }
  // 6. One scale for the tile: the floes' area is c S² exactly.
  const double s2 = c * S * S / inset_area;
  if (s2 > 1.0 + 1e-12) {
    throw InputError(fmt::format(
        "ice.concentration: {:.3f} does not fit tile ({}, {}) with the {:.2f} m gap (voronoi "
        "placement holds at most {:.3f} there); lower ice.concentration or ice.gap",
        c, i, j, p.gap, inset_area / (S * S)));
  }
  const double scale = std::sqrt(std::min(1.0, s2));
  for (std::vector<Vec2>& cell : cells) {
    const Vec2 g = polygon_moments(cell).centroid;
    for (Vec2& v : cell)
      v = (v - g) * scale;
    floes.push_back({std::move(cell), origin + g, sample_thickness(rng, p)});
  }
  return floes;
}

FloeLoad floe_load(const IceFieldParams& p, const FloeBody& b, double rho_w, double g,
                   const Vec3& c_n, const Mat3& R_nf, const Vec3& v_n, const Vec3& omega_n,
                   const WaterAt* water) {
  FloeLoad out;
  // The local surface: its elevation, its downward normal (η_n, η_e, 1)/|·| (the surface is
  // z = −η in NED) and the water's motion; calm water is the mean surface at rest.
  const double eta = water ? water->eta : 0.0;
  const Vec3 n_surface =
      water ? Vec3(water->slope_ne.x(), water->slope_ne.y(), 1.0).normalized() : Vec3::UnitZ();
  const Vec3 v_rel = water ? Vec3(v_n - water->velocity_n) : v_n;
  // The thickness axis, taken pointing down (a slab is symmetric: a flipped floe floats alike).
  Vec3 n = R_nf.col(2);
  if (n.dot(n_surface) < 0.0) n = -n;
  const double nz = std::max(n.z(), 0.2);  // a floe on its edge keeps a floor on cos(tilt)
  const double H = b.thickness / nz;       // vertical extent through the centroid
  const double s = std::clamp(c_n.z() + eta + 0.5 * H, 0.0, H);  // submerged vertical depth
  const double V = b.area * nz * s;  // horizontal section A cos(tilt) × s
  out.submerged_fraction = s / H;
  Vec3 F(0.0, 0.0, b.mass * g - rho_w * g * V);  // gravity and buoyancy (z down)
  // The waves' horizontal pressure gradient on the displaced water (Froude–Krylov).
  if (water) F.head<2>() += rho_w * V * water->acceleration_n.head<2>();
  Vec3 tau = Vec3::Zero();
  const bool floating = s > 0.0 && s < H;
  if (floating) {
    // Heave: stiffness ρ g A cos(tilt); linear damping at `damping_ratio` of critical.
    const double k_h = rho_w * g * b.area * nz;
    F.z() -= 2.0 * p.damping_ratio * std::sqrt(k_h * b.mass) * v_rel.z();
    // Roll/pitch restoring ρ g (I_wp − ∇ BG) in body axes, BG = (h − s_n)/2, s_n = s cos(tilt).
    const double BG = 0.5 * (b.thickness - s * nz);
    const double Cx = std::max(0.0, rho_w * g * (b.Iwp_x - V * BG));
    const double Cy = std::max(0.0, rho_w * g * (b.Iwp_y - V * BG));
    const Vec3 tilt_f = R_nf.transpose() * n.cross(n_surface);
    const Vec3 omega_f = R_nf.transpose() * omega_n;
    const double cx = 2.0 * p.damping_ratio * std::sqrt(Cx * b.inertia.x());
    const double cy = 2.0 * p.damping_ratio * std::sqrt(Cy * b.inertia.y());
    // n × n_surface is the rotation that rights the floe to the surface (either face down).
    tau += R_nf * Vec3(Cx * tilt_f.x() - cx * omega_f.x(), Cy * tilt_f.y() - cy * omega_f.y(), 0.0);
  }
  // Water drag: edge form drag and skin friction on the horizontal velocity, plate drag
  // vertically, skin and corner drag in yaw; all relative to the water.
  const double half_rho = 0.5 * rho_w;
  const Vec3 v_h(v_rel.x(), v_rel.y(), 0.0);
  const double speed_h = v_h.norm();
  const double wet = out.submerged_fraction;
  F -= half_rho * (p.form_drag * b.diameter * s + p.skin_drag * b.area * wet) * speed_h * v_h;
  F.z() -= half_rho * p.vertical_drag * b.area * std::abs(v_rel.z()) * v_rel.z();
  const double R = 0.5 * b.diameter;
  const double c_yaw = half_rho * p.skin_drag * 0.4 * kPi * std::pow(R, 5) * wet +
                       kPi * rho_w * 0.1 * p.form_drag * s * std::pow(R, 4);
  tau.z() -= c_yaw * std::abs(omega_n.z()) * omega_n.z();
  out.force_n = F;
  out.torque_n = tau;
  return out;
}

}  // namespace iceload::sim
