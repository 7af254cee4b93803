#include "iceload/scenarios/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <optional>

#include "iceload/rundir/atomic.hpp"
#include "iceload/rundir/layout.hpp"

namespace iceload::scenarios {

namespace fs = std::filesystem;

namespace {

const DofScore* find_dof(const Scores& s, const std::string& dof) {
  const auto it =
      std::find_if(s.dofs.begin(), s.dofs.end(), [&](const DofScore& d) { return d.dof == dof; });
  return it == s.dofs.end() ? nullptr : &*it;
}

const BandScore* find_band(const DofScore& d, double cutoff_hz) {
  const auto it = std::find_if(d.bands.begin(), d.bands.end(), [&](const BandScore& b) {
    return std::abs(b.cutoff_hz - cutoff_hz) < 1e-12;
  });
  return it == d.bands.end() ? nullptr : &*it;
}

}  // namespace

std::vector<ComparedEstimate> compare_pipelines(const Scenario& s, const fs::path& run_dir,
                                                const VesselParams& told,
                                                const std::optional<VesselParams>& identified,
                                                const ClosedLoopCallbacks& cb) {
  const fs::path root = run_dir / rundir::kCompareDir;
  fs::remove_all(root);
  std::vector<ComparedEstimate> out;
  for (const ComparedPipeline& p : kComparedPipelines) {
    if (p.identified && !identified) continue;
    if (cb.stage) cb.stage(p.name);
    const fs::path dir = root / p.name;
    fs::create_directories(dir);
    ComparedEstimate c{p.name, p.pipeline, p.smooth, {}, 0.0};
    if (s.pipeline == p.pipeline && s.smooth == p.smooth && s.identify == p.identified) {
      rundir::copy_file_atomic(run_dir / rundir::kEstimateFile, dir / rundir::kEstimateFile);
    } else {
      EstimateRequest request;
      request.pipeline = p.pipeline;
      request.options = s.estimator;
      request.smooth = p.smooth;
      request.on_progress = cb.progress;
      request.on_event = cb.event;
      c.wall = estimate_run_directory(run_dir, p.identified ? *identified : told, request,
                                      dir / rundir::kEstimateFile)
                   .wall;
    }
    ScoreOptions o = s.score;
    o.pipeline = std::string(to_string(p.pipeline)) + (p.smooth ? " --smooth" : "");
    c.scores = score_estimate(run_dir, dir / rundir::kEstimateFile, o);
    if (p.identified) c.scores.pipeline += " (identified)";
    write_metrics_json(c.scores, dir / rundir::kMetricsFile);
    out.push_back(std::move(c));
  }
  return out;
}

std::string format_comparison(const std::vector<ComparedEstimate>& compared) {
  std::string out;
  auto o = std::back_inserter(out);
  // The DoFs any estimate has, in X Y Z K M N order; the bands of the first.
  std::vector<std::string> dofs;
  for (const char* d : rundir::kDofNames) {
    for (const ComparedEstimate& c : compared) {
      if (find_dof(c.scores, d)) {
        dofs.emplace_back(d);
        break;
      }
    }
  }
  std::vector<double> cutoffs;
  if (!compared.empty() && !compared.front().scores.dofs.empty()) {
    for (const BandScore& b : compared.front().scores.dofs.front().bands)
      cutoffs.push_back(b.cutoff_hz);
  }
  const int kCell = compared.size() > 3 ? 28 : 24;
  fmt::format_to(o,
                 "comparison (compare/): the same log, scored after {:.0f} s; mean error = "
                 "estimate − truth; per band NRMSE / corr\n",
                 compared.empty() ? 0.0 : compared.front().scores.skip);
  fmt::format_to(o, "{:<4} {:<10}", "DoF", "");
  for (const ComparedEstimate& c : compared)
    fmt::format_to(o, " {:>{}}", c.scores.pipeline, kCell);
  fmt::format_to(o, "\n");
  for (const std::string& d : dofs) {
    const bool moment = d == "K" || d == "M" || d == "N";  // rundir::is_moment by name
    fmt::format_to(o, "{:<4} {:<10}", d, "mean error");
    for (const ComparedEstimate& c : compared) {
      const DofScore* s = find_dof(c.scores, d);
      const std::string cell =
          s ? fmt::format("{:+.1f} {} {:+.1f} %", (s->mean_est - s->mean_true) / 1e3,
                          moment ? "kNm" : "kN", 100.0 * s->mean_rel_error)
            : "–";
      fmt::format_to(o, " {:>{}}", cell, kCell);
    }
    fmt::format_to(o, "\n");
    for (double fc : cutoffs) {
      fmt::format_to(o, "{:<4} {:<10}", "", fmt::format("{:g} Hz", fc));
      for (const ComparedEstimate& c : compared) {
        const DofScore* s = find_dof(c.scores, d);
        const BandScore* b = s ? find_band(*s, fc) : nullptr;
        const std::string cell = b ? fmt::format("{:.3f} / {:.3f}", b->nrmse, b->corr) : "–";
        fmt::format_to(o, " {:>{}}", cell, kCell);
      }
      fmt::format_to(o, "\n");
    }
  }
  return out;
}

}  // namespace iceload::scenarios
