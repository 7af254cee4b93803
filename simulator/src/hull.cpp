#include "iceload/simulator/hull.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "iceload/estimator/error.hpp"

namespace iceload::sim {

namespace {

// The lines before the longitudinal shift that puts the centre of buoyancy at CO.
struct Lines {
  double L_wl, half_B, T, F;
  double tan_stem, tan_flare, bilge, z_t, run, f_t, n_bow, n_stern;
  double x_fw, x_aw, x_fd, x_ad, o_a;
  double fullness;  // tuned: scales the waterline taper exponents

  // Bow profile: x of the stem at depth z (z down, −F ≤ z ≤ T).
  double x_fore(double z) const { return x_fw - z / tan_stem; }
  // Stern profile: overhang above the waterline, vertical transom to z_t, buttock rising aft.
  double x_aft(double z) const {
    if (z <= 0.0) return o_a > 0.0 ? x_aw - o_a * (-z / F) : x_aw;
    if (z <= z_t) return x_aw;
    return x_aw + run * (z - z_t) / (T - z_t);
  }
  // Deepest hull point (section bottom) at station x.
  double z_bottom(double x) const {
    double z_fwd = T;
    if (x > x_fore(T)) z_fwd = (x_fw - x) * tan_stem;
    double z_aft = T;
    if (x < x_aw) {
      z_aft = o_a > 0.0 ? -F * (x_aw - x) / o_a : z_t;
    } else if (x < x_aw + run) {
      z_aft = z_t + (x - x_aw) / run * (T - z_t);
    }
    return std::clamp(std::min(z_fwd, z_aft), -F, T);
  }
  // Half-breadth at (x, z) before the bilge rounding.
  double half_breadth(double x, double z) const {
    const double b0 = half_B - z * tan_flare;  // flare: wider above the waterline
    const double xf = x_fore(z), xa = x_aft(z);
    // Entrance and run lengths are fixed; the tuned fullness scales the taper exponents
    // (below 1 the waterlines become hollow, above 1 full).
    const double entrance = 0.50 * L_wl, runl = 0.45 * L_wl;
    const double nb = n_bow * fullness, ns = n_stern * fullness;
    double taper_f = 1.0, taper_a = 1.0;
    const double xpf = xf - entrance;
    if (x > xpf) {
      const double xi = std::clamp((x - xpf) / entrance, 0.0, 1.0);
      taper_f = std::pow(std::max(0.0, 1.0 - std::pow(xi, nb)), 1.0 / nb);
    }
    const double xpa = xa + runl;
    if (x < xpa) {
      const double xi = std::clamp((xpa - x) / runl, 0.0, 1.0);
      taper_a = 1.0 - (1.0 - f_t) * std::pow(xi, ns);
    }
    return std::max(0.0, b0 * std::min(taper_f, taper_a));
  }
  // Half-breadth with the bilge rounded off above the section bottom z_b.
  double section_half_breadth(double x, double z, double z_b) const {
    double b = half_breadth(x, std::min(z, z_b));
    const double d = z_b - z;
    if (d < bilge) {
      const double s = 1.0 - d / bilge;
      b -= bilge * (1.0 - std::sqrt(std::max(0.0, 1.0 - s * s)));
    }
    return std::max(0.0, b);
  }
};

Lines make_lines(const VesselParams& v, const HullParams& h) {
  const ShipParticulars& s = v.ship;
  Lines L{};
  L.L_wl = s.length_waterline;
  L.half_B = 0.5 * s.beam;
  L.T = s.draught;
  L.F = h.freeboard;
  L.tan_stem = std::tan(h.stem_angle);
  L.tan_flare = std::tan(h.flare_angle);
  L.bilge = h.bilge_radius;
  L.z_t = std::min(h.transom_depth, 0.9 * s.draught);
  L.run = h.stern_run;
  L.f_t = h.transom_width;
  L.n_bow = h.bow_bluntness;
  L.n_stern = h.stern_bluntness;
  L.x_fw = 0.5 * s.length_waterline;
  L.x_aw = -0.5 * s.length_waterline;
  const double o_f = h.freeboard / L.tan_stem;
  L.o_a = std::max(0.0, s.length_overall - s.length_waterline - o_f);
  L.x_fd = L.x_fw + o_f;
  L.x_ad = L.x_aw - L.o_a;
  L.fullness = 1.0;
  return L;
}

HullMesh build_mesh(const Lines& L, const HullParams& h) {
  HullMesh mesh;
  const int N = std::max(h.stations, 8);
  const int K = std::max(h.side_points, 4);
  const int ring = 2 * K + 1;  // port deck → keel → starboard deck
  for (int i = 0; i < N; ++i) {
    // Cosine spacing: stations crowd at the ends where the lines curve fastest.
    const double c = 0.5 * (1.0 - std::cos(kPi * i / (N - 1)));
    const double x = L.x_ad + (L.x_fd - L.x_ad) * c;
    const double z_b = L.z_bottom(x);
    std::vector<Vec3> side(static_cast<size_t>(K));
    for (int j = 0; j < K; ++j) {
      const double tau = std::sin(0.5 * kPi * j / (K - 1));  // crowd towards the bilge
      const double z = -L.F + (z_b + L.F) * tau;
      side[static_cast<size_t>(j)] = Vec3(x, L.section_half_breadth(x, z, z_b), z);
    }
    for (int j = 0; j < K; ++j) {
      const Vec3& p = side[static_cast<size_t>(j)];
      mesh.vertices.emplace_back(p.x(), -p.y(), p.z());
    }
    mesh.vertices.emplace_back(x, 0.0, z_b);
    for (int j = K - 1; j >= 0; --j)
      mesh.vertices.push_back(side[static_cast<size_t>(j)]);
  }
  auto id = [&](int i, int m) { return i * ring + m; };
  for (int i = 0; i + 1 < N; ++i) {
    for (int m = 0; m + 1 < ring; ++m) {
      // Mirror-symmetric diagonals, so that port and starboard surfaces are mirror images.
      if (m < K) {
        mesh.triangles.push_back({id(i, m), id(i, m + 1), id(i + 1, m + 1)});
        mesh.triangles.push_back({id(i, m), id(i + 1, m + 1), id(i + 1, m)});
      } else {
        mesh.triangles.push_back({id(i, m), id(i, m + 1), id(i + 1, m)});
        mesh.triangles.push_back({id(i, m + 1), id(i + 1, m + 1), id(i + 1, m)});
      }
    }
    // Deck: starboard deck edge (m = ring − 1) to port deck edge (m = 0).
    mesh.triangles.push_back({id(i, ring - 1), id(i, 0), id(i + 1, 0)});
    mesh.triangles.push_back({id(i, ring - 1), id(i + 1, 0), id(i + 1, ring - 1)});
  }
  for (int m = 1; m + 1 < ring; ++m) {  // end caps (zero area where the section degenerates)
    mesh.triangles.push_back({id(0, 0), id(0, m + 1), id(0, m)});
    mesh.triangles.push_back({id(N - 1, 0), id(N - 1, m), id(N - 1, m + 1)});
  }
  // Orient outward: the enclosed volume must come out positive.
  double vol6 = 0.0;
  for (const auto& t : mesh.triangles) {
    vol6 += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  if (vol6 < 0.0) {
    for (auto& t : mesh.triangles)
      std::swap(t[1], t[2]);
  }
  // Convex pieces: contiguous groups of stations sharing their boundary stations.
  const int P = std::clamp(h.collision_pieces, 1, N - 1);
  for (int k = 0; k < P; ++k) {
    const int i0 = k * (N - 1) / P, i1 = (k + 1) * (N - 1) / P;
    std::vector<Vec3> pts;
    for (int i = i0; i <= i1; ++i) {
      for (int m = 0; m < ring; ++m)
        pts.push_back(mesh.vertices[static_cast<size_t>(id(i, m))]);
    }
    mesh.convex_pieces.push_back(std::move(pts));
  }
  return mesh;
}

// Sutherland–Hodgman clip of a triangle to the wetted side (depth ζ > 0); returns the number of
// polygon vertices (≤ 4) and, when the triangle is cut, the waterline segment.
struct Clip {
  std::array<Vec3, 4> p;
  std::array<double, 4> zeta;
  int n = 0;
  bool cut = false;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  // cut segment (unordered)
};

Clip clip_wetted(const std::array<Vec3, 3>& v, const std::array<double, 3>& z) {
  Clip c;
  int n_cut = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const bool in_i = z[i] > 0.0, in_j = z[j] > 0.0;
    if (in_i) {
      c.p[c.n] = v[i];
      c.zeta[c.n++] = z[i];
    }
    if (in_i != in_j) {
      const double s = z[i] / (z[i] - z[j]);
      const Vec3 q = v[i] + s * (v[j] - v[i]);
      c.p[c.n] = q;
      c.zeta[c.n++] = 0.0;
      (n_cut++ == 0 ? c.a : c.b) = q;
    }
  }
  c.cut = n_cut == 2;
  return c;
}

}  // namespace

Mat6 MassProperties::M_RB() const {
  Mat6 M = Mat6::Zero();
  M.diagonal() << mass, mass, mass, inertia.x(), inertia.y(), inertia.z();
  return M;
}

Mat6 MassProperties::M_A() const {
  Mat6 M = Mat6::Zero();
  M.diagonal() << added_mass.x(), added_mass.y(), added_mass.z(), added_inertia.x(),
      added_inertia.y(), added_inertia.z();
  return M;
}

Hydrostatics hydrostatics(const HullMesh& mesh, double sinkage) {
  Hydrostatics hs;
  double V = 0.0, Mx = 0.0, My = 0.0, Mz = 0.0;  // ∫ dV, ∫ x dV, ∫ y dV, ∫ ζ dV
  double A = 0.0, Sx = 0.0, Sy = 0.0, Ixx = 0.0, Iyy = 0.0;  // waterplane by Green's theorem
  for (const auto& t : mesh.triangles) {
    const std::array<Vec3, 3> v = {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
    const std::array<double, 3> z = {v[0].z() + sinkage, v[1].z() + sinkage, v[2].z() + sinkage};
    const Vec3 n_area = 0.5 * (v[1] - v[0]).cross(v[2] - v[0]);
    const Clip c = clip_wetted(v, z);
    for (int k = 1; k + 1 < c.n; ++k) {
      // Divergence theorem over the wetted surface; the waterplane lid (ζ = 0) adds nothing.
      const std::array<int, 3> q = {0, k, k + 1};
      const Vec3 na = 0.5 * (c.p[q[1]] - c.p[q[0]]).cross(c.p[q[2]] - c.p[q[0]]);
      double sz = 0.0, szz = 0.0, sxz = 0.0, syz = 0.0, sx = 0.0, sy = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double za = c.zeta[q[a]];
        sz += za;
        szz += za * za;
        sxz += c.p[q[a]].x() * za;
        syz += c.p[q[a]].y() * za;
        sx += c.p[q[a]].x();
        sy += c.p[q[a]].y();
      }
      V += na.z() * sz / 3.0;                 // ∮ ζ n_z dA
      Mz += na.z() * (szz + sz * sz) / 24.0;  // ∮ ½ ζ² n_z dA, ∫ζ² dA = A/12 (Σζ² + (Σζ)²)
      Mx += na.z() * (sxz + sx * sz) / 12.0;  // ∮ x ζ n_z dA
      My += na.z() * (syz + sy * sz) / 12.0;
    }
    if (c.cut) {
      // Orient the waterline segment along e_z × n (a consistent circulation), then Green.
      Vec3 P = c.a, Q = c.b;
      if ((Q - P).dot(Vec3::UnitZ().cross(n_area)) < 0.0) std::swap(P, Q);
      const double cr = P.x() * Q.y() - Q.x() * P.y();
      A += 0.5 * cr;
      Sx += (P.x() + Q.x()) * cr / 6.0;
      Sy += (P.y() + Q.y()) * cr / 6.0;
      Ixx += (P.y() * P.y() + P.y() * Q.y() + Q.y() * Q.y()) * cr / 12.0;
      Iyy += (P.x() * P.x() + P.x() * Q.x() + Q.x() * Q.x()) * cr / 12.0;
    }
  }
  if (A < 0.0) {
    A = -A, Sx = -Sx, Sy = -Sy, Ixx = -Ixx, Iyy = -Iyy;
  }
  hs.volume = V;
  if (V > 0.0) hs.centre_of_buoyancy = Vec3(Mx / V, My / V, Mz / V - sinkage);
  hs.waterplane_area = A;
  if (A > 0.0) {
    hs.centre_of_flotation = Vec3(Sx / A, Sy / A, -sinkage);
    hs.transverse_inertia = Ixx - A * hs.centre_of_flotation.y() * hs.centre_of_flotation.y();
    hs.longitudinal_inertia = Iyy - A * hs.centre_of_flotation.x() * hs.centre_of_flotation.x();
  }
  if (V > 0.0) {
    // GM = BM − (z_B − z_G) with z down and G at CO (z_G = 0).
    hs.gm_transverse = hs.transverse_inertia / V - hs.centre_of_buoyancy.z();
    hs.gm_longitudinal = hs.longitudinal_inertia / V - hs.centre_of_buoyancy.z();
  }
  return hs;
}

Vec6 pressure_load(const HullMesh& mesh, const Vec3& p_n, const Mat3& R_nb, double rho, double g) {
  // Depth of a body point: ζ = d + (R_nb r)_z, linear in r; once per vertex.
  const Vec3 down_b = R_nb.row(2).transpose();
  const double d0 = p_n.z();
  thread_local std::vector<double> depth;
  depth.resize(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    depth[i] = d0 + down_b.dot(mesh.vertices[i]);
  return pressure_load_heads(mesh, depth, rho, g);
}

Vec6 pressure_load_heads(const HullMesh& mesh, std::span<const double> depth, double rho,
                         double g) {
  Vec3 F = Vec3::Zero(), M = Vec3::Zero();
  // −∫ p n dA with p linear: p̄ A n; moment −(∫ p r dA) × n, ∫ζ r dA = A/12 (Σζ_i r_i + Σζ Σr).
  auto add = [&](const Vec3& a, const Vec3& b, const Vec3& e, double za, double zb, double ze) {
    const Vec3 na = 0.5 * (b - a).cross(e - a);
    const double sz = za + zb + ze;
    F -= (sz / 3.0) * na;
    const Vec3 zr = (za * a + zb * b + ze * e + sz * (a + b + e)) / 12.0;
    M -= zr.cross(na);
  };
  for (const auto& t : mesh.triangles) {
    const std::array<double, 3> z = {depth[t[0]], depth[t[1]], depth[t[2]]};
    if (z[0] <= 0.0 && z[1] <= 0.0 && z[2] <= 0.0) continue;
    const Vec3& v0 = mesh.vertices[t[0]];
    const Vec3& v1 = mesh.vertices[t[1]];
    const Vec3& v2 = mesh.vertices[t[2]];
    if (z[0] > 0.0 && z[1] > 0.0 && z[2] > 0.0) {  // wholly wet: the triangle itself
      add(v0, v1, v2, z[0], z[1], z[2]);
      continue;
    }
    const Clip c = clip_wetted({v0, v1, v2}, z);
    for (int k = 1; k + 1 < c.n; ++k)
      add(c.p[0], c.p[k], c.p[k + 1], c.zeta[0], c.zeta[k], c.zeta[k + 1]);
  }
  Vec6 tau;
  tau << rho * g * F, rho * g * M;
  return tau;
}

HullMesh make_hull_mesh(const VesselParams& vessel, const HullParams& hull) {
  Lines L = make_lines(vessel, hull);
  const double target = vessel.ship.mass / vessel.env.water_density;
  // The displaced volume grows with the fullness exponent: bisect it.
  double lo = 4.0, hi = 0.15;
  L.fullness = lo;
  const double v_full = hydrostatics(build_mesh(L, hull)).volume;
  L.fullness = hi;
  const double v_fine = hydrostatics(build_mesh(L, hull)).volume;
  if (!(target <= v_full && target >= v_fine)) {
    throw InputError(fmt::format(
        "hull: displacement {:.0f} m³ is not reachable with these lines ({:.0f}-{:.0f} m³); "
        "check mass, length, beam, draught and hull parameters",
        target, v_fine, v_full));
  }
  for (int it = 0; it < 60; ++it) {
    L.fullness = 0.5 * (lo + hi);
    const double V = hydrostatics(build_mesh(L, hull)).volume;
    (V > target ? lo : hi) = L.fullness;
  }
  L.fullness = 0.5 * (lo + hi);
  HullMesh mesh = build_mesh(L, hull);
  // CO above the centre of buoyancy: level trim at the design draught.
  const double x_b = hydrostatics(mesh).centre_of_buoyancy.x();
  for (Vec3& p : mesh.vertices)
    p.x() -= x_b;
  for (auto& piece : mesh.convex_pieces) {
    for (Vec3& p : piece)
      p.x() -= x_b;
  }
  return mesh;
}

MassProperties mass_properties(const VesselParams& vessel, const HullParams& hull) {
  const ShipParticulars& s = vessel.ship;
  MassProperties mp;
  mp.mass = s.mass;
  const double kxx = hull.roll_radius_of_gyration * s.beam;
  const double kyy = hull.pitch_radius_of_gyration * s.length_overall;
  mp.inertia = Vec3(s.mass * kxx * kxx, s.mass * kyy * kyy, s.yaw_inertia_rigid());
  mp.added_mass = Vec3(s.added_mass_surge, s.added_mass_sway, hull.added_mass_heave) * s.mass;
  mp.added_inertia =
      Vec3(hull.added_inertia_roll * mp.inertia.x(), hull.added_inertia_pitch * mp.inertia.y(),
           s.added_inertia_yaw * mp.inertia.z());
  return mp;
}

}  // namespace iceload::sim
