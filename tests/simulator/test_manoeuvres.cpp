// The independent truth's manoeuvring in calm open water (docs/simulator.md, "Manoeuvring"):
// the IMO MSC.137(76) trials — 35° turning circle, 10°/10° and 20°/20° zig-zags — the calm-water
// rudder pulse of issue 14 and the spiral test's loop height at zero rudder. Each test prints
// what it measured; the bounds are IMO's criteria or the issue's, the measured values beside.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "iceload/simulator/world.hpp"
#include "sim_support.hpp"

namespace iceload::sim {
namespace {

constexpr double kApproachSpeed = 6.0;  // m/s (11.7 kn; Oden's service speed ≈ 13 kn)

struct Track {
  std::vector<double> t, north, east, heading, yaw_rate, speed;  // s, m, m, rad (unwrapped), rad/s
};

// Calm open water at the approach speed, the independent truth, sampled at 10 Hz.
Track sail(SimOptions o, double duration) {
  o.run.duration = duration;
  o.run.scene_rate = 0.0;
  World w(o);
  Track tr;
  const long steps = std::lround(duration * o.run.physics_rate);
  const long every = std::lround(o.run.physics_rate / 10.0);
  double psi_prev = w.hull().euler.z(), psi = psi_prev;
  for (long k = 1; k <= steps; ++k) {
    w.step();
    if (k % every != 0) continue;
    const HullState& h = w.hull();
    psi += wrap_pi(h.euler.z() - psi_prev);
    psi_prev = h.euler.z();
    tr.t.push_back(w.time());
    tr.north.push_back(h.p_n.x());
    tr.east.push_back(h.p_n.y());
    tr.heading.push_back(psi);
    tr.yaw_rate.push_back(h.omega_b.z());
    tr.speed.push_back(std::hypot(h.v_b.x(), h.v_b.y()));
  }
  return tr;
}

// IMO's trials keep the engine setting: the pitch stays at its trim for the approach speed.
SimOptions calm_trial() {
  SimOptions o = test::calm_options(kApproachSpeed);
  o.truth.model = TruthModel::independent;
  o.autopilot.hold_pitch = true;
  return o;
}

double length_pp() {
  return SimOptions{}.vessel.ship.length_waterline;  // L_pp = the waterline length (94 m)
}

// Advance and tactical diameter (in L) of a turn with the rudder at `rudder` from t = 10 s:
// the distance along the approach course from the execute point to where the heading has changed
// by 90°, and the distance across it where the heading has changed by 180° (IMO MSC.137(76)).
struct Turn {
  double advance = 0.0, tactical = 0.0, steady_rate_deg = 0.0, steady_speed = 0.0;
};
Turn turning_circle(double rudder) {
  SimOptions o = calm_trial();
  o.autopilot.rudder = {{0.0, 0.0}, {10.0, rudder}};
  const Track tr = sail(o, 200.0);
  const double s = rudder > 0.0 ? 1.0 : -1.0;
  size_t i0 = 0;
  while (tr.t[i0] < 10.0)
    ++i0;
  Turn turn;
  bool got_advance = false, got_tactical = false;
  for (size_t i = i0; i < tr.t.size(); ++i) {
    const double change = s * (tr.heading[i] - tr.heading[i0]);
    if (!got_advance && change >= 0.5 * kPi) {
      turn.advance = (tr.north[i] - tr.north[i0]) / length_pp();
      got_advance = true;
    }
    if (!got_tactical && change >= kPi) {
      turn.tactical = s * (tr.east[i] - tr.east[i0]) / length_pp();
      got_tactical = true;
    }
  }
  EXPECT_TRUE(got_advance && got_tactical) << "the ship did not turn through 180°";
  turn.steady_rate_deg = std::abs(tr.yaw_rate.back()) * kRadToDeg;
  turn.steady_speed = tr.speed.back();
  return turn;
}

TEST(Manoeuvres, TurningCircleAt35DegreesMeetsImo) {
  for (const double side : {1.0, -1.0}) {
    const Turn t = turning_circle(side * 35.0 * kDegToRad);
    std::printf(
        "35° turn to %s at %.1f m/s: advance %.2f L, tactical diameter %.2f L, steady yaw rate "
        "%.2f °/s at %.2f m/s\n",
        side > 0 ? "starboard" : "port", kApproachSpeed, t.advance, t.tactical, t.steady_rate_deg,
        t.steady_speed);
    EXPECT_LT(t.advance, 4.5);   // IMO: advance ≤ 4.5 L
    EXPECT_LT(t.tactical, 5.0);  // IMO: tactical diameter ≤ 5 L
    EXPECT_GT(t.advance, 1.0);   // a ship, not a top: the old shared model turned in ≈ 0.3 L
  }
}

// IMO's initial turning ability: with 10° rudder, the ship has run ≤ 2.5 L of track by the time
// the heading has changed by 10° from the approach course (the execute at t = 10 s).
TEST(Manoeuvres, InitialTurningAt10DegreesMeetsImo) {
  SimOptions o = calm_trial();
  o.autopilot.rudder = {{0.0, 0.0}, {10.0, 10.0 * kDegToRad}};
  const Track tr = sail(o, 100.0);
  size_t i0 = 0;
  while (tr.t[i0] < 10.0)
    ++i0;
  double track = 0.0;
  size_t i = i0 + 1;
  for (; i < tr.t.size() && tr.heading[i] - tr.heading[i0] < 10.0 * kDegToRad; ++i)
    track += std::hypot(tr.north[i] - tr.north[i - 1], tr.east[i] - tr.east[i - 1]);
  ASSERT_LT(i, tr.t.size()) << "the heading did not change by 10°";
  std::printf("10° rudder: heading changed by 10° after %.2f L of track, %.1f s\n",
              track / length_pp(), tr.t[i] - 10.0);
  EXPECT_LT(track / length_pp(), 2.5);  // IMO
}

// Overshoots (degrees) of a zig-zag δ/ψ from t = 10 s.
struct ZigZag {
  double first = 0.0, second = 0.0;
};
ZigZag zigzag(double rudder_deg, double heading_deg) {
  SimOptions o = calm_trial();
  o.autopilot.zigzag_rudder = rudder_deg * kDegToRad;
  o.autopilot.zigzag_heading = heading_deg * kDegToRad;
  o.autopilot.zigzag_start = 10.0;
  const Track tr = sail(o, 300.0);
  size_t i0 = 0;
  while (tr.t[i0] < 10.0)
    ++i0;
  const double psi0 = tr.heading[i0], sw = heading_deg * kDegToRad;
  // Phase 1: to +ψ (first switch); phase 2: the overshoot beyond +ψ until the heading turns back
  // below it... measured as the extreme heading between the switches.
  ZigZag z;
  int phase = 0;  // 0: before the first switch, 1: after it, 2: after the second
  double extreme = 0.0;
  for (size_t i = i0; i < tr.t.size(); ++i) {
    const double change = tr.heading[i] - psi0;
    if (phase == 0 && change >= sw) {
      phase = 1;
      extreme = change;
    } else if (phase == 1) {
      extreme = std::max(extreme, change);
      if (change <= -sw) {
        z.first = (extreme - sw) * kRadToDeg;
        phase = 2;
        extreme = change;
      }
    } else if (phase == 2) {
      extreme = std::min(extreme, change);
      if (change >= sw) {
        z.second = (-extreme - sw) * kRadToDeg;
        return z;
      }
    }
  }
  ADD_FAILURE() << "zig-zag " << rudder_deg << "/" << heading_deg << " did not complete";
  return z;
}

TEST(Manoeuvres, ZigZagOvershootsMeetImo) {
  // IMO MSC.137(76): with L/V the time to run one ship length, the 10°/10° first overshoot ≤ 10°
  // for L/V < 10 s, ≤ 20° for L/V ≥ 30 s, 5° + ½ (L/V) between; the second ≤ 25° / 40° /
  // 17.5° + 0.75 (L/V); the 20°/20° first overshoot ≤ 25°.
  const double LV = length_pp() / kApproachSpeed;  // 15.7 s
  const double first10 = LV < 10.0 ? 10.0 : LV >= 30.0 ? 20.0 : 5.0 + 0.5 * LV;
  const double second10 = LV < 10.0 ? 25.0 : LV >= 30.0 ? 40.0 : 17.5 + 0.75 * LV;
  const ZigZag z10 = zigzag(10.0, 10.0);
  const ZigZag z20 = zigzag(20.0, 20.0);
  std::printf(
      "zig-zag 10°/10°: first overshoot %.2f° (IMO ≤ %.1f°), second %.2f° (≤ %.1f°); "
      "20°/20°: first %.2f° (≤ 25°), second %.2f°\n",
      z10.first, first10, z10.second, second10, z20.first, z20.second);
  EXPECT_LT(z10.first, first10);
  EXPECT_LT(z10.second, second10);
  EXPECT_LT(z20.first, 25.0);
  EXPECT_GT(z10.first, 0.0);  // a ship overshoots: the rudder acts through the yaw inertia
}

// Issue 14's calm-water rudder pulse: 10° for 40 s at 6 m/s, then 0°.
TEST(Manoeuvres, RudderPulseDecaysWithTheRudderBackAtZero) {
  SimOptions o = calm_trial();
  o.autopilot.rudder = {{0.0, 0.0}, {10.0, 10.0 * kDegToRad}, {50.0, 0.0}};
  const Track tr = sail(o, 300.0);
  double peak = 0.0, after = 0.0, speed_min = kApproachSpeed;
  // The rudder is back at 0° 10°/(2.3°/s) = 4.3 s after the command at 50 s.
  const double back_at_zero = 50.0 + 10.0 / 2.3;
  for (size_t i = 0; i < tr.t.size(); ++i) {
    peak = std::max(peak, std::abs(tr.yaw_rate[i]));
    speed_min = std::min(speed_min, tr.speed[i]);
    if (tr.t[i] >= back_at_zero + 200.0) after = std::max(after, std::abs(tr.yaw_rate[i]));
  }
  std::printf(
      "rudder pulse 10° × 40 s at 6 m/s: peak yaw rate %.3f °/s, speed down to %.2f m/s, "
      "largest yaw rate from 200 s after the rudder is back at 0°: %.4f °/s\n",
      peak * kRadToDeg, speed_min, after * kRadToDeg);
  EXPECT_LT(peak * kRadToDeg, 2.5);   // issue 14
  EXPECT_LT(after * kRadToDeg, 0.3);  // issue 14
  EXPECT_GT(peak * kRadToDeg, 0.3);   // the pulse turns the ship
}

// The spiral test's loop height at zero rudder: the steady yaw rate reached at δ = 0 coming from
// starboard rudder minus the one coming from port (0 for a course-stable ship; IMO's guidance
// for icebreakers is a small loop; issue 14: ≤ 0.3°/s).
TEST(Manoeuvres, SpiralLoopHeightAtZeroRudder) {
  double rate[2];
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? 1.0 : -1.0;
    SimOptions o = calm_trial();
    o.autopilot.rudder = {{0.0, side * 5.0 * kDegToRad}, {100.0, 0.0}};
    const Track tr = sail(o, 350.0);
    rate[k] = tr.yaw_rate.back() * kRadToDeg;
  }
  const double loop = rate[0] - rate[1];
  std::printf(
      "spiral at δ = 0 after 250 s: yaw rate %.4f °/s from starboard rudder, %.4f °/s from "
      "port: loop height %.4f °/s\n",
      rate[0], rate[1], loop);
  EXPECT_LT(std::abs(loop), 0.3);
}

}  // namespace
}  // namespace iceload::sim

namespace iceload::sim {
namespace {

// The whole spiral test (Dieudonné): the rudder stepped from +15° to −15° and back, each held
// until the yaw rate is steady, the steady yaw rate against the rudder angle. Long (≈ 1 min of
// CPU: `ctest -L long`); the default suite has the loop height at δ = 0 above.
TEST(ManoeuvresLong, SpiralTest) {
  if (!std::getenv("ICELOAD_LONG_TESTS")) GTEST_SKIP() << "set ICELOAD_LONG_TESTS=1 to run";
  const std::vector<double> down = {15, 10, 5, 3, 2, 1, 0.5, 0, -0.5, -1, -2, -3, -5, -10, -15};
  std::vector<double> angles = down;
  for (auto it = down.rbegin() + 1; it != down.rend(); ++it)
    angles.push_back(*it);
  constexpr double kHold = 150.0;  // s per step: ≫ the yaw time constant (≈ 20 s)
  SimOptions o = calm_trial();
  for (size_t k = 0; k < angles.size(); ++k)
    o.autopilot.rudder.push_back({kHold * static_cast<double>(k), angles[k] * kDegToRad});
  const Track tr = sail(o, kHold * static_cast<double>(angles.size()));
  std::vector<double> steady(angles.size());
  for (size_t i = 0; i < tr.t.size(); ++i) {
    const size_t k = static_cast<size_t>(tr.t[i] / kHold);
    if (k < angles.size() && tr.t[i] >= kHold * static_cast<double>(k + 1) - 1.0)
      steady[k] = tr.yaw_rate[i] * kRadToDeg;  // the last second of each hold
  }
  double loop = 0.0;
  std::printf("spiral: rudder (deg) → steady yaw rate (deg/s)\n");
  for (size_t k = 0; k < angles.size(); ++k) {
    std::printf("  %+5.1f  %+8.4f\n", angles[k], steady[k]);
    // the same angle on the way back up: the loop height there
    for (size_t m = k + 1; m < angles.size(); ++m) {
      if (angles[m] == angles[k]) loop = std::max(loop, std::abs(steady[m] - steady[k]));
    }
  }
  std::printf("spiral loop height: %.4f deg/s\n", loop);
  EXPECT_LT(loop, 0.3);  // issue 14
  // Monotone: more rudder, more yaw rate, on both branches (course-stable: one branch).
  for (size_t k = 1; k < down.size(); ++k)
    EXPECT_LT(steady[k], steady[k - 1]) << angles[k];
}

}  // namespace
}  // namespace iceload::sim
