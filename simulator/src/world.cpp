#include "iceload/simulator/world.hpp"

#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <btBulletDynamicsCommon.h>
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/simulator/random.hpp"
#include "narrowphase.hpp"

namespace iceload::sim {

double command_at(const std::vector<CommandPoint>& schedule, double t) {
  double value = schedule.empty() ? 0.0 : schedule.front().value;
  for (const CommandPoint& c : schedule) {
    if (c.t <= t) value = c.value;
  }
  return value;
}

const std::vector<std::string>& motion_columns() {
  static const std::vector<std::string> c = {"n",  "e",  "d",  "roll",   "pitch",  "yaw",
                                             "u",  "v",  "w",  "p",      "q",      "r",
                                             "ax", "ay", "az", "alphax", "alphay", "alphaz"};
  return c;
}

const std::vector<std::string>& load_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> v;
    for (const char* g : {"ice", "hydro", "prop", "wind", "restoring", "added_mass"}) {
      for (const char* d : {"X", "Y", "Z", "K", "M", "N"})
        v.push_back(fmt::format("{}_{}", g, d));
    }
    v.push_back("contacts");
    return v;
  }();
  return c;
}

namespace {

btVector3 bt(const Vec3& v) {
  return btVector3(v.x(), v.y(), v.z());
}
Vec3 eig(const btVector3& v) {
  return Vec3(v.x(), v.y(), v.z());
}

// Simulation islands from touching bodies only. Bullet unites every pair whose bounding boxes
// overlap; in a dense floe field the boxes of neighbours nearly always overlap, so the whole
// field becomes one island and no floe can ever sleep. Uniting only bodies whose manifold has a
// contact point keeps resting floes asleep until something actually touches them.
class ContactIslandManager : public btSimulationIslandManager {
 public:
  void updateActivationState(btCollisionWorld* world, btDispatcher* dispatcher) override {
    btCollisionObjectArray& objects = world->getCollisionObjectArray();
    int index = 0;
    for (int i = 0; i < objects.size(); ++i) {
      btCollisionObject* o = objects[i];
      if (!o->isStaticOrKinematicObject()) o->setIslandTag(index++);
      o->setCompanionId(-1);
      o->setHitFraction(1.0);
    }
    initUnionFind(index);
    const int nm = dispatcher->getNumManifolds();
    for (int m = 0; m < nm; ++m) {
      const btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(m);
      if (man->getNumContacts() == 0) continue;
      const btCollisionObject* a = man->getBody0();
      const btCollisionObject* b = man->getBody1();
      if (a->mergesSimulationIslands() && b->mergesSimulationIslands()) {
        getUnionFind().unite(a->getIslandTag(), b->getIslandTag());
      }
    }
  }
};

// Bullet's world with the substep exposed: we integrate the hull ourselves and step Bullet once
// per substep with our own forces (world gravity is zero; gravity and buoyancy are applied).
class IceDynamicsWorld : public btDiscreteDynamicsWorld {
  static constexpr int kBoxSettled = 0xa5b;  // user index 2: the box of a sleeping object is final

 public:
  IceDynamicsWorld(btDispatcher* d, btBroadphaseInterface* b, btConstraintSolver* s,
                   btCollisionConfiguration* c)
      : btDiscreteDynamicsWorld(d, b, s, c) {
    // Replace the island manager (the base class owns and frees it the same way).
    m_islandManager->~btSimulationIslandManager();
    btAlignedFree(m_islandManager);
    void* mem = btAlignedAlloc(sizeof(ContactIslandManager), 16);
    m_islandManager = new (mem) ContactIslandManager();
  }
  // Bullet recomputes every object's box each step (m_forceUpdateAllAabbs) and hands it to the
  // broadphase. A sleeping floe neither moves nor has a velocity (Bullet zeroes it at the end of
  // the step in which the floe fell asleep), so from its second step asleep on the box comes out
  // the same every time: it is computed once then and handed over again as stored. The broadphase
  // still sees every object every step, as before, so its bookkeeping (and the result) is
  // unchanged, bit for bit.
  void updateAabbs() override {
    for (int i = 0; i < m_collisionObjects.size(); ++i) {
      btCollisionObject* o = m_collisionObjects[i];
      if (o->isActive() || o->getUserIndex2() != kBoxSettled) {
        updateSingleAabb(o);
        o->setUserIndex2(o->isActive() ? 0 : kBoxSettled);
      } else {
        btBroadphaseProxy* p = o->getBroadphaseHandle();
        m_broadphasePairCache->setAabb(p, p->m_aabbMin, p->m_aabbMax, m_dispatcher1);
      }
    }
  }
  // Bullet's, with two no-ops left out: the damping of a body without damping (the velocity
  // times pow(1, dt) = 1; no floe has damping, or Bullet's additional damping), and the predicted
  // transform of a sleeping floe whose box is settled (no velocity, no motion: the same transform
  // as it got the step before, and only an awake body's is used).
  void predictUnconstraintMotion(btScalar dt) override {
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
      btRigidBody* body = m_nonStaticRigidBodies[i];
      if (body->isStaticOrKinematicObject()) continue;
      if (!body->isActive() && body->getUserIndex2() == kBoxSettled) continue;
      if (body->getLinearDamping() != 0.0 || body->getAngularDamping() != 0.0) {
        body->applyDamping(dt);
      }
      body->predictIntegratedTransform(dt, body->getInterpolationWorldTransform());
    }
  }
  void single_step(btScalar dt) {
    internalSingleStepSimulation(dt);
    clearForces();
  }
};

int ratio_of(double physics_rate, double rate, const char* what) {
  const double r = physics_rate / rate;
  const long n = std::lround(r);
  if (n < 1 || std::abs(r - static_cast<double>(n)) > 1e-9 * r) {
    throw InputError(
        fmt::format("{} rate {} Hz must divide the physics rate {} Hz", what, rate, physics_rate));
  }
  return static_cast<int>(n);
}

double wrap_deg360(double deg) {
  double h = std::fmod(deg, 360.0);
  if (h < 0.0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}

struct Floe {
  std::unique_ptr<FloePrism> prism;  // the shape's user pointer
  std::unique_ptr<btConvexHullShape> shape;
  std::unique_ptr<btRigidBody> body;
  FloeBody props;
  int id = 0;
  std::vector<Vec2> polygon_f;  // outline in the body's principal axes
  double under_hull_time = 0.0;
};

}  // namespace

struct World::Impl {
  SimOptions opt;
  const BSeries& bseries = BSeries::standard();
  HullMesh mesh;
  MassProperties mp;
  Hydrostatics hs;
  Vec6 M_diag, M_A_diag;
  double c_heave = 0, c_roll = 0, c_pitch = 0, k_roll_quad = 0, c_heave_quad = 0;
  double dt = 0.01;
  long k = 0;

  HullState s;
  LoadSet loads;
  Vec3 a_b = Vec3::Zero(), alpha_b = Vec3::Zero();

  // Actuators and the autopilot.
  PropulsionState act;
  std::array<double, 2> pd_cmd{0.0, 0.0};
  double rudder_cmd = 0.0;
  double speed_integral = 0.0, heading_integral = 0.0;
  int control_every = 10;

  // Wind.
  Rng wind_rng{0};
  double gust = 0.0, dir_gust = 0.0;

  // Bullet.
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<IcePairCreateFunc> pair_func;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<IceDynamicsWorld> bworld;
  std::vector<std::unique_ptr<HullPieceFaces>> hull_faces;  // the shapes' user pointers
  std::vector<std::unique_ptr<btConvexHullShape>> hull_pieces;
  std::unique_ptr<btCompoundShape> hull_shape;
  std::unique_ptr<btRigidBody> hull_body;
  std::vector<Floe> floes;
  std::set<int> contact_ids;  // floes touching the hull in the last contact step
  std::set<std::pair<int64_t, int64_t>> tiles;
  double generated_ice_area = 0.0, generated_tile_area = 0.0;  // tiles wholly in the ice
  int field_every = 50;
  int spawned = 0, retired = 0;
  double max_floe_speed = 0.0, max_under_hull = 0.0;
  bool field_finite = true;
  double floe_friction = 1.0, hull_friction = 0.1;
  int contact_every = 2;  // substeps per Bullet step
  Vec3 ice_F_n = Vec3::Zero(), ice_M_n = Vec3::Zero();
  int ice_contacts = 0;

  // Sensors.
  std::vector<Vec3> mounting;  // true installation angles
  std::vector<Mat3> R_bs;
  std::vector<ImuErrorModel> imu_err;
  std::vector<Vec3> sum_f, sum_w;
  int imu_every = 1, truth_every = 1, gnss_every = 100, heading_every = 10, wind_every = 100,
      prop_every = 100;
  int imu_count = 0, truth_count = 0;
  Rng gnss_rng{0}, heading_rng{0}, anemo_rng{0}, prop_rng{0};
  GeographicLib::LocalCartesian geo;
  Samples out;
  // Truth accumulators.
  Vec3 sum_a = Vec3::Zero(), sum_alpha = Vec3::Zero();
  LoadSet sum_loads;
  double sum_contacts = 0.0;

  explicit Impl(const SimOptions& o);
  ~Impl();
  void refresh_derived();
  void control(double t);
  Vec6 restoring_load() const;
  Vec6 hydro_load() const;
  Vec6 prop_load() const;
  Vec3 relative_wind_b(const Vec3& l_b) const;
  Vec6 wind_truth_load() const;
  Vec6 contacts();
  void integrate(const LoadSet& L);
  void sensors();
  void truth();
  void update_field(bool initial);
  void spawn(const FloeSpec& f, const Vec3& v_n, bool awake, double depth_offset = 0.0);
  void remove_floe(size_t i);
  double solve_pitch(double thrust, double rpm, double u_a) const;
};

World::Impl::Impl(const SimOptions& o) : opt(o) {
  const VesselParams& V = opt.vessel;
  const RunParams& run = opt.run;
  if (!(run.physics_rate > 0.0) || !(run.duration >= 0.0)) {
    throw InputError("run: physics_rate must be positive and duration non-negative");
  }
  dt = 1.0 / run.physics_rate;
  mesh = make_hull_mesh(V, opt.hull);
  mp = mass_properties(V, opt.hull);
  hs = hydrostatics(mesh);
  M_A_diag << mp.added_mass, mp.added_inertia;
  M_diag << Vec3::Constant(mp.mass) + mp.added_mass, mp.inertia + mp.added_inertia;

  // Heave/roll/pitch damping: linear at the given fraction of critical, quadratic drag.
  const double rho = V.env.water_density, g = V.env.gravity;
  const double k33 = rho * g * hs.waterplane_area;
  const double k44 = rho * g * hs.volume * hs.gm_transverse;
  const double k55 = rho * g * hs.volume * hs.gm_longitudinal;
  c_heave = 2.0 * opt.hull.heave_damping_ratio * std::sqrt(k33 * M_diag[2]);
  c_roll = 2.0 * opt.hull.roll_damping_ratio * std::sqrt(std::max(0.0, k44) * M_diag[3]);
  c_pitch = 2.0 * opt.hull.pitch_damping_ratio * std::sqrt(std::max(0.0, k55) * M_diag[4]);
  c_heave_quad = 0.5 * rho * opt.hull.heave_drag_coefficient * hs.waterplane_area;
  const double B = V.ship.beam;
  k_roll_quad =
      0.5 * rho * opt.hull.roll_drag_coefficient * V.ship.length_waterline * std::pow(B, 4) / 32.0;

  // Sample ratios.
  imu_every = ratio_of(run.physics_rate, opt.sensors.imu_rate, "IMU");
  truth_every = ratio_of(run.physics_rate, run.truth_rate, "truth");
  gnss_every = ratio_of(run.physics_rate, opt.sensors.gnss_rate, "GNSS");
  heading_every = ratio_of(run.physics_rate, opt.sensors.heading_rate, "heading");
  wind_every = ratio_of(run.physics_rate, opt.sensors.wind_rate, "wind");
  prop_every = ratio_of(run.physics_rate, opt.sensors.propulsion_rate, "propulsion");
  contact_every = ratio_of(run.physics_rate, opt.solver.contact_rate, "contact");
  control_every = std::max(1, static_cast<int>(std::lround(run.physics_rate / 10.0)));
  field_every = std::max(1, static_cast<int>(std::lround(run.physics_rate * 0.5)));

  // Streams: one generator each.
  const uint64_t seed = run.seed;
  wind_rng = Rng(stream_seed(seed, 1));
  gnss_rng = Rng(stream_seed(seed, 2));
  heading_rng = Rng(stream_seed(seed, 3));
  anemo_rng = Rng(stream_seed(seed, 4));
  prop_rng = Rng(stream_seed(seed, 5));
  Rng mount_rng(stream_seed(seed, 6));
  const ImuGrade grade = opt.sensors.noise_free ? ImuGrade::ideal() : opt.sensors.imu;
  for (size_t i = 0; i < V.imus.size(); ++i) {
    Vec3 mis(mount_rng.normal(), mount_rng.normal(), mount_rng.normal());
    mounting.push_back(V.imus[i].installation + opt.sensors.misalignment * mis);
    R_bs.push_back(R_nb_from_euler(mounting.back()));
    imu_err.emplace_back(grade, opt.sensors.imu_rate, stream_seed(seed, 100 + i));
    sum_f.push_back(Vec3::Zero());
    sum_w.push_back(Vec3::Zero());
  }
  geo.Reset(opt.sensors.origin_lat, opt.sensors.origin_lon, opt.sensors.origin_alt);
  if (!opt.sensors.noise_free) {
    gust = opt.wind.gust_sigma * wind_rng.normal();
    dir_gust = opt.wind.direction_sigma * wind_rng.normal();
  }

  // Initial state: level at the design waterline, surging at the initial speed.
  s.q_nb = Eigen::Quaterniond(
      R_nb_from_euler(Vec3(run.initial_roll, run.initial_pitch, run.initial_heading)));
  s.p_n = Vec3(0.0, 0.0, run.initial_depth);
  s.v_n = s.q_nb * Vec3(run.initial_speed, 0.0, 0.0);
  refresh_derived();
  // Actuators trimmed for steady speed in open water.
  const double X0 = -hydrodynamic_load(V, run.initial_speed, 0.0, 0.0).x();
  const double t_shaft = X0 / (2.0 * (1.0 - V.propulsion.thrust_deduction));
  const double ua = (1.0 - V.propulsion.wake_fraction) * run.initial_speed;
  for (int i = 0; i < 2; ++i) {
    act.rpm[i] = opt.autopilot.shaft_rpm;
    act.pd[i] = pd_cmd[i] = solve_pitch(t_shaft, act.rpm[i], ua);
  }

  // Bullet world, NED: gravity is ours.
  config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
  pair_func = std::make_unique<IcePairCreateFunc>(
      config->getCollisionAlgorithmCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE,
                                              CONVEX_HULL_SHAPE_PROXYTYPE),
      NarrowphaseSwitches{opt.solver.pretests, opt.solver.warm_gjk});
  if (opt.solver.pretests || opt.solver.warm_gjk) {
    dispatcher->registerCollisionCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE,
                                            CONVEX_HULL_SHAPE_PROXYTYPE, pair_func.get());
  }
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  bworld = std::make_unique<IceDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                              config.get());
  bworld->setGravity(btVector3(0, 0, 0));
  btContactSolverInfo& si = bworld->getSolverInfo();
  si.m_numIterations = opt.solver.iterations;
  si.m_splitImpulse = 1;  // position correction apart from velocities: no energy from overlap
  si.m_splitImpulsePenetrationThreshold = opt.solver.split_impulse_threshold;
  si.m_erp2 = opt.solver.erp;
  si.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  si.m_restitution = 0.0;

  hull_shape = std::make_unique<btCompoundShape>();
  for (const auto& piece : mesh.convex_pieces) {
    std::unique_ptr<btConvexHullShape> shape = make_hull_piece_shape(piece);
    // The pre-test's planes: the polyhedron's face normals, each bounded by the points.
    auto faces = std::make_unique<HullPieceFaces>(make_hull_piece_faces(*shape));
    tag_hull_piece(*shape, *faces);
    hull_faces.push_back(std::move(faces));
    btTransform id;
    id.setIdentity();
    hull_shape->addChildShape(id, shape.get());
    hull_pieces.push_back(std::move(shape));
  }
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, hull_shape.get());
  hull_body = std::make_unique<btRigidBody>(ci);
  // Kinematic, not static (mass 0 marks it static): Bullet then uses its velocity in contacts.
  hull_body->setCollisionFlags(
      (hull_body->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT) |
      btCollisionObject::CF_KINEMATIC_OBJECT);
  hull_body->setActivationState(DISABLE_DEACTIVATION);
  // Bullet combines friction as the product of the two bodies' values.
  floe_friction = std::sqrt(opt.ice.friction_ice_ice);
  hull_friction = opt.ice.friction_ice_hull / floe_friction;
  hull_body->setFriction(hull_friction);
  hull_body->setRestitution(0.0);
  bworld->addRigidBody(hull_body.get());
  update_field(true);
}

World::Impl::~Impl() {
  for (Floe& f : floes)
    bworld->removeRigidBody(f.body.get());
  if (hull_body) bworld->removeRigidBody(hull_body.get());
}

void World::Impl::refresh_derived() {
  s.q_nb.normalize();
  s.R_nb = s.q_nb.toRotationMatrix();
  s.v_b = s.R_nb.transpose() * s.v_n;
  s.omega_b = (s.R_nb.transpose() * s.h_n).cwiseQuotient(mp.inertia);
  s.euler = euler_from_R_nb(s.R_nb);
}

double World::Impl::solve_pitch(double thrust, double rpm, double u_a) const {
  const AutopilotParams& ap = opt.autopilot;
  const PropulsionParams& p = opt.vessel.propulsion;
  auto f = [&](double pd) {
    return propeller_thrust(p, opt.vessel.env, bseries, rpm, pd, u_a) - thrust;
  };
  double lo = ap.pd_min, hi = ap.pd_max;
  if (f(hi) <= 0.0) return hi;
  if (f(lo) >= 0.0) return lo;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// The ship's controller: PI speed loop with resistance feed-forward that sets the propeller
// pitch (constant-speed shafts), PID heading loop that sets both rudders; rate-limited actuators.
void World::Impl::control(double t) {
  const AutopilotParams& ap = opt.autopilot;
  const VesselParams& V = opt.vessel;
  if (k % control_every == 0) {
    const double Tc = dt * control_every;
    const double u = s.v_b.x();
    const double u_cmd = command_at(ap.speed, t);
    const double e = u_cmd - u;
    const double X_ff = -hydrodynamic_load(V, u_cmd, 0.0, 0.0).x();
    const double gain = V.ship.surge_mass() / ap.speed_time_constant;
    double thrust = X_ff + gain * (e + speed_integral);
    const double t_shaft = thrust / (2.0 * (1.0 - V.propulsion.thrust_deduction));
    const double ua = (1.0 - V.propulsion.wake_fraction) * u;
    const double pd = solve_pitch(t_shaft, ap.shaft_rpm, ua);
    // Anti-windup: integrate only near the command (conditional integration) and while the
    // pitch is not saturated in the error's direction.
    const bool sat = (pd >= ap.pd_max && e > 0.0) || (pd <= ap.pd_min && e < 0.0);
    if (!sat && std::abs(e) < 1.5) speed_integral += e * Tc / ap.speed_integral_time;
    pd_cmd = {pd, pd};

    const double psi_cmd = command_at(ap.heading, t);
    const double e_psi = wrap_pi(psi_cmd - s.euler.z());
    const double r = s.omega_b.z();
    double delta = ap.heading_kp * e_psi - ap.heading_kd * r + ap.heading_ki * heading_integral;
    if (std::abs(delta) < ap.rudder_max) heading_integral += e_psi * Tc;
    if (!ap.rudder.empty()) delta = command_at(ap.rudder, t);
    rudder_cmd = std::clamp(delta, -ap.rudder_max, ap.rudder_max);
  }
  auto slew = [&](double& x, double target, double rate) {
    x += std::clamp(target - x, -rate * dt, rate * dt);
  };
  for (int i = 0; i < 2; ++i) {
    slew(act.rpm[i], ap.shaft_rpm, ap.rpm_rate);
    slew(act.pd[i], pd_cmd[i], ap.pd_rate);
    slew(act.rudder[i], rudder_cmd, ap.rudder_rate);
  }
  // Wind gusts: first-order Gauss–Markov speed and direction.
  if (!opt.sensors.noise_free) {
    const WindFieldParams& w = opt.wind;
    const double phi_s = std::exp(-dt / w.gust_time), phi_d = std::exp(-dt / w.direction_time);
    gust = phi_s * gust + w.gust_sigma * std::sqrt(1.0 - phi_s * phi_s) * wind_rng.normal();
    dir_gust =
        phi_d * dir_gust + w.direction_sigma * std::sqrt(1.0 - phi_d * phi_d) * wind_rng.normal();
  }
}

Vec6 World::Impl::restoring_load() const {
  const Environment& env = opt.vessel.env;
  Vec6 tau = pressure_load(mesh, s.p_n, s.R_nb, env.water_density, env.gravity);
  tau.head<3>() += s.R_nb.transpose() * Vec3(0.0, 0.0, mp.mass * env.gravity);  // at CO = CG
  return tau;
}

Vec6 World::Impl::hydro_load() const {
  const Vec3& v = s.v_b;
  const Vec3& w = s.omega_b;
  const double psi_dot = T_euler(s.euler).row(2).dot(w);
  const Vec3 xyn = hydrodynamic_load(opt.vessel, v.x(), v.y(), psi_dot);  // eq. (36)
  Vec6 tau;
  tau << xyn.x(), xyn.y(), -c_heave * v.z() - c_heave_quad * std::abs(v.z()) * v.z(),
      -c_roll * w.x() - k_roll_quad * std::abs(w.x()) * w.x(), -c_pitch * w.y(), xyn.z();
  return tau;
}

Vec6 World::Impl::prop_load() const {
  const PropulsionLoad pl = propulsion_load(opt.vessel, bseries, act, s.v_b.x());  // eq. (35)
  const double z = opt.hull.shaft_depth;
  Vec6 tau;
  tau << pl.tau.x(), pl.tau.y(), 0.0, -z * pl.tau.y(), z * pl.tau.x(), pl.tau.z();
  return tau;
}

// Air velocity relative to the point l_b of the ship, body axes (horizontal plane of the body).
Vec3 World::Impl::relative_wind_b(const Vec3& l_b) const {
  const WindFieldParams& w = opt.wind;
  const double speed = std::max(0.0, w.mean_speed + gust);
  const double from = w.direction_from + dir_gust;
  const Vec3 wind_n = -speed * Vec3(std::cos(from), std::sin(from), 0.0);  // blows towards
  return s.R_nb.transpose() * wind_n - (s.v_b + s.omega_b.cross(l_b));
}

Vec6 World::Impl::wind_truth_load() const {
  const Vec3 rel = relative_wind_b(Vec3::Zero());
  const double speed = std::hypot(rel.x(), rel.y());
  const double angle = std::atan2(-rel.y(), -rel.x());   // where it comes from, clockwise from bow
  const Vec3 xyn = wind_load(opt.vessel, speed, angle);  // eqs. (37)-(38)
  const double h = opt.hull.wind_centre_height;
  Vec6 tau;
  tau << xyn.x(), xyn.y(), 0.0, h * xyn.y(), -h * xyn.x(), xyn.z();
  return tau;
}

// Bullet substep: floe loads, the kinematic hull at our state, the contact solve; returns the
// contact load on the hull (sum of manifold impulses / substep, body axes about CO).
Vec6 World::Impl::contacts() {
  if (k % contact_every == 0) {
    const double dt_c = dt * contact_every;
    const Environment& env = opt.vessel.env;
    for (Floe& f : floes) {
      btRigidBody* b = f.body.get();
      if (!b->isActive()) continue;
      const btTransform& T = b->getWorldTransform();
      Mat3 R;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c)
          R(r, c) = T.getBasis()[r][c];
      }
      const FloeLoad fl =
          floe_load(opt.ice, f.props, env.water_density, env.gravity, eig(T.getOrigin()), R,
                    eig(b->getLinearVelocity()), eig(b->getAngularVelocity()));
      b->applyCentralForce(bt(fl.force_n));
      b->applyTorque(bt(fl.torque_n));
    }
    btTransform T;
    T.setOrigin(bt(s.p_n));
    T.setRotation(btQuaternion(s.q_nb.x(), s.q_nb.y(), s.q_nb.z(), s.q_nb.w()));
    hull_body->setWorldTransform(T);
    hull_body->setInterpolationWorldTransform(T);
    hull_body->setLinearVelocity(bt(s.v_n));
    hull_body->setAngularVelocity(bt(s.R_nb * s.omega_b));
    bworld->single_step(dt_c);

    Vec3 J_n = Vec3::Zero(), H_n = Vec3::Zero();
    int n_contacts = 0;
    contact_ids.clear();
    const int nm = dispatcher->getNumManifolds();
    for (int m = 0; m < nm; ++m) {
      const btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(m);
      const bool hull_is_0 = man->getBody0() == hull_body.get();
      if (!hull_is_0 && man->getBody1() != hull_body.get()) continue;
      for (int c = 0; c < man->getNumContacts(); ++c) {
        const btManifoldPoint& pt = man->getContactPoint(c);
        // Impulse on body 0: normal (n points from 1 to 0) and both friction directions.
        const Vec3 J0 = eig(pt.m_normalWorldOnB) * pt.m_appliedImpulse +
                        eig(pt.m_lateralFrictionDir1) * pt.m_appliedImpulseLateral1 +
                        eig(pt.m_lateralFrictionDir2) * pt.m_appliedImpulseLateral2;
        const Vec3 J = hull_is_0 ? J0 : Vec3(-J0);
        const Vec3 r =
            (hull_is_0 ? eig(pt.m_positionWorldOnA) : eig(pt.m_positionWorldOnB)) - s.p_n;
        J_n += J;
        H_n += r.cross(J);
        if (pt.m_appliedImpulse > 0.0) {
          ++n_contacts;
          contact_ids.insert((hull_is_0 ? man->getBody1() : man->getBody0())->getUserIndex());
        }
      }
    }
    // Held in NED over the contact step, so that Σ R_k F_b,k Δt = J exactly (momentum exchange).
    ice_F_n = J_n / dt_c;
    ice_M_n = H_n / dt_c;
    ice_contacts = n_contacts;
  }
  loads.contacts = ice_contacts;
  Vec6 tau;
  tau << s.R_nb.transpose() * ice_F_n, s.R_nb.transpose() * ice_M_n;
  return tau;
}

// Fossen (6.1) with M = M_RB + M_A diagonal at CO = CG; semi-implicit Euler on the momenta.
void World::Impl::integrate(const LoadSet& L) {
  const Vec3& v = s.v_b;
  const Vec3& w = s.omega_b;
  const Vec3 Av = M_A_diag.head<3>().cwiseProduct(v);
  const Vec3 Aw = M_A_diag.tail<3>().cwiseProduct(w);
  const Vec3 Iw = mp.inertia.cwiseProduct(w);
  Vec6 C_RB, C_A;  // Fossen (6.43)-(6.45) applied to ν
  C_RB << mp.mass * w.cross(v), w.cross(Iw);
  C_A << w.cross(Av), v.cross(Av) + w.cross(Aw);
  Vec6 tau_ext = L.ice + L.hydro + L.restoring + L.prop + L.wind;
  const Vec6 nu_dot = (tau_ext - C_RB - C_A).cwiseQuotient(M_diag);
  loads.added_mass = -M_A_diag.cwiseProduct(nu_dot) - C_A;  // the radiation load on the hull
  const Vec6 F_RB = tau_ext + loads.added_mass;             // = M_RB ν̇ + C_RB ν
  a_b = F_RB.head<3>() / mp.mass;  // inertial acceleration of CO: v̇ + ω × v
  alpha_b = nu_dot.tail<3>();
  s.v_n += dt * (s.R_nb * F_RB.head<3>()) / mp.mass;
  s.h_n += dt * (s.R_nb * F_RB.tail<3>());
  s.p_n += dt * s.v_n;
  const Vec3 w_new = (s.R_nb.transpose() * s.h_n).cwiseQuotient(mp.inertia);
  const double angle = w_new.norm() * dt;
  if (angle > 0.0)
    s.q_nb = s.q_nb * Eigen::Quaterniond(Eigen::AngleAxisd(angle, w_new.normalized()));
  refresh_derived();
  if (!s.p_n.allFinite() || !s.v_n.allFinite() || !s.h_n.allFinite()) {
    throw std::runtime_error(
        fmt::format("simulation diverged at t = {} s", static_cast<double>(k + 1) * dt));
  }
}

// Sensors at the end of the substep: state k+1, accelerations of the substep (eq. (4), (5)).
void World::Impl::sensors() {
  const SensorParams& sp = opt.sensors;
  const VesselParams& V = opt.vessel;
  const long n = k + 1;
  const bool nf = sp.noise_free;
  const Vec3 g_b = s.R_nb.transpose() * Vec3(0.0, 0.0, V.env.gravity);
  const Vec3& w = s.omega_b;
  for (size_t i = 0; i < V.imus.size(); ++i) {
    const Vec3& l = V.imus[i].lever_arm_b;
    const Vec3 f_b = a_b + alpha_b.cross(l) + w.cross(w.cross(l)) - g_b;  // eq. (5) − gravity
    sum_f[i] += R_bs[i].transpose() * f_b;                                // f_s = R_bsᵀ f_b
    sum_w[i] += R_bs[i].transpose() * w;
  }
  ++imu_count;
  out = Samples{};
  if (n % imu_every == 0) {
    out.imu_due = true;
    for (size_t i = 0; i < V.imus.size(); ++i) {
      Vec3 f = sum_f[i] / imu_count, om = sum_w[i] / imu_count;
      if (!nf) imu_err[i].apply(f, om);
      out.imu.push_back({f.x(), f.y(), f.z(), om.x(), om.y(), om.z()});
      sum_f[i].setZero();
      sum_w[i].setZero();
    }
    imu_count = 0;
  }
  if (n % gnss_every == 0) {
    out.gnss_due = true;
    Vec3 p = s.p_n + s.R_nb * V.gnss.lever_arm_b;
    if (!nf) {
      p += Vec3(sp.gnss_sigma_horizontal * gnss_rng.normal(),
                sp.gnss_sigma_horizontal * gnss_rng.normal(),
                sp.gnss_sigma_vertical * gnss_rng.normal());
    }
    double lat, lon, h;
    geo.Reverse(p.y(), p.x(), -p.z(), lat, lon, h);  // ENU
    out.gnss = {lat, lon, h};
  }
  if (n % heading_every == 0) {
    out.heading_due = true;
    const double noise = nf ? 0.0 : sp.heading_sigma * heading_rng.normal();
    out.heading = wrap_deg360((s.euler.z() + noise) * kRadToDeg);
  }
  if (n % wind_every == 0) {
    out.wind_due = true;
    const Vec3 rel = relative_wind_b(sp.anemometer_lever_arm_b);
    double speed = std::hypot(rel.x(), rel.y());
    double angle = std::atan2(-rel.y(), -rel.x());
    if (!nf) {
      speed = std::abs(speed + sp.wind_speed_sigma * anemo_rng.normal());
      angle += sp.wind_angle_sigma * anemo_rng.normal();
    }
    out.wind = {speed, wrap_deg360(angle * kRadToDeg)};
  }
  if (n % prop_every == 0) {
    out.propulsion_due = true;
    auto nz = [&](double sigma) { return nf ? 0.0 : sigma * prop_rng.normal(); };
    out.propulsion = {act.rpm[0] + nz(sp.rpm_sigma),
                      act.rpm[1] + nz(sp.rpm_sigma),
                      act.pd[0] + nz(sp.pd_sigma),
                      act.pd[1] + nz(sp.pd_sigma),
                      (act.rudder[0] + nz(sp.rudder_sigma)) * kRadToDeg,
                      (act.rudder[1] + nz(sp.rudder_sigma)) * kRadToDeg};
  }
}

// Truth over the same intervals: state at the sample time, accelerations and loads averaged.
void World::Impl::truth() {
  sum_a += a_b;
  sum_alpha += alpha_b;
  sum_loads.ice += loads.ice;
  sum_loads.hydro += loads.hydro;
  sum_loads.prop += loads.prop;
  sum_loads.wind += loads.wind;
  sum_loads.restoring += loads.restoring;
  sum_loads.added_mass += loads.added_mass;
  sum_contacts += loads.contacts;
  ++truth_count;
  if ((k + 1) % truth_every != 0) return;
  out.truth_due = true;
  const double inv = 1.0 / truth_count;
  const Vec3 a = sum_a * inv, al = sum_alpha * inv;
  out.motion = {s.p_n.x(), s.p_n.y(), s.p_n.z(), s.euler.x(),   s.euler.y(),   s.euler.z(),
                s.v_b.x(), s.v_b.y(), s.v_b.z(), s.omega_b.x(), s.omega_b.y(), s.omega_b.z(),
                a.x(),     a.y(),     a.z(),     al.x(),        al.y(),        al.z()};
  size_t c = 0;
  for (const Vec6* v : {&sum_loads.ice, &sum_loads.hydro, &sum_loads.prop, &sum_loads.wind,
                        &sum_loads.restoring, &sum_loads.added_mass}) {
    for (int d = 0; d < 6; ++d)
      out.loads[c++] = (*v)[d] * inv;
  }
  out.loads[c] = sum_contacts * inv;
  sum_a.setZero();
  sum_alpha.setZero();
  sum_loads = LoadSet{};
  sum_contacts = 0.0;
  truth_count = 0;
}

void World::Impl::spawn(const FloeSpec& f, const Vec3& v_n, bool awake, double depth_offset) {
  const IceFieldParams& ip = opt.ice;
  const PolygonMoments pm = polygon_moments(f.polygon);
  // Principal axes of the polygon: the floe body's x and y.
  Eigen::Matrix2d J;
  J << pm.Iyy, pm.Ixy, pm.Ixy, pm.Ixx;  // [[∫x², ∫xy], [∫xy, ∫y²]]
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(J);
  Eigen::Matrix2d E = es.eigenvectors();
  if (E.determinant() < 0.0) E.col(1) = -E.col(1);
  const double h = f.thickness;
  Floe fl;
  fl.props.area = pm.area;
  fl.props.thickness = h;
  fl.props.mass = ip.density * pm.area * h;
  fl.props.diameter = std::sqrt(4.0 * pm.area / kPi);
  const double l1 = es.eigenvalues()[0], l2 = es.eigenvalues()[1];  // ∫x_f², ∫y_f²
  const double sigma = ip.density * h;
  fl.props.inertia = Vec3(sigma * l2 + fl.props.mass * h * h / 12.0,
                          sigma * l1 + fl.props.mass * h * h / 12.0, sigma * (l1 + l2));
  fl.props.Iwp_x = l2;
  fl.props.Iwp_y = l1;
  fl.shape = std::make_unique<btConvexHullShape>();
  fl.id = spawned;
  for (const Vec2& v : f.polygon) {
    const Vec2 b = E.transpose() * v;
    fl.polygon_f.push_back(b);
    fl.shape->addPoint(btVector3(b.x(), b.y(), -0.5 * h), false);
    fl.shape->addPoint(btVector3(b.x(), b.y(), 0.5 * h), false);
  }
  fl.shape->recalcLocalAabb();
  fl.shape->setMargin(opt.solver.margin);
  fl.prism = std::make_unique<FloePrism>(make_floe_prism(fl.polygon_f, h));
  tag_floe_shape(*fl.shape, *fl.prism);
  if (opt.solver.polyhedral_floes) fl.shape->initializePolyhedralFeatures();
  btRigidBody::btRigidBodyConstructionInfo ci(fl.props.mass, nullptr, fl.shape.get(),
                                              bt(fl.props.inertia));
  ci.m_friction = floe_friction;
  ci.m_restitution = 0.0;
  ci.m_linearSleepingThreshold = opt.solver.linear_sleep;
  ci.m_angularSleepingThreshold = opt.solver.angular_sleep;
  btTransform T;
  btMatrix3x3 basis(E(0, 0), E(0, 1), 0.0, E(1, 0), E(1, 1), 0.0, 0.0, 0.0, 1.0);
  T.setBasis(basis);
  // At its equilibrium draught h ρ_i / ρ_w.
  const double draught = h * ip.density / opt.vessel.env.water_density;
  T.setOrigin(btVector3(f.centre_ne.x(), f.centre_ne.y(), draught - 0.5 * h + depth_offset));
  ci.m_startWorldTransform = T;
  fl.body = std::make_unique<btRigidBody>(ci);
  fl.body->setUserIndex(fl.id);
  fl.body->setLinearVelocity(bt(v_n));
  bworld->addRigidBody(fl.body.get());
  if (!awake) fl.body->setActivationState(ISLAND_SLEEPING);
  floes.push_back(std::move(fl));
  ++spawned;
}

void World::Impl::remove_floe(size_t i) {
  bworld->removeRigidBody(floes[i].body.get());
  floes[i] = std::move(floes.back());
  floes.pop_back();
  ++retired;
}

// The field follows the ship: spawn the tiles whose centre enters the window, retire floes that
// leave it (with a one-tile margin), forget tiles far behind.
void World::Impl::update_field(bool initial) {
  const IceFieldParams& ip = opt.ice;
  const double psi = s.euler.z();
  const Vec2 fwd(std::cos(psi), std::sin(psi)), stb(-std::sin(psi), std::cos(psi));
  const Vec2 p(s.p_n.x(), s.p_n.y());
  auto rel = [&](const Vec2& x) { return Vec2((x - p).dot(fwd), (x - p).dot(stb)); };
  const double S = ip.tile_size;
  const double hull_half_l = 0.5 * opt.vessel.ship.length_overall + 5.0;
  const double hull_half_b = 0.5 * opt.vessel.ship.beam + 5.0;
  max_floe_speed = 0.0;
  // Retire, and track speeds and floes held under the hull.
  for (size_t i = floes.size(); i-- > 0;) {
    const btRigidBody* b = floes[i].body.get();
    const Vec3 c = eig(b->getWorldTransform().getOrigin());
    if (!c.allFinite() || !eig(b->getLinearVelocity()).allFinite()) field_finite = false;
    const Vec2 r = rel(Vec2(c.x(), c.y()));
    // Astern, floes go as soon as they leave the window: no tile spawns there once passed.
    if (r.x() < -ip.window_astern || r.x() > ip.window_ahead + S ||
        std::abs(r.y()) > ip.window_half_width + S) {
      remove_floe(i);
      continue;
    }
    if (!b->isActive()) {
      floes[i].under_hull_time = 0.0;
      continue;
    }
    max_floe_speed = std::max(max_floe_speed, static_cast<double>(b->getLinearVelocity().length()));
    const Vec3 c_b = s.R_nb.transpose() * (c - s.p_n);
    const double eq = floes[i].props.thickness * (ip.density / opt.vessel.env.water_density - 0.5);
    const bool under = std::abs(c_b.x()) < 0.5 * opt.vessel.ship.length_waterline &&
                       std::abs(c_b.y()) < 0.45 * opt.vessel.ship.beam && c.z() > eq + 1.0;
    floes[i].under_hull_time = under ? floes[i].under_hull_time + field_every * dt : 0.0;
    max_under_hull = std::max(max_under_hull, floes[i].under_hull_time);
  }
  if (!ip.enabled) return;
  // Spawn tiles whose centre is inside the window.
  std::array<Vec2, 4> corners = {p + fwd * ip.window_ahead + stb * ip.window_half_width,
                                 p + fwd * ip.window_ahead - stb * ip.window_half_width,
                                 p - fwd * ip.window_astern + stb * ip.window_half_width,
                                 p - fwd * ip.window_astern - stb * ip.window_half_width};
  Vec2 lo = corners[0], hi = corners[0];
  for (const Vec2& c : corners)
    lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  const int64_t i0 = static_cast<int64_t>(std::floor(lo.x() / S)),
                i1 = static_cast<int64_t>(std::floor(hi.x() / S));
  const int64_t j0 = static_cast<int64_t>(std::floor(lo.y() / S)),
                j1 = static_cast<int64_t>(std::floor(hi.y() / S));
  for (int64_t i = i0; i <= i1; ++i) {
    for (int64_t j = j0; j <= j1; ++j) {
      const Vec2 centre((static_cast<double>(i) + 0.5) * S, (static_cast<double>(j) + 0.5) * S);
      const Vec2 r = rel(centre);
      if (r.x() < -ip.window_astern || r.x() > ip.window_ahead ||
          std::abs(r.y()) > ip.window_half_width) {
        continue;
      }
      if (!tiles.insert({i, j}).second) continue;
      const std::vector<FloeSpec> tile_floes = generate_tile(ip, opt.run.seed, i, j);
      if (static_cast<double>(i) * S >= ip.edge_north) {
        for (const FloeSpec& f : tile_floes)
          generated_ice_area += f.area();
        generated_tile_area += S * S;
      }
      for (const FloeSpec& f : tile_floes) {
        const Vec2 rf = rel(f.centre_ne);
        double rad = 0.0;
        for (const Vec2& v : f.polygon)
          rad = std::max(rad, v.norm());
        if (std::abs(rf.x()) < hull_half_l + rad && std::abs(rf.y()) < hull_half_b + rad) continue;
        spawn(f, Vec3::Zero(), false);
      }
    }
  }
  // Forget tiles far from the ship (they would be generated again only if revisited).
  const double forget =
      std::hypot(std::max(ip.window_ahead, ip.window_astern), ip.window_half_width) + 3.0 * S;
  for (auto it = tiles.begin(); it != tiles.end();) {
    const Vec2 centre((static_cast<double>(it->first) + 0.5) * S,
                      (static_cast<double>(it->second) + 0.5) * S);
    it = (centre - p).norm() > forget ? tiles.erase(it) : std::next(it);
  }
  (void)initial;
}

World::World(const SimOptions& options) : impl_(std::make_unique<Impl>(options)) {}
World::~World() = default;

void World::step() {
  Impl& w = *impl_;
  const double t = time();
  // forces: actuators and wind, then the loads of the hull's own state
  w.control(t);
  w.loads.restoring = w.restoring_load();
  w.loads.hydro = w.hydro_load();
  w.loads.prop = w.prop_load();
  w.loads.wind = w.wind_truth_load();
  // contacts: floe loads, Bullet substep with the hull at our state, hull impulses
  w.loads.ice = w.contacts();
  // integrate: the hull's 6-DoF equations with every load
  w.integrate(w.loads);
  // sensors: what the ship logs
  w.sensors();
  // truth: what only the simulation knows, over the same intervals
  w.truth();
  ++w.k;
  if (w.k % w.field_every == 0) w.update_field(false);
}

double World::time() const {
  // k / rate, not k · dt: the nearest double to the decimal time (clean, exact logs).
  return static_cast<double>(impl_->k) / impl_->opt.run.physics_rate;
}
double World::dt() const {
  return impl_->dt;
}
const HullState& World::hull() const {
  return impl_->s;
}
const LoadSet& World::loads() const {
  return impl_->loads;
}
const Vec3& World::accel_b() const {
  return impl_->a_b;
}
const Vec3& World::alpha_b() const {
  return impl_->alpha_b;
}
const PropulsionState& World::actuators() const {
  return impl_->act;
}
const Samples& World::samples() const {
  return impl_->out;
}
const HullMesh& World::mesh() const {
  return impl_->mesh;
}
const MassProperties& World::mass() const {
  return impl_->mp;
}
const std::vector<Vec3>& World::imu_mounting() const {
  return impl_->mounting;
}
const SimOptions& World::options() const {
  return impl_->opt;
}

FieldStats World::field_stats() const {
  const Impl& w = *impl_;
  FieldStats st;
  st.active_floes = static_cast<int>(w.floes.size());
  for (const Floe& f : w.floes)
    st.awake_floes += f.body->isActive() ? 1 : 0;
  st.spawned = w.spawned;
  st.retired = w.retired;
  st.tiles = static_cast<int>(w.tiles.size());
  st.max_floe_speed = w.max_floe_speed;
  st.max_under_hull_time = w.max_under_hull;
  st.finite = w.field_finite;
  if (w.generated_tile_area > 0.0) {
    st.generated_concentration = w.generated_ice_area / w.generated_tile_area;
  }
  return st;
}

void World::add_floe(const FloeSpec& floe, const Vec3& velocity_n, double depth_offset) {
  impl_->spawn(floe, velocity_n, true, depth_offset);
}

void World::for_each_floe(const std::function<void(const FloeView&)>& visit) const {
  for (const Floe& f : impl_->floes) {
    const btTransform& T = f.body->getWorldTransform();
    const btQuaternion q = T.getRotation();
    visit({f.id, &f.polygon_f, f.props.thickness, eig(T.getOrigin()),
           Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()), impl_->contact_ids.count(f.id) > 0});
  }
}

Vec3 World::floe_momentum() const {
  Vec3 p = Vec3::Zero();
  for (const Floe& f : impl_->floes)
    p += f.props.mass * eig(f.body->getLinearVelocity());
  return p;
}

std::vector<Vec3> World::floe_positions() const {
  std::vector<Vec3> out;
  for (const Floe& f : impl_->floes)
    out.push_back(eig(f.body->getWorldTransform().getOrigin()));
  return out;
}

std::vector<Vec3> World::floe_velocities() const {
  std::vector<Vec3> out;
  for (const Floe& f : impl_->floes)
    out.push_back(eig(f.body->getLinearVelocity()));
  return out;
}

}  // namespace iceload::sim
