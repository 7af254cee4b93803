// The IMU-layout design tool's prediction (`iceload design`, docs/design.md): the standard
// deviation of the ice-load error each pipeline makes from sensor noise alone, per DoF and per
// scoring band, for a layout of IMUs — without simulating.
//
// The method is a linear covariance analysis in the frequency domain about one operating point (a
// straight transit at constant speed, level, heading north):
//   sensor noise → (the layout) → the virtual accelerometer's noise (f₀, α)      [WLS or G(l_c)⁻¹]
//   → the pipeline's filters in steady state, as linear time-invariant systems   [continuous gains]
//   → the ice load's error spectrum S_e(f) through the load Jacobians             [the estimator's]
//   → σ²_band = ∫ S_e(f) |L_band(f)|² df, L the scoring's zero-phase low-pass.
// Every noise is a sum of independent unit white sources shaped in frequency (white, first-order
// Gauss–Markov, random walk), so the variance splits exactly into an error budget per source.
// What it cannot predict — the load models' error, the paper pipeline's acceleration-induced
// attitude error, anything the ship's own motion does to the filters — is named in `caveats`.
//
// The model (DesignModel) is built once per vessel, grade and options — the filters' steady-state
// gains and every layout-independent transfer — and evaluates a layout in well under a
// millisecond (DesignModel::predict), so an optimiser can try thousands.
#pragma once

#include <array>
#include <complex>
#include <string>
#include <vector>

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/pipeline.hpp"
#include "iceload/estimator/vessel.hpp"

namespace iceload::design {

// One inertial axis as a datasheet gives it (SI units; the simulator's grades: sensors.hpp).
struct InertialNoise {
  double noise_density = 0.0;     // white, unit/√Hz
  double bias_instability = 0.0;  // first-order Gauss–Markov σ, unit
  double bias_time = 100.0;       // its correlation time, s
  double bias_random_walk = 0.0;  // unit/s/√Hz
};

// What the prediction needs of the sensors: the IMU grade (every IMU alike) and the aiding.
struct SensorNoise {
  std::string grade = "custom";
  InertialNoise accel, gyro;                                      // m/s² and rad/s
  double imu_rate = 100.0;                                        // Hz
  double gnss_sigma_horizontal = 0.5, gnss_sigma_vertical = 1.0;  // m, white per fix
  double gnss_rate = 1.0;                                         // Hz
  double heading_sigma = 0.1 * kDegToRad;                         // rad, white per sample
  double heading_rate = 10.0;                                     // Hz
};

// The operating point: a straight transit at `speed`, with the relative wind and shaft speed the
// propulsion balance is found at (the propellers' pitch that makes the told model's surge force
// zero), over a scored window of `window` seconds (the lowest frequency integrated is 1/window:
// what a window's mean-free error can show).
struct OperatingPoint {
  double speed = 6.0;                    // m/s
  double wind_speed = 10.0;              // m/s, relative
  double wind_angle = 30.0 * kDegToRad;  // rad, relative, from the bow
  double shaft_rpm = 135.0;              // rev/min, both shafts
  double window = 600.0;                 // s
  double settle = 300.0;                 // s of filter operation before the gains are taken
};

// The scoring's bands (zero-phase low-pass cut-offs, Hz) and the planar DoFs.
inline constexpr std::array<double, 3> kBands = {0.05, 0.2, 1.0};
inline constexpr std::array<const char*, 3> kBandNames = {"0.05", "0.2", "1"};
inline constexpr std::array<const char*, 4> kDofNames = {"X", "Y", "K", "N"};
// The sources of the error budget.
enum class Source { accel_noise, accel_bias, gyro_noise, gyro_bias, gnss, heading };
inline constexpr int kSources = 6;
inline constexpr std::array<const char*, kSources> kSourceNames = {
    "accelerometer noise", "accelerometer bias", "gyro noise", "gyro bias", "GNSS", "gyrocompass"};

// The paths by which the aided pipelines' error reaches the ice load: the measured a_b, α_b,
// ω_b directly, and the INS's attitude, velocity (and position) and bias estimates through the
// load Jacobians.
inline constexpr int kPaths = 4;
inline constexpr std::array<const char*, kPaths> kPathNames = {"direct", "attitude", "velocity",
                                                               "bias estimates"};

// σ of the ice-load error (N or N m) per DoF (X, Y, K, N) and band, and the variance per source.
struct PipelinePrediction {
  bool available = false;                        // the pipeline can run on this layout
  std::string why_not;                           // when not
  std::array<bool, 4> estimated{};               // DoFs the pipeline estimates
  std::array<std::array<double, 3>, 4> sigma{};  // [dof][band]
  // [dof][band][source]: variances, summing to sigma²
  std::array<std::array<std::array<double, kSources>, 3>, 4> budget{};
  // σ through each path [dof][band][path] (aided pipelines; NaN for the paper's): the paths are
  // correlated (the INS corrects with what the accelerometers measure), so these do not add.
  std::array<std::array<std::array<double, kPaths>, 3>, 4> path_sigma{};
};

struct LayoutPrediction {
  double condition_G =
      0.0;  // 2-norm condition number of G(l_c), eq. (10)–(11) (paper; 0: < 4 IMUs)
  double condition_wls = 0.0;  // of the aided pipeline's least squares A (rows [I −S(l_i)])
  PipelinePrediction paper, aided, aided_smoothed;
};

class DesignModel {
 public:
  // Throws InputError for an unusable vessel (make_pipeline's checks) or operating point.
  DesignModel(const VesselParams& vessel, const SensorNoise& sensors,
              const PipelineOptions& options = {}, const OperatingPoint& point = {});

  // The prediction for IMUs at `lever_arms_b` (body axes from CO, m; at least three).
  LayoutPrediction predict(const std::vector<Vec3>& lever_arms_b) const;

  const VesselParams& vessel() const { return vessel_; }
  const SensorNoise& sensors() const { return sensors_; }
  const OperatingPoint& point() const { return point_; }
  // What the prediction leaves out, for the report.
  static std::vector<std::string> caveats();

 private:
  struct Frequency {
    double f = 0.0, weight = 0.0;    // Hz; quadrature weight (df, both signs of f)
    std::array<double, 3> band{};    // |L_band(f)|²
    std::complex<double> lf_causal;  // the causal load filter's response
    double lf_smoothed = 0.0;        // the load smoother's (real: zero phase)
    // Aided: the residual's error per unit of each virtual-accelerometer channel (f₀ x, y, z,
    // α x, y, z), white and bias-shaped; and its rows on the layout-independent sources.
    // Index 0 the whole error, 1 + p its path p alone.
    using Channels = std::array<Eigen::Matrix<std::complex<double>, 4, 6>, kPaths + 1>;
    Channels aided_white, aided_bias, smoothed_white, smoothed_bias;
    // Paper: the ice load's error per unit of (a′, α^m), white and bias-shaped.
    Eigen::Matrix<std::complex<double>, 4, 6> paper_white, paper_bias;
  };
  VesselParams vessel_;
  SensorNoise sensors_;
  PipelineOptions options_;
  OperatingPoint point_;
  std::array<bool, 4> aided_dofs_{};
  std::vector<Frequency> freqs_;
  // Layout-independent variances [dof][band][source] per pipeline (gyro, GNSS, gyrocompass).
  using Budget = std::array<std::array<std::array<double, kSources>, 3>, 4>;
  Budget fixed_paper_{}, fixed_aided_{}, fixed_smoothed_{};
  // The same per path (summed over those sources) [dof][band][path].
  using PathBudget = std::array<std::array<std::array<double, kPaths>, 3>, 4>;
  PathBudget fixed_aided_paths_{}, fixed_smoothed_paths_{};
  // Of which the gyros' share, divided by n with the layout.
  PathBudget fixed_aided_paths_gyro_{}, fixed_smoothed_paths_gyro_{};
  double alpha_bias_walk_ = 0.0;  // the aided pipeline's α-bias filter
  // The accelerometers' bias density (Gauss–Markov and random walk) per frequency.
  std::vector<double> accel_gm_power_;

  void build();
};

}  // namespace iceload::design
