// The ingestion guard: every pipeline made by make_pipeline() sees its samples through it. It
// drops what is not data (not finite, outside the vessel's [limits]), marks a clipped or failed
// IMU sample not valid, watches each stream's silence, and puts all of it into the `quality`
// column and the end-of-run summary. The pipeline inside gates and excludes on top (innovation
// gates, IMU fault detection) and sets its own bits; the guard accounts for every row.
#pragma once

#include <memory>
#include <optional>

#include "iceload/estimator/pipeline.hpp"
#include "iceload/estimator/quality.hpp"

namespace iceload {

class IngestionGuard final : public Pipeline {
 public:
  IngestionGuard(std::unique_ptr<Pipeline> inner, const VesselParams& vessel);

  PipelineKind kind() const override { return inner_->kind(); }
  std::array<bool, 6> estimated_dofs() const override { return inner_->estimated_dofs(); }
  void on_gnss(const GnssFix& fix) override;
  void on_heading(const HeadingSample& sample) override;
  void on_wind(const WindSample& sample) override;
  void on_propulsion(const PropulsionSample& sample) override;
  void on_speed_log(const SpeedLogSample& sample) override;
  bool on_imu(const ImuEpoch& epoch, Estimate& out) override;

  // Any epoch may be given: the guard skips, for a pipeline that needs every IMU, the epochs
  // with one missing (flagged), and passes the others on.
  bool tolerates_imu_faults() const override { return true; }
  bool reports_uncertainty() const override { return inner_->reports_uncertainty(); }
  bool can_smooth() const override { return inner_->can_smooth(); }
  void keep_history() override { inner_->keep_history(); }
  void smooth(const std::function<RowReader()>& open_causal,
              const std::vector<std::string>& columns,
              const std::function<void(const std::vector<double>&)>& write) override {
    inner_->smooth(open_causal, columns, write);
  }
  void set_event_sink(EventSink sink) override {
    inner_->set_event_sink(sink);
    Pipeline::set_event_sink(std::move(sink));
  }
  const HealthLog& health() const override { return inner_->health(); }
  // The inner pipeline's health, then the dropped samples and every quality bit seen.
  void report_health() const override;

  const Pipeline& inner() const { return *inner_; }
  const QualityLog& quality_log() const { return quality_log_; }
  const DropLog& drops() const { return drops_; }

 private:
  // Counts a dropped sample, tells the first of each kind at once, flags the next row.
  void drop(std::string_view what, double t);

  std::unique_ptr<Pipeline> inner_;
  SensorLimits limits_;
  std::vector<std::string> imu_names_;
  QualityLog quality_log_;
  DropLog drops_;
  std::uint32_t pending_ = 0;  // bits of events since the last row
  std::optional<double> t_gnss_, t_heading_, t_wind_, t_propulsion_;
};

}  // namespace iceload
