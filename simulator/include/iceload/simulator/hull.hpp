// The parametric icebreaker hull: lines, triangle mesh, hydrostatics and mass properties.
//
// Body axes (Fossen): x forward, y starboard, z down, origin at CO. CO is placed at the centre of
// gravity, which is put on the design waterplane (z = 0 is the still-water surface when the ship
// floats at its design draught) directly above the centre of buoyancy, so that the ship floats
// level at its design draught. The hull is closed (deck included) so that pressure integration
// over its wetted part is exact (Gauss).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/vessel.hpp"

namespace iceload::sim {

// What the estimator is not told: hull lines, the mass distribution and the heave/roll/pitch
// hydrodynamics. Surge, sway and yaw (added mass, eq. (36)) come from the VesselParams the
// simulator is given as truth. Defaults are documented assumptions for Oden (docs/simulator.md).
struct HullParams {
  double freeboard = 5.0;                 // m, waterline to deck at side
  double stem_angle = 25.0 * kDegToRad;   // bow profile to the waterplane: a flat spoon bow
  double flare_angle = 10.0 * kDegToRad;  // side slope from vertical (wider at the deck)
  double bilge_radius = 2.5;              // m
  double transom_depth = 3.0;             // m, depth of the stern bottom at the aft waterline end
  double stern_run = 35.0;                // m over which the bottom rises aft to the transom
  double transom_width = 0.40;            // transom half-breadth / (B/2)
  double bow_bluntness = 4.0;    // waterline super-ellipse exponent (2 = ellipse): wide bow
  double stern_bluntness = 1.0;  // run exponent (1 = straight taper)
  int stations = 48;             // mesh stations along x
  int side_points = 10;          // points per side of a section (deck to keel)
  int collision_pieces = 16;     // convex pieces of the Bullet compound shape

  // Mass distribution. Yaw uses ShipParticulars::yaw_radius_of_gyration.
  double roll_radius_of_gyration = 0.36;   // k_xx / B (typical 0.35-0.40 B)
  double pitch_radius_of_gyration = 0.25;  // k_yy / L_oa

  // Added mass beyond the paper's surge/sway/yaw: fractions of the rigid-body term.
  double added_mass_heave = 1.0;     // A33 / m (strip theory for a full, flat section: 0.8-1.5)
  double added_inertia_roll = 0.20;  // A44 / I_xx (typical 0.1-0.3)
  double added_inertia_pitch = 1.0;  // A55 / I_yy (follows heave)

  // Heave/roll/pitch damping: linear part as a fraction of critical damping (with added mass),
  // quadratic part as drag coefficients. Surge/sway/yaw damping are eq. (36).
  double heave_damping_ratio = 0.20;
  double roll_damping_ratio = 0.05;
  double pitch_damping_ratio = 0.20;
  double heave_drag_coefficient = 1.0;  // Z = -½ ρ C A_wp |w| w
  double roll_drag_coefficient = 0.05;  // K = -½ ρ C L_WL B⁴/32 |p| p (flat-bottom strip drag)

  // Heights of the load centres that give roll and pitch moments (not in eqs. (35), (37)).
  double shaft_depth = 5.5;          // m below CO: propeller thrust and rudder force act here
  double wind_centre_height = 10.0;  // m above CO: centre of the lateral wind area
};

// A closed triangle mesh in body axes (m); triangles counter-clockwise seen from outside.
struct HullMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  // Convex pieces (point clouds, body axes) whose union covers the hull: Bullet's compound shape.
  std::vector<std::vector<Vec3>> convex_pieces;
};

// Hydrostatic properties of the mesh floating level with CO at depth `sinkage` (m): the
// waterplane is the body plane z = −sinkage.
struct Hydrostatics {
  double volume = 0.0;                      // ∇, m³
  Vec3 centre_of_buoyancy = Vec3::Zero();   // body axes
  double waterplane_area = 0.0;             // A_wp, m²
  Vec3 centre_of_flotation = Vec3::Zero();  // body axes (z = waterplane)
  double transverse_inertia = 0.0;          // I_T = ∫ y² dA about the centre of flotation, m⁴
  double longitudinal_inertia = 0.0;        // I_L = ∫ (x − x_F)² dA, m⁴
  double gm_transverse = 0.0;               // GM_T = BM_T − (z_B − z_G), z_G = 0 (CO)
  double gm_longitudinal = 0.0;
};

// Mass matrix data: rigid body at CO (= CG), added mass diagonal.
struct MassProperties {
  double mass = 0.0;
  Vec3 inertia = Vec3::Zero();        // I_xx, I_yy, I_zz about CO
  Vec3 added_mass = Vec3::Zero();     // A11, A22, A33
  Vec3 added_inertia = Vec3::Zero();  // A44, A55, A66
  Mat6 M_RB() const;
  Mat6 M_A() const;
};

// Build the Oden-like hull: lines from the particulars and HullParams, with the waterline fullness
// tuned so that the displaced volume at the design draught is mass / ρ_w, and x shifted so that
// the centre of buoyancy is at CO (level trim).
HullMesh make_hull_mesh(const VesselParams& vessel, const HullParams& hull);

// Waterplane and submerged-volume properties of the mesh at rest, level, lowered by `sinkage` (m).
Hydrostatics hydrostatics(const HullMesh& mesh, double sinkage = 0.0);

MassProperties mass_properties(const VesselParams& vessel, const HullParams& hull);

// Hydrostatic pressure load (buoyancy) on the wetted part of the mesh: force and moment about CO
// in body axes, −∫ p n dA with p = ρ g max(depth, 0), at position p_n (CO, NED) and attitude R_nb.
// Exact for the (piecewise linear) mesh: triangles are clipped at the free surface.
Vec6 pressure_load(const HullMesh& mesh, const Vec3& p_n, const Mat3& R_nb, double rho, double g);
// The same for any pressure given as a head h_i (m, p = ρ g max(h, 0)) at each vertex, linear
// over each triangle and clipped where h = 0: with h the depth it is the hydrostatic load; with
// the depth plus a wave's dynamic head, hydrostatics and Froude–Krylov together (seaway.hpp).
Vec6 pressure_load_heads(const HullMesh& mesh, std::span<const double> head, double rho, double g);

}  // namespace iceload::sim
