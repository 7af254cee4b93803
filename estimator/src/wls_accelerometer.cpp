#include "iceload/estimator/wls_accelerometer.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "iceload/estimator/error.hpp"

namespace iceload {

WlsAccelerometer::WlsAccelerometer(const std::vector<Vec3>& lever_arms_b,
                                   const std::vector<double>& sigma_accel, double max_condition)
    : l_(lever_arms_b), sigma_(sigma_accel), max_condition_(max_condition) {
  if (l_.size() < 3 || l_.size() > static_cast<size_t>(kMaxImus)) {
    throw InputError(fmt::format(
        "IMU layout: {} IMUs given; the least-squares virtual accelerometer needs 3 to {}",
        l_.size(), kMaxImus));
  }
  if (sigma_.size() != l_.size()) {
    throw InputError(fmt::format("IMU layout: {} accelerometer noise values for {} IMUs",
                                 sigma_.size(), l_.size()));
  }
  for (double s : sigma_) {
    if (!(s > 0.0)) throw InputError("IMU layout: accelerometer noise must be positive");
  }
  cache_.resize(size_t{1} << l_.size());
  if (!usable(all_mask())) {
    throw InputError(
        "IMU layout: the lever arms do not determine the angular acceleration (collinear IMUs)");
  }
}

const WlsAccelerometer::Solution& WlsAccelerometer::solution(uint32_t mask) const {
  std::optional<Solution>& slot = cache_[mask];
  if (slot) return *slot;
  slot.emplace();
  // Normal equations Aᵀ W A over the IMUs in the mask; rows [I, −S(l_i)] / σ_i².
  Mat6 N = Mat6::Zero();
  Eigen::Matrix<double, 6, 3 * kMaxImus> AtW = Gain::Zero();
  int used = 0;
  for (size_t i = 0; i < l_.size(); ++i) {
    if (!(mask & (1u << i))) continue;
    ++used;
    Eigen::Matrix<double, 3, 6> A;
    A << Mat3::Identity(), -skew(l_[i]);
    const double w = 1.0 / (sigma_[i] * sigma_[i]);
    N += w * A.transpose() * A;
    AtW.block<6, 3>(0, 3 * static_cast<int>(i)) = w * A.transpose();
  }
  if (used < 3) return *slot;
  Eigen::JacobiSVD<Mat6> svd(N);
  const double smin = svd.singularValues()(5), smax = svd.singularValues()(0);
  // cond(A) = sqrt(cond(AᵀWA)) for equal weights: compare like with like.
  if (!(smin > 0.0) || std::sqrt(smax / smin) > max_condition_) return *slot;
  slot->P = N.inverse();
  slot->K = slot->P * AtW;
  slot->usable = true;
  return *slot;
}

bool WlsAccelerometer::usable(uint32_t mask) const {
  return mask < cache_.size() && solution(mask).usable;
}

Vec6 WlsAccelerometer::solve(std::span<const Vec3> f_b, const Vec3& omega_b, uint32_t mask) const {
  const Solution& s = solution(mask);
  Vec6 z = Vec6::Zero();
  for (size_t i = 0; i < l_.size(); ++i) {
    if (!(mask & (1u << i))) continue;
    const Vec3 y = f_b[i] - omega_b.cross(omega_b.cross(l_[i]));
    z.noalias() += s.K.block<6, 3>(0, 3 * static_cast<int>(i)) * y;
  }
  return z;
}

const Mat6& WlsAccelerometer::covariance(uint32_t mask) const {
  return solution(mask).P;
}

}  // namespace iceload
