// Fixed-size types and the rigid-body kinematics shared by every module (Fossen's conventions):
// NED inertial frame, body x forward / y starboard / z down, ZYX Euler angles.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace iceload {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

// Skew-symmetric S(l) with S(l) x = l × x, eq. (7).
inline Mat3 skew(const Vec3& l) {
  Mat3 S;
  S << 0.0, -l.z(), l.y(), l.z(), 0.0, -l.x(), -l.y(), l.x(), 0.0;
  return S;
}

// Elementary rotations of eq. (31) (with the erratum: the middle row of R_y is 0 1 0).
inline Mat3 rot_x(double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  Mat3 R;
  R << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return R;
}
inline Mat3 rot_y(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 R;
  R << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return R;
}
inline Mat3 rot_z(double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  Mat3 R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

// R_nb = Rz(ψ) Ry(θ) Rx(φ), eq. (32): maps body axes to NED. euler = (φ, θ, ψ).
inline Mat3 R_nb_from_euler(const Vec3& euler) {
  return rot_z(euler.z()) * rot_y(euler.y()) * rot_x(euler.x());
}

// Inverse of R_nb_from_euler for |θ| < π/2; ψ in (-π, π].
inline Vec3 euler_from_R_nb(const Mat3& R_nb) {
  const double theta = -std::asin(std::clamp(R_nb(2, 0), -1.0, 1.0));
  return {std::atan2(R_nb(2, 1), R_nb(2, 2)), theta, std::atan2(R_nb(1, 0), R_nb(0, 0))};
}

// T(Θ) of eq. (3): Θ̇ = T(Θ) ω_b.
inline Mat3 T_euler(const Vec3& euler) {
  const double sphi = std::sin(euler.x()), cphi = std::cos(euler.x());
  const double sth = std::sin(euler.y()), cth = std::cos(euler.y()), tth = sth / cth;
  Mat3 T;
  T << 1.0, sphi * tth, cphi * tth, 0.0, cphi, -sphi, 0.0, sphi / cth, cphi / cth;
  return T;
}

// Angle wrapped to (-π, π].
inline double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// Angle wrapped to [0, 2π).
inline double wrap_2pi(double a) {
  a = std::fmod(a, 2.0 * kPi);
  return a < 0.0 ? a + 2.0 * kPi : a;
}

inline double sign_of(double x) {
  return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
}

}  // namespace iceload
