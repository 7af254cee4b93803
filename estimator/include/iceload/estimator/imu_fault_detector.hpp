// IMU fault detection and exclusion (the aided pipeline). Every epoch the IMUs of a rigid hull
// must agree: IMU i reads, in body axes,
//   a_i = f_i − ω̄ × (ω̄ × l_i) = f_0 + α × l_i,     g_i = ω,
// 6 equations per IMU in the 9 unknowns x = (f_0, α, ω), so N IMUs leave 6N − 9 redundant ones.
// The weighted least-squares residual r = y − H x̂ of the stacked y = (a_i − β_i, g_i − β_i)
// gives χ² = Σ r_iᵀ W_i r_i with 6N − 9 degrees of freedom (W_i = diag(1/σ_a², 1/σ_g²)), after
// each IMU's own offsets β_i (scale and misalignment under gravity, turn-on bias: learnt slowly
// while all agree) are taken off. Three tests, each with a documented threshold:
//   - the epoch's χ² (a spike, a large step): above the threshold the IMU whose removal leaves
//     the others consistent is not used in this epoch; `persist` epochs in a row exclude it;
//   - the χ² of the residual's running mean over `window` s (a step below the per-sample noise);
//     the mean's covariance is the sample's times dt / (2 window);
//   - a stuck IMU: the same reading on all six channels for `stuck_epochs` epochs in a row.
// When an IMU comes back from a gap every running mean restarts, and the windowed tests wait five
// windows. An excluded IMU is taken back once its windowed residual against the others has stayed
// below half the threshold for `return_time` s. The thresholds are χ² quantiles at the false-alarm
// probability `p_false` per test.
#pragma once

#include <Eigen/Cholesky>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/samples.hpp"

namespace iceload {

struct ImuFaultOptions {
  bool enabled = true;
  double p_false = 1e-9;      // false-alarm probability of one test (epoch or window)
  double window = 2.0;        // s, running mean of the residual (slow steps)
  double offset_time = 30.0;  // s, learning time of the per-IMU offsets β_i
  int persist = 10;           // epochs in a row above the threshold that exclude an IMU
  int stuck_epochs = 20;      // identical readings in a row that make an IMU stuck
  double return_time = 10.0;  // s consistent before an excluded IMU is taken back
  // What the learnt offsets cannot follow: they hold for the readings they were learnt at, and a
  // change of the motion (a turn, a heel) moves each IMU's residual by its scale-factor error and
  // its installation error times the change. The windowed test adds
  // (scale_error² + misalignment²) · |window mean − offset-time mean|² per channel to its variance
  // (docs/robustness.md, "False alarms"). scale_error: the datasheet's (MEMS 0.1 %);
  // misalignment: 1σ per axis of the installation angles in vessel.toml — a mounting tolerance
  // (0.5°) without calibration, the calibration's accuracy (e.g. 0.05°) after it.
  double scale_error = 1e-3;
  double misalignment = 0.5 * kDegToRad;  // rad
  // s of data before the epoch test runs: the offsets start from zero and are a running mean of
  // the residuals at first; after 1 s (100 epochs at 100 Hz) their noise adds 1 % to the test's.
  double epoch_test_after = 1.0;
};

// The χ² quantile with `dof` degrees of freedom at upper-tail probability p (Q(k/2, x/2) = p).
double chi2_quantile_upper(int dof, double p);

class ImuFaultDetector {
 public:
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  ImuFaultDetector(std::vector<Vec3> lever_arms_b, std::vector<double> sigma_accel,
                   double sigma_gyro, ImuFaultOptions options);

  struct Result {
    std::uint32_t use = 0;              // IMUs to use in this epoch
    std::uint32_t excluded = 0;         // IMUs excluded (the quality bits)
    bool sample_dropped = false;        // an IMU not used in this epoch only (a spike)
    double chi2 = 0.0;                  // the epoch's χ² over `use`
    std::vector<std::string> messages;  // exclusions and returns, to be told
  };
  // One epoch: the body-axis specific forces and rates of the IMUs in `available` (the others'
  // entries are ignored), dt since the last epoch.
  Result update(double t, double dt, const std::array<Vec3, kMaxImus>& f_b,
                const std::array<Vec3, kMaxImus>& omega_b, std::uint32_t available);

  std::uint32_t excluded() const { return excluded_; }
  double threshold(int imus) const;

 private:
  struct Fit {
    bool ok = false;
    double chi2 = 0.0;
  };
  using Weights = std::array<Vec6, kMaxImus>;  // 1/σ² per IMU and channel
  // χ² of the stacked vector `y` over the IMUs of `mask` with weights `w` (the accelerometers'
  // first entry stands for all three); with `residual`, r = y − H x̂.
  Fit fit(const std::array<Vec6, kMaxImus>& y, std::uint32_t mask, const Weights& w,
          std::array<Vec6, kMaxImus>* residual = nullptr) const;
  // The IMU of `mask` whose removal leaves the lowest χ², and that χ².
  std::pair<int, double> isolate(const std::array<Vec6, kMaxImus>& y, std::uint32_t mask,
                                 const Weights& w) const;
  // The weights of the window means: the noise of a mean plus the scale error of the motion's
  // change (ImuFaultOptions::scale_error).
  Weights window_weights(double mean_var) const;
  int count(std::uint32_t mask) const;

  std::vector<Vec3> l_;
  std::array<Vec6, kMaxImus> w_;  // weights 1/σ² per channel
  ImuFaultOptions opt_;
  std::array<double, kMaxImus + 1> threshold_{};  // χ² quantile by IMU count (computed once)
  // The factorised normal equations of the per-sample weights w_, by IMU mask (they depend on the
  // lever arms and the mask only): made at a mask's first use.
  mutable std::vector<std::optional<Eigen::LDLT<Mat6>>> normal_by_mask_;
  std::array<Vec6, kMaxImus> offset_{}, mean_{}, last_{};
  // The readings' own means (offsets not taken off): over the window and over offset_time.
  std::array<Vec6, kMaxImus> window_raw_{}, slow_raw_{};
  std::array<int, kMaxImus> same_{}, above_{};
  std::array<double, kMaxImus> fits_since_{};
  std::array<double, kMaxImus> age_{};  // s of running mean since the IMU (re)appeared
  std::uint32_t available_ = 0;         // at the last epoch
  std::uint32_t excluded_ = 0, seen_ = 0;
  double warm_ = 0.0;  // s of running mean so far
};

}  // namespace iceload
