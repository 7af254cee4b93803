// A virtual accelerometer at CO by weighted least squares with the gyro-measured rate
// (the aided pipeline, step 1). For each working IMU i at lever arm l_i (body axes):
//   f_i − ω × (ω × l_i) = f_0 + α × l_i = [I  −S(l_i)] (f_0, α),
// 3 equations per IMU in the 6 unknowns (f_0: specific force at CO, α: angular acceleration),
// weighted by 1/σ_i² of each IMU's accelerometer noise. With ω taken from the gyros the centripetal
// terms ϖ of eq. (6) are no longer unknowns, so three IMUs (not collinear) suffice and the
// solution is less noisy in α than the 12 × 12 inversion of eq. (13). A failed IMU is dropped by
// clearing its bit in the mask; the gain of each mask is computed once and cached.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/samples.hpp"

namespace iceload {

class WlsAccelerometer {
 public:
  using Gain = Eigen::Matrix<double, 6, 3 * kMaxImus>;

  // `sigma_accel[i]` is IMU i's accelerometer noise per sample (m/s², any common scale works: only
  // ratios weight the solution; the covariance below uses the values as given). Throws
  // InputError when fewer than three IMUs are given or the full layout is degenerate.
  WlsAccelerometer(const std::vector<Vec3>& lever_arms_b, const std::vector<double>& sigma_accel,
                   double max_condition = 1.0e3);

  size_t imu_count() const { return l_.size(); }
  uint32_t all_mask() const { return (1u << l_.size()) - 1u; }
  // Whether the IMUs of `mask` determine (f_0, α) with condition number ≤ max_condition.
  bool usable(uint32_t mask) const;

  // (f_0, α) from the body-axis specific forces of the IMUs in `mask` and the body rate ω.
  // Requires usable(mask).
  Vec6 solve(std::span<const Vec3> f_b, const Vec3& omega_b, uint32_t mask) const;
  // Covariance of (f_0, α) from the accelerometer noise: (Aᵀ W A)⁻¹.
  const Mat6& covariance(uint32_t mask) const;

 private:
  struct Solution {
    bool usable = false;
    Gain K = Gain::Zero();  // (Aᵀ W A)⁻¹ Aᵀ W, columns of dropped IMUs zero
    Mat6 P = Mat6::Zero();
  };
  const Solution& solution(uint32_t mask) const;

  std::vector<Vec3> l_;
  std::vector<double> sigma_;
  double max_condition_;
  mutable std::vector<std::optional<Solution>> cache_;  // by mask
};

}  // namespace iceload
