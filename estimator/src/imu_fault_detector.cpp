#include "iceload/estimator/imu_fault_detector.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <limits>

namespace iceload {

namespace {

// Q(a, x) = Γ(a, x) / Γ(a), the regularised upper incomplete gamma function: the series of P for
// x < a + 1, else the continued fraction (modified Lentz), as Numerical Recipes §6.2.
double gamma_q(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double log_prefactor = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000 && std::abs(term) > 1e-17 * std::abs(sum); ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return 1.0 - std::exp(log_prefactor) * sum;
  }
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    d = std::abs(d) < tiny ? tiny : d;
    c = b + an / c;
    c = std::abs(c) < tiny ? tiny : c;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(log_prefactor) * h;
}

}  // namespace

double chi2_quantile_upper(int dof, double p) {
  // The x with Q(k/2, x/2) = p, by bisection on the log of Q (monotone in x).
  const double a = 0.5 * dof, target = std::log(p);
  double lo = 0.0, hi = dof + 10.0;
  while (std::log(gamma_q(a, 0.5 * hi)) > target)
    hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-10 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::log(gamma_q(a, 0.5 * mid)) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ImuFaultDetector::ImuFaultDetector(std::vector<Vec3> lever_arms_b, std::vector<double> sigma_accel,
                                   double sigma_gyro, ImuFaultOptions options)
    : l_(std::move(lever_arms_b)), opt_(options) {
  for (size_t i = 0; i < l_.size(); ++i) {
    const double wa = 1.0 / (sigma_accel[i] * sigma_accel[i]), wg = 1.0 / (sigma_gyro * sigma_gyro);
    w_[i] << wa, wa, wa, wg, wg, wg;
  }
  for (auto& v : offset_)
    v.setZero();
  for (auto& v : mean_)
    v.setZero();
  for (auto& v : last_)
    v.setConstant(std::numeric_limits<double>::quiet_NaN());
  fits_since_.fill(std::numeric_limits<double>::quiet_NaN());
  normal_by_mask_.resize(size_t{1} << l_.size());
  // 6N − 9 dof: N ≥ 2 IMUs (2 leave 3 dof); fewer cannot be tested.
  threshold_.fill(std::numeric_limits<double>::infinity());
  for (int imus = 2; imus <= kMaxImus; ++imus)
    threshold_[static_cast<size_t>(imus)] = chi2_quantile_upper(6 * imus - 9, opt_.p_false);
}

int ImuFaultDetector::count(std::uint32_t mask) const {
  return std::popcount(mask);
}

double ImuFaultDetector::threshold(int imus) const {
  return imus >= 2 && imus <= kMaxImus ? threshold_[static_cast<size_t>(imus)]
                                       : std::numeric_limits<double>::infinity();
}

ImuFaultDetector::Fit ImuFaultDetector::fit(const std::array<Vec6, kMaxImus>& y, std::uint32_t mask,
                                            const Weights& w,
                                            std::array<Vec6, kMaxImus>* residual) const {
  Fit f;
  if (count(mask) < 3) return f;
  // Normal equations of the accelerometers in (f_0, α), A_i = [I, −[l_i]×], so that
  // A_iᵀ y = (y, l_i × y); the gyros' ω is their weighted mean.
  Vec6 b = Vec6::Zero();
  Vec3 w_sum = Vec3::Zero(), g_sum = Vec3::Zero();
  for (size_t i = 0; i < l_.size(); ++i) {
    if (!(mask & (1u << i))) continue;
    const Vec3 ya = w[i](0) * y[i].head<3>();
    b.head<3>() += ya;
    b.tail<3>() += l_[i].cross(ya);
    w_sum += w[i].tail<3>();
    g_sum += w[i].tail<3>().cwiseProduct(y[i].tail<3>());
  }
  auto normal = [&]() {
    Mat6 N = Mat6::Zero();
    for (size_t i = 0; i < l_.size(); ++i) {
      if (!(mask & (1u << i))) continue;
      Eigen::Matrix<double, 3, 6> A;
      A << Mat3::Identity(), -skew(l_[i]);
      N.noalias() += w[i](0) * A.transpose() * A;
    }
    return N;
  };
  // N depends on the weights and the mask only: with the per-sample weights, factorised once.
  const Eigen::LDLT<Mat6>* ldlt = nullptr;
  std::optional<Eigen::LDLT<Mat6>> fresh;
  if (&w == &w_) {
    std::optional<Eigen::LDLT<Mat6>>& cached = normal_by_mask_[mask];
    if (!cached) cached.emplace(normal());
    ldlt = &*cached;
  } else {
    ldlt = &fresh.emplace(normal());
  }
  if (ldlt->info() != Eigen::Success) return f;
  const Vec6 x = ldlt->solve(b);
  const Vec3 omega = g_sum.cwiseQuotient(w_sum);
  for (size_t i = 0; i < l_.size(); ++i) {
    if (!(mask & (1u << i))) continue;
    Vec6 r;
    r.head<3>() = y[i].head<3>() - x.head<3>() + skew(l_[i]) * x.tail<3>();
    r.tail<3>() = y[i].tail<3>() - omega;
    f.chi2 += r.cwiseAbs2().dot(w[i]);
    if (residual) (*residual)[i] = r;
  }
  f.ok = std::isfinite(f.chi2);
  return f;
}

std::pair<int, double> ImuFaultDetector::isolate(const std::array<Vec6, kMaxImus>& y,
                                                 std::uint32_t mask, const Weights& w) const {
  int best = -1;
  double best_chi2 = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < l_.size(); ++k) {
    if (!(mask & (1u << k))) continue;
    const Fit f = fit(y, mask & ~(1u << k), w);
    if (f.ok && f.chi2 < best_chi2) best = static_cast<int>(k), best_chi2 = f.chi2;
  }
  return {best, best_chi2};
}

ImuFaultDetector::Weights ImuFaultDetector::window_weights(double mean_var) const {
  Weights w{};
  for (size_t k = 0; k < l_.size(); ++k) {
    const Vec6 d = window_raw_[k] - slow_raw_[k];
    const double k2 = opt_.scale_error * opt_.scale_error + opt_.misalignment * opt_.misalignment;
    const double sa2 = k2 * d.head<3>().squaredNorm(), sg2 = k2 * d.tail<3>().squaredNorm();
    for (int c = 0; c < 6; ++c)
      w[k](c) = 1.0 / (mean_var / w_[k](c) + (c < 3 ? sa2 : sg2));
  }
  return w;
}

ImuFaultDetector::Result ImuFaultDetector::update(double t, double dt,
                                                  const std::array<Vec3, kMaxImus>& f_b,
                                                  const std::array<Vec3, kMaxImus>& omega_b,
                                                  std::uint32_t available) {
  Result res;
  const size_t n = l_.size();
  if (!opt_.enabled || !(dt > 0.0)) {
    res.use = available & ~excluded_;
    return res;
  }
  // The mean gyro of the IMUs in use, for the centripetal terms.
  std::uint32_t in = available & ~excluded_;
  Vec3 omega_m = Vec3::Zero();
  for (size_t k = 0; k < n; ++k)
    if (in & (1u << k)) omega_m += omega_b[k];
  if (count(in) > 0) omega_m /= count(in);

  // The stacked readings less the offsets; stuck readings; the running means.
  std::array<Vec6, kMaxImus> y{};
  const double a_mean = std::min(1.0, dt / opt_.window);
  // offset_time's mean: a running mean at first, as the offsets
  const double a_slow = std::max(dt / opt_.offset_time, dt / std::max(warm_ + dt, dt));
  std::uint32_t repeated = 0;
  // An IMU back from a gap restarts every running mean: the means of a rigid body agree only
  // when they weight the same epochs alike (the motion moves the readings by more than the
  // noise of a mean).
  const bool restart = (available & ~available_) != 0;
  for (size_t k = 0; k < n; ++k) {
    if (!(available & (1u << k))) continue;
    Vec6 raw;
    raw << f_b[k], omega_b[k];
    if (raw == last_[k]) repeated |= 1u << k;
    last_[k] = raw;
  }
  // A repeated reading counts towards stuck only while another IMU's reading changed (a
  // noise-free simulation repeats them all).
  const bool live = (available & ~repeated) != 0;
  for (size_t k = 0; k < n; ++k) {
    if (!(available & (1u << k))) continue;
    same_[k] = (repeated & (1u << k)) && live ? same_[k] + 1 : 0;
    y[k] << f_b[k] - omega_m.cross(omega_m.cross(l_[k])), omega_b[k];
    if (!(seen_ & (1u << k))) slow_raw_[k] = y[k], seen_ |= 1u << k;
    slow_raw_[k] += a_slow * (y[k] - slow_raw_[k]);
    if (restart) window_raw_[k] = y[k];
    window_raw_[k] += a_mean * (y[k] - window_raw_[k]);
    y[k] -= offset_[k];
    if (restart) mean_[k] = y[k], age_[k] = 0.0;
    mean_[k] += a_mean * (y[k] - mean_[k]);
    age_[k] += dt;
  }
  available_ = available;
  // The IMUs whose running mean spans five windows (all of them, or none since a restart): the
  // restart's first sample then weighs e⁻⁵, its noise 0.02 of the mean's variance.
  std::uint32_t warm = 0;
  for (size_t k = 0; k < n; ++k)
    if ((available & (1u << k)) && age_[k] >= 5.0 * opt_.window) warm |= 1u << k;
  warm_ += dt;
  auto exclude = [&](int k, const std::string& why) {
    const std::uint32_t bit = 1u << k;
    excluded_ |= bit;
    in &= ~bit;
    fits_since_[static_cast<size_t>(k)] = std::numeric_limits<double>::quiet_NaN();
    res.messages.push_back(fmt::format("IMU {} excluded: {}", k + 1, why));
  };
  // Stuck: the same six readings `stuck_epochs` times in a row.
  for (size_t k = 0; k < n; ++k) {
    if ((in & (1u << k)) && same_[k] >= opt_.stuck_epochs)
      exclude(static_cast<int>(k),
              fmt::format("the same reading {} times in a row (stuck)", same_[k] + 1));
  }
  // The epoch's test: a spike is not used; `persist` epochs in a row exclude.
  std::uint32_t use = in;
  std::array<Vec6, kMaxImus> r_in{};  // the epoch's residuals over `in` (for the offsets)
  Fit now = fit(y, in, w_, &r_in);
  if (warm_ >= opt_.epoch_test_after && now.ok && now.chi2 > threshold(count(in))) {
    const auto [k, chi2] = isolate(y, in, w_);
    if (k >= 0 && chi2 <= threshold(count(in) - 1)) {
      use &= ~(1u << k);
      res.sample_dropped = true;
      for (size_t j = 0; j < n; ++j)
        above_[j] = static_cast<int>(j) == k ? above_[j] + 1 : 0;
      if (above_[static_cast<size_t>(k)] >= opt_.persist) {
        exclude(k, fmt::format("least-squares χ² {:.0f} over {} epochs (threshold {:.0f}, {} dof)",
                               now.chi2, opt_.persist, threshold(count(in)), 6 * count(in) - 9));
        use = in;
      }
    }
  } else {
    above_.fill(0);
  }
  // The windowed test, ten times a second once the offsets have settled.
  const double mean_var = dt / (2.0 * opt_.window) + dt / (2.0 * opt_.offset_time);
  const long step = std::lround(t / dt);
  const std::uint32_t in_warm = in & warm;
  if (warm_ >= opt_.offset_time && step % 10 == 0 && count(in_warm) >= 3) {
    const Weights w_mean = window_weights(mean_var);
    const Fit slow = fit(mean_, in_warm, w_mean);
    if (slow.ok && slow.chi2 > threshold(count(in_warm))) {
      const auto [k, chi2] = isolate(mean_, in_warm, w_mean);
      if (k >= 0 && chi2 <= threshold(count(in_warm) - 1)) {
        exclude(k, fmt::format("the residual's {} s mean has χ² {:.0f} (threshold {:.0f}, {} dof)",
                               opt_.window, slow.chi2, threshold(count(in_warm)),
                               6 * count(in_warm) - 9));
        use &= in;
      }
    }
    // An excluded IMU comes back after return_time consistent with the others.
    for (size_t k = 0; k < n; ++k) {
      const std::uint32_t bit = 1u << k;
      if (!(excluded_ & bit)) continue;
      const Fit with = fit(mean_, (in & warm) | bit, w_mean);
      const bool fits = (warm & bit) && same_[k] == 0 && with.ok &&
                        with.chi2 < 0.5 * threshold(count((in & warm) | bit));
      if (!fits) {
        fits_since_[k] = std::numeric_limits<double>::quiet_NaN();
      } else if (std::isnan(fits_since_[k])) {
        fits_since_[k] = t;
      } else if (t - fits_since_[k] >= opt_.return_time) {
        excluded_ &= ~bit;
        res.messages.push_back(
            fmt::format("IMU {} taken back: consistent with the others for {:.1f} s", k + 1,
                        t - fits_since_[k]));
      }
    }
  }
  // The offsets learn from the residuals of a consistent epoch (a running mean at first).
  if (!res.sample_dropped && now.ok) {
    std::array<Vec6, kMaxImus> r = r_in;
    if (use != in) fit(y, use, w_, &r);
    const double gain = std::max(dt / opt_.offset_time, dt / std::max(warm_, dt));
    for (size_t k = 0; k < n; ++k)
      if (use & (1u << k)) offset_[k] += gain * r[k];
  }
  res.use = use;
  res.excluded = excluded_;
  res.chi2 = now.chi2;
  return res;
}

}  // namespace iceload
