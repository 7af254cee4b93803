// Open-water identification (`iceload identify`): the told load models fitted to the log where
// the ice load is zero, with their covariance (README, "iceload identify"; docs/identification.md).
//
//   run directories → the aided pipeline, told model, causal (motion, inertia, wind, residual)
//     → OpenWaterLog at 10 Hz (block means)
//     → ice-free windows from the residual alone (detect_ice_free; never the truth)
//     → zero-phase low-pass, 1 Hz samples in the windows
//     → nonlinear least squares (Ceres) of inertia − wind = prop(θ) + hydro(θ) in X, Y, N
//     → θ, its covariance, what the data determine, and a vessel.toml for both pipelines.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "iceload/estimator/pipeline.hpp"
#include "iceload/estimator/vessel.hpp"

namespace iceload::identification {

// What the fit needs of a log, as block means over `1 / rate` s. DoF order (X, Y, N).
struct OpenWaterLog {
  std::string source;  // the run directory
  double rate = 10.0;  // Hz
  std::vector<double> t;
  std::vector<Vec3> v_b;                    // body velocity (u, v, w), m/s
  std::vector<double> psi_dot;              // heading rate, rad/s (the yaw damping's ψ̇)
  std::vector<Vec3> inertia, wind;          // told inertia load and told wind load (X, Y, N)
  std::vector<Vec3> residual, sigma;        // told-model ice load and its σ (X, Y, N)
  std::vector<PropulsionState> propulsion;  // the last logged state in each block (rpm, P/D, δ)
  size_t size() const { return t.size(); }
};

// The aided pipeline, causal, over `run_dir` with the told vessel; InputError as estimate.
OpenWaterLog record_open_water_log(const std::filesystem::path& run_dir, const VesselParams& told,
                                   const PipelineOptions& options = {}, double rate = 10.0);

// An interval of time [from, to], s.
struct Window {
  double from = 0.0, to = 0.0;
  double length() const { return to - from; }
};

// Ice-free seconds from the told-model residual alone (docs/identification.md):
//   the residual minus its running median over `trend_window` (the model error is slow) is
//   compared, in every `window` s, with `threshold` × the pipeline's own σ: ice is impulsive,
//   floe strikes put meganewtons into the residual within a second, the sensing noise a few kN.
//   A second is ice-free when its window and those `guard` s either side are quiet in X, Y and N;
//   runs shorter than `min_length` are dropped. No second of the first `settle` s of the log is
//   called ice-free: while the INS settles its σ is large and the test cannot tell.
struct IceFreeOptions {
  double settle = 60.0;        // s
  double window = 1.0;         // s
  double trend_window = 30.0;  // s
  double threshold = 5.0;  // × σ of the residual (a Gaussian sample exceeds it once in 2·10⁶)
  double guard = 3.0;      // s
  double min_length = 30.0;  // s
};
struct IceFreeDetection {
  std::vector<double> second_t;  // start of each whole second of the log
  std::vector<bool> ice_free;    // per second
  std::vector<Window> windows;   // runs of ice-free seconds of at least min_length
  double ice_free_seconds() const;
};
IceFreeDetection detect_ice_free(const OpenWaterLog& log, const IceFreeOptions& options = {});

struct IdentifyOptions {
  // Windows given by the user, applied to every log (empty: detect_ice_free).
  std::vector<Window> windows;
  IceFreeOptions ice_free;
  double lowpass_hz = 0.1;          // zero-phase low-pass before sampling (the loads' slow part)
  double sample_rate = 1.0;         // Hz, the fit's samples
  double edge_margin = 15.0;        // s cut from each window's ends (the low-pass's transient)
  bool ahead_only = true;           // leave out samples with a reversed pitch or rpm within
                                    // `astern_margin` s: the ice-going operating point is ahead,
                                    // and the told series' astern branch is another curve
  double astern_margin = 10.0;      // s
  double correlation_time = 60.0;   // s, the longest lag of the serial-correlation correction
  double huber = 2.0;               // Huber loss beyond this many robust σ (manoeuvres the told
                                    // model's form cannot follow weigh as outliers)
  double min_open_water = 120.0;    // s of ice-free samples in all: below, refused
  double max_relative_sigma = 0.9;  // a parameter whose posterior σ is above this × its prior σ
                                    // (the data hardly inform it) is held at told
  std::vector<std::string> fixed;   // keys held at their told value by the user
};

struct FittedParameter {
  std::string key;  // vessel.toml key (model_parameters())
  double told = 0.0, value = 0.0, sigma = 0.0;
  bool fitted = false;
  std::string note;  // why it was held, when it was
};

// The net open-water surge force (1 − t) T − R at a speed the log holds, as fitted.
struct SurgeBalance {
  double speed = 0.0;       // m/s, bin centre
  double seconds = 0.0;     // ice-free samples in the bin
  double told_net = 0.0;    // N, mean of the told model's prop + hydro X over the bin
  double fitted_net = 0.0;  // N, the fitted model's
  double sigma = 0.0;       // N, σ of the fitted mean from the parameters' covariance
  double thrust = 0.0;      // N, the fitted (1 − t) T at the bin's mean state
};

struct Identification {
  VesselParams vessel;  // the told vessel with the fitted values and [model_uncertainty]
  std::vector<FittedParameter> parameters;
  Eigen::MatrixXd correlation;  // of the fitted parameters, in `parameters` order of fitted ones
  std::vector<std::string> fitted_keys;
  // What the data determine: eigenvectors of the fitted parameters' correlation-scaled
  // information, with their standard deviation in units of the prior σ (small = determined).
  struct Combination {
    double sigma_prior_units = 0.0;
    std::vector<std::pair<std::string, double>> weights;  // key, weight (unit vector)
  };
  std::vector<Combination> combinations;
  std::vector<SurgeBalance> surge;
  Vec3 rms_told = Vec3::Zero(), rms_fitted = Vec3::Zero();  // residual RMS (X, Y, N), N and N m
  Vec3 variance_inflation = Vec3::Ones();  // per DoF, serial correlation (Newey–West)
  double seconds = 0.0;                    // ice-free seconds used
  std::vector<std::pair<std::string, Window>> windows;  // log, window
  std::vector<std::string> messages;                    // what was held and why
};

// Fits the told vessel to the logs' open water. InputError: no open water, too little (names the
// minimum), or no excitation (the ship never moves ahead in the windows).
Identification identify(const std::vector<OpenWaterLog>& logs, const VesselParams& told,
                        const IdentifyOptions& options);

// The fit as text: parameters against told with σ, correlations, combinations, surge balance.
std::string format_identification(const Identification& id);

}  // namespace iceload::identification
