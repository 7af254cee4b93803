// The told-model aided pipeline over a run directory, its rows reduced to block means.
#include <fmt/format.h>

#include "iceload/estimator/aided_pipeline.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/ingestion.hpp"
#include "iceload/estimator/run_log.hpp"
#include "iceload/identification/identify.hpp"

namespace iceload::identification {

namespace {

// Passes every sample on to the aided pipeline and keeps the propulsion state it was given
// (inside the ingestion guard: only the samples the guard let through).
class Recorder final : public Pipeline {
 public:
  Recorder(const VesselParams& v, const PipelineOptions& o)
      : inner_(std::make_unique<AidedPipeline>(v, o)) {}
  PipelineKind kind() const override { return inner_->kind(); }
  std::array<bool, 6> estimated_dofs() const override { return inner_->estimated_dofs(); }
  bool tolerates_imu_faults() const override { return inner_->tolerates_imu_faults(); }
  void on_gnss(const GnssFix& f) override { inner_->on_gnss(f); }
  void on_heading(const HeadingSample& s) override { inner_->on_heading(s); }
  void on_wind(const WindSample& s) override { inner_->on_wind(s); }
  void on_speed_log(const SpeedLogSample& s) override { inner_->on_speed_log(s); }
  void on_propulsion(const PropulsionSample& s) override {
    state_ = s.state;
    inner_->on_propulsion(s);
  }
  bool on_imu(const ImuEpoch& e, Estimate& out) override { return inner_->on_imu(e, out); }
  const PropulsionState& state() const { return state_; }

 private:
  std::unique_ptr<Pipeline> inner_;
  PropulsionState state_;
};

Vec3 xyn(const Vec6& load) {
  return {load(0), load(1), load(5)};
}

// Running sums of one block.
struct Block {
  long n = 0;
  double t0 = 0.0;
  Vec3 v = Vec3::Zero(), inertia = Vec3::Zero(), wind = Vec3::Zero(), residual = Vec3::Zero(),
       sigma2 = Vec3::Zero();
  double psi_dot = 0.0;
  PropulsionState state;
};

}  // namespace

OpenWaterLog record_open_water_log(const std::filesystem::path& run_dir, const VesselParams& told,
                                   const PipelineOptions& options, double rate) {
  auto owned = std::make_unique<Recorder>(told, options);
  const Recorder& recorder = *owned;
  IngestionGuard guard(std::move(owned), told);
  RunLogOptions log_options;
  log_options.imu_faults = guard.tolerates_imu_faults();
  log_options.nan_samples = guard.tolerates_imu_faults();
  RunLog log(run_dir, told, log_options);
  OpenWaterLog out;
  out.source = run_dir.string();
  out.rate = rate;
  const double dt = 1.0 / rate;
  Block b;
  auto flush = [&] {
    if (b.n == 0) return;
    const double k = 1.0 / static_cast<double>(b.n);
    out.t.push_back(b.t0 + 0.5 * dt);
    out.v_b.push_back(b.v * k);
    out.psi_dot.push_back(b.psi_dot * k);
    out.inertia.push_back(b.inertia * k);
    out.wind.push_back(b.wind * k);
    out.residual.push_back(b.residual * k);
    out.sigma.push_back((b.sigma2 * k).cwiseSqrt());
    out.propulsion.push_back(b.state);
    b = Block{};
  };
  log.play(guard, [&](const Estimate& e) {
    const double t0 = std::floor(e.t * rate) / rate;
    if (b.n > 0 && t0 != b.t0) flush();
    if (b.n == 0) b.t0 = t0;
    ++b.n;
    // The velocity through the water (the aided pipeline's current; zero without a speed log).
    const Vec3 c_n(e.current_n.x(), e.current_n.y(), 0.0);
    b.v += e.v_b - R_nb_from_euler(e.euler).transpose() * c_n;
    b.psi_dot += (T_euler(e.euler) * e.omega_b).z();
    b.inertia += xyn(e.inertia);
    b.wind += xyn(e.wind);
    b.residual += xyn(e.ice);
    b.sigma2 += xyn(e.ice_sigma).cwiseAbs2();
    b.state = recorder.state();
  });
  flush();
  if (out.size() < 10)
    throw InputError(
        fmt::format("{}: the aided pipeline produced {} s of estimates, too few "
                    "to identify from",
                    run_dir.string(), static_cast<double>(out.size()) * dt));
  return out;
}

}  // namespace iceload::identification
