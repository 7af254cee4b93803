// The streaming seam: a pipeline takes samples in time order and returns an estimate per IMU
// epoch, causally (no look-ahead), so the same code runs on a ship in real time and offline
// over a log. Pipelines are chosen by PipelineKind, parsed from its name once where the name
// enters (the command line, a scenario file); "paper" is the method of the seed paper.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "iceload/estimator/aided_ins.hpp"
#include "iceload/estimator/attitude_filter.hpp"
#include "iceload/estimator/health.hpp"
#include "iceload/estimator/imu_fault_detector.hpp"
#include "iceload/estimator/innovation_gate.hpp"
#include "iceload/estimator/linear_motion_filter.hpp"
#include "iceload/estimator/samples.hpp"
#include "iceload/estimator/vessel.hpp"

namespace iceload {

enum class PipelineKind { paper, aided };
// The name of a pipeline: "paper", "aided" (the one place names are spelled).
std::string_view to_string(PipelineKind kind);
// The kind of a name; nullopt for an unknown one.
std::optional<PipelineKind> parse_pipeline_kind(std::string_view name);
// The one message for an unknown name: "unknown pipeline 'x' (known: paper, aided)".
std::string unknown_pipeline_message(std::string_view name);
// parse_pipeline_kind, or InputError with unknown_pipeline_message prefixed by `key` + ": " (when
// given, e.g. "--pipeline").
PipelineKind pipeline_kind(std::string_view name, std::string_view key = {});

class Pipeline {
 public:
  virtual ~Pipeline() = default;
  virtual PipelineKind kind() const = 0;
  std::string_view name() const { return to_string(kind()); }
  // Which of (X, Y, Z, K, M, N) the pipeline estimates loads for.
  virtual std::array<bool, 6> estimated_dofs() const = 0;

  virtual void on_gnss(const GnssFix& fix) = 0;
  virtual void on_heading(const HeadingSample& sample) = 0;
  virtual void on_wind(const WindSample& sample) = 0;
  virtual void on_propulsion(const PropulsionSample& sample) = 0;
  // A speed log's reading (vessel.toml [speed_log]); pipelines that do not use one ignore it.
  virtual void on_speed_log(const SpeedLogSample& sample) { (void)sample; }
  // Processes one IMU epoch; returns true and fills `out` once the filters are initialised and
  // every load input has arrived.
  virtual bool on_imu(const ImuEpoch& epoch, Estimate& out) = 0;

  // Whether epochs with IMUs marked not valid may be given (else the log must be complete).
  virtual bool tolerates_imu_faults() const { return false; }
  // Whether estimates carry ice_sigma and the NIS columns.
  virtual bool reports_uncertainty() const { return false; }
  // Smoothing over a whole log: keep_history() before the causal pass; after it, smooth()
  // reads the causal rows (`open_causal` opens them afresh, as often as needed; the reader
  // returns false at the end) and writes the smoothed rows, same columns, in order.
  using RowReader = std::function<bool(std::vector<double>& row)>;
  virtual bool can_smooth() const { return false; }
  virtual void keep_history() {}
  virtual void smooth(const std::function<RowReader()>& open_causal,
                      const std::vector<std::string>& columns,
                      const std::function<void(const std::vector<double>&)>& write) {
    (void)open_causal, (void)columns, (void)write;
  }

  // Events worth telling the user (an IMU dropped or taken back, an inconsistent filter).
  using EventSink = std::function<void(double t, const std::string& message)>;
  virtual void set_event_sink(EventSink sink) { sink_ = std::move(sink); }
  // Failed factorisations so far, by kind (health.hpp); report_health() sends one event per
  // kind (at its first time, with the count) — called once at the end of a run.
  virtual const HealthLog& health() const { return health_; }
  virtual void report_health() const;

 protected:
  void report(double t, const std::string& message) const {
    if (sink_) sink_(t, message);
  }
  HealthLog health_;

 private:
  EventSink sink_;
};

// The aided pipeline's own tuning (README, "Estimator options", [aided]).
struct AidedOptions {
  AidedInsOptions ins;
  double sigma_accel = 6.0e-3;  // m/s² per sample, one IMU's accelerometer (WLS weights and
                                // the load residual's noise)
  std::vector<double> imu_sigma_accel;  // per IMU, overrides sigma_accel (empty: all equal)
  double sigma_gyro = 1.2e-3;           // rad/s per sample, one IMU's gyro
  double load_bandwidth = 2.0;          // Hz, cut-off of the causal ice-load filter
  double alpha_bias_walk = 1.0e-7;      // rad/s²/√s, random walk of the WLS α bias
  double imu_return_time = 1.0;         // s of valid data before a dropped IMU is taken back
  double nis_window = 60.0;             // s, averaging window of the NIS monitor
  // The speed log (vessel.toml [speed_log]): its 1σ per axis as the filter takes it (noise and
  // scale error together), the averaging time of the current it measures against GNSS, and the
  // GNSS silence after which it aids the INS instead.
  double speed_log_sigma = 0.05;  // m/s
  double current_time = 300.0;    // s
  double gnss_outage = 3.0;       // s
  // IMU fault detection and exclusion (imu_fault_detector.hpp).
  ImuFaultOptions imu_faults;
};

// Tuning of every pipeline, with documented defaults (README, "Estimator options").
struct PipelineOptions {
  AttitudeFilterOptions attitude;
  LinearMotionFilterOptions linear;
  AidedOptions aided;
  GateOptions gates;             // innovation gates of both pipelines ([gates])
  double max_condition = 1.0e3;  // refuse IMU layouts whose G(l_c) is worse conditioned
};

// Parses an options file ([attitude], [linear], [layout] tables); InputError on bad keys. The
// text overload reads the file's contents, `source_name` standing for the file in messages.
PipelineOptions parse_pipeline_options(const std::filesystem::path& file);
PipelineOptions parse_pipeline_options_text(std::string_view text, const std::string& source_name);
class TomlTable;
// The same tables read from an open TOML table (e.g. a scenario's [estimator]); the caller
// finishes `root`.
void read_pipeline_options(TomlTable& root, PipelineOptions& options);

std::vector<std::string> pipeline_names();
// Throws InputError for an unusable vessel.
std::unique_ptr<Pipeline> make_pipeline(PipelineKind kind, const VesselParams& vessel,
                                        const PipelineOptions& options = {});
// By name (library convenience): also InputError for an unknown name (listing the known ones).
std::unique_ptr<Pipeline> make_pipeline(std::string_view name, const VesselParams& vessel,
                                        const PipelineOptions& options = {});

}  // namespace iceload
