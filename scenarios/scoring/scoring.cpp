#include "iceload/scenarios/scoring.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/lowpass.hpp"
#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/interpolate.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/table.hpp"

namespace iceload::scenarios {

namespace fs = std::filesystem;

namespace {

using rundir::kDofNames;
using rundir::load_column;

double mean(const std::vector<double>& x, size_t from) {
  double s = 0.0;
  for (size_t i = from; i < x.size(); ++i)
    s += x[i];
  return s / static_cast<double>(x.size() - from);
}

BandScore band_score(const std::vector<double>& truth, const std::vector<double>& est,
                     size_t from) {
  const double mt = mean(truth, from), me = mean(est, from);
  double se = 0.0, st = 0.0, ss = 0.0, cte = 0.0;
  for (size_t i = from; i < truth.size(); ++i) {
    const double dt = truth[i] - mt, de = est[i] - me;
    se += (est[i] - truth[i]) * (est[i] - truth[i]);
    st += dt * dt;
    ss += de * de;
    cte += dt * de;
  }
  const double n = static_cast<double>(truth.size() - from);
  BandScore b;
  b.rmse = std::sqrt(se / n);
  b.nrmse = st > 0.0 ? b.rmse / std::sqrt(st / n) : 0.0;
  b.corr = st > 0.0 && ss > 0.0 ? cte / std::sqrt(st * ss) : 0.0;
  return b;
}

}  // namespace

Scores score_run(const fs::path& run_dir, const ScoreOptions& o) {
  return score_estimate(run_dir, run_dir / rundir::kEstimateFile, o);
}

Scores score_estimate(const fs::path& run_dir, const fs::path& est_path, const ScoreOptions& o) {
  if (!fs::exists(est_path)) throw InputError(fmt::format("{}: file not found", est_path.string()));
  // The DoFs the pipeline estimated are the ice_* columns present.
  const std::vector<std::string> header = csv_header(est_path);
  std::vector<int> dofs;
  for (int i = 0; i < 6; ++i) {
    if (std::find(header.begin(), header.end(), load_column("ice", i)) != header.end())
      dofs.push_back(i);
  }
  if (dofs.empty()) {
    throw InputError(
        fmt::format("{}: no ice_* column (header: {})", est_path.string(), fmt::join(header, ",")));
  }
  // The motion scored (roll, pitch, heading; body velocity; acceleration of CO), by name.
  const std::array<std::string, 9> motion_names = {"roll", "pitch", "yaw", "u", "v",
                                                   "w",    "ax",    "ay",  "az"};
  std::vector<std::string> motion_cols = {"t"};
  motion_cols.insert(motion_cols.end(), motion_names.begin(), motion_names.end());
  std::vector<std::string> est_cols = motion_cols, load_cols = {"t"};
  for (int i : dofs) {
    est_cols.push_back(load_column("ice", i));
    load_cols.push_back(load_column("ice", i));
  }
  // The reported standard deviations, where the pipeline writes them.
  const bool has_sigma =
      std::find(header.begin(), header.end(), load_column("ice_sigma", dofs[0])) != header.end();
  if (has_sigma) {
    for (int i : dofs)
      est_cols.push_back(load_column("ice_sigma", i));
  }
  const bool has_slow =
      has_sigma && std::find(header.begin(), header.end(),
                             load_column("ice_sigma_slow", dofs[0])) != header.end();
  if (has_slow) {
    for (int i : dofs)
      est_cols.push_back(load_column("ice_sigma_slow", i));
  }
  const rundir::Table est = rundir::read_table(est_path, est_cols);
  const rundir::Table motion = rundir::read_table(run_dir / rundir::kTruthMotionFile, motion_cols);
  const rundir::Table loads = rundir::read_table(run_dir / rundir::kTruthLoadsFile, load_cols);
  const std::vector<double>& t_est = est.at("t");
  if (t_est.size() < 10) {
    throw InputError(fmt::format("{}: {} rows, too few to score", est_path.string(), t_est.size()));
  }

  Scores s;
  s.scenario = o.scenario;
  s.pipeline = o.pipeline;
  // The estimate says which pipeline made it ("# iceload estimate --pipeline NAME [--smooth]").
  {
    std::ifstream in(est_path);
    std::string first;
    std::getline(in, first);
    const std::string tag = "# iceload estimate --pipeline ";
    if (first.rfind(tag, 0) == 0) s.pipeline = first.substr(tag.size());
  }
  s.skip = o.skip;
  const size_t n = t_est.size();
  const double fs_hz = (static_cast<double>(n) - 1.0) / (t_est.back() - t_est.front());
  const double t_start = t_est.front() + o.skip;
  const size_t from =
      static_cast<size_t>(std::lower_bound(t_est.begin(), t_est.end(), t_start) - t_est.begin());
  if (from + 10 >= n) {
    throw InputError(fmt::format("{}: the log ({:.1f} s) is shorter than the scoring skip of {} s",
                                 est_path.string(), t_est.back() - t_est.front(), o.skip));
  }
  s.duration = t_est.back() - t_est[from];
  s.samples = static_cast<long>(n - from);

  // Loads per DoF.
  for (size_t k = 0; k < dofs.size(); ++k) {
    const std::string ice = load_column("ice", dofs[k]);
    const std::vector<double> truth = rundir::interpolate(loads.at("t"), loads.at(ice), t_est);
    const std::vector<double>& e = est.at(ice);
    DofScore d;
    d.dof = kDofNames[static_cast<size_t>(dofs[k])];
    d.mean_true = mean(truth, from);
    d.mean_est = mean(e, from);
    d.mean_rel_error =
        d.mean_true != 0.0 ? (d.mean_est - d.mean_true) / std::abs(d.mean_true) : 0.0;
    for (double fc : o.cutoffs_hz) {
      BandScore b =
          band_score(lowpass_zero_phase(truth, fc, fs_hz), lowpass_zero_phase(e, fc, fs_hz), from);
      b.cutoff_hz = fc;
      d.bands.push_back(b);
    }
    if (has_sigma) {
      const std::vector<double>& sigma = est.at(load_column("ice_sigma", dofs[k]));
      const double fc = o.consistency_cutoff_hz;
      const std::vector<double> t_lp = lowpass_zero_phase(truth, fc, fs_hz);
      const std::vector<double> e_lp = lowpass_zero_phase(e, fc, fs_hz);
      ConsistencyScore& c = d.consistency;
      c.available = true;
      c.cutoff_hz = fc;
      double nees = 0.0, inside = 0.0, sum_sigma = 0.0;
      for (size_t i = from; i < n; ++i) {
        const double z = (e_lp[i] - t_lp[i]) / sigma[i];
        nees += z * z;
        inside += std::abs(z) <= 2.0 ? 1.0 : 0.0;
        sum_sigma += sigma[i];
      }
      const double m = static_cast<double>(n - from);
      c.nees = nees / m;
      c.coverage = inside / m;
      c.mean_sigma = sum_sigma / m;
      if (has_slow) {
        // Means over whole windows: σ² of a mean = mean(σ_slow²) + mean(σ² − σ_slow²) · 1 s / T.
        const std::vector<double>& slow = est.at(load_column("ice_sigma_slow", dofs[k]));
        const double T = o.mean_window;
        c.mean_window = T;
        double sum_z2 = 0.0;
        long windows = 0;
        // Whole windows [t_from + w T, t_from + (w + 1) T) of the scored part.
        const double t_from = t_est[from];
        const long n_windows = static_cast<long>(std::floor((t_est[n - 1] - t_from) / T));
        std::vector<double> err(static_cast<size_t>(std::max(0L, n_windows)), 0.0),
            s2(err.size(), 0.0), f2(err.size(), 0.0), cnt(err.size(), 0.0);
        for (size_t q = from; q < n; ++q) {
          const auto w = static_cast<long>(std::floor((t_est[q] - t_from) / T));
          if (w < 0 || w >= n_windows) continue;
          const auto wi = static_cast<size_t>(w);
          err[wi] += e[q] - truth[q];
          s2[wi] += slow[q] * slow[q];
          f2[wi] += std::max(0.0, sigma[q] * sigma[q] - slow[q] * slow[q]);
          cnt[wi] += 1.0;
        }
        for (size_t w = 0; w < err.size(); ++w) {
          if (cnt[w] == 0.0) continue;
          const double var_mean = s2[w] / cnt[w] + (f2[w] / cnt[w]) * (1.0 / T);
          sum_z2 += (err[w] / cnt[w]) * (err[w] / cnt[w]) / var_mean;
          ++windows;
        }
        c.windows = windows;
        c.nees_of_means = windows > 0 ? sum_z2 / static_cast<double>(windows) : 0.0;
      }
    }
    s.dofs.push_back(d);
    if (dofs[k] == 0) {
      s.palmer_croasdale.mean_true_surge = -d.mean_true;
      s.palmer_croasdale.mean_est_surge = -d.mean_est;
    }
  }

  // Motion.
  // Motion, in the order of motion_names.
  std::array<std::vector<double>, 9> truth_m;
  std::array<const std::vector<double>*, 9> est_m{};
  for (size_t c = 0; c < 9; ++c) {
    truth_m[c] = rundir::interpolate(motion.at("t"), motion.at(motion_names[c]), t_est);
    est_m[c] = &est.at(motion_names[c]);
  }
  double sr = 0, sp = 0, sh = 0, sv = 0, sa = 0, pmax = 0;
  for (size_t i = from; i < n; ++i) {
    const double dr = (*est_m[0])[i] - truth_m[0][i];
    const double dp = (*est_m[1])[i] - truth_m[1][i];
    const double dh = wrap_pi((*est_m[2])[i] - truth_m[2][i]);
    sr += dr * dr, sp += dp * dp, sh += dh * dh;
    pmax = std::max(pmax, std::abs(dp));
    for (size_t c = 3; c < 6; ++c)
      sv += std::pow((*est_m[c])[i] - truth_m[c][i], 2);
    for (size_t c = 6; c < 9; ++c)
      sa += std::pow((*est_m[c])[i] - truth_m[c][i], 2);
  }
  double sa1 = 0;
  for (size_t c = 6; c < 9; ++c) {
    const auto e1 = lowpass_zero_phase(*est_m[c], 1.0, fs_hz);
    const auto t1 = lowpass_zero_phase(truth_m[c], 1.0, fs_hz);
    for (size_t i = from; i < n; ++i)
      sa1 += (e1[i] - t1[i]) * (e1[i] - t1[i]);
  }
  const double m = static_cast<double>(n - from);
  s.motion.roll_deg_rmse = std::sqrt(sr / m) * kRadToDeg;
  s.motion.pitch_deg_rmse = std::sqrt(sp / m) * kRadToDeg;
  s.motion.heading_deg_rmse = std::sqrt(sh / m) * kRadToDeg;
  s.motion.pitch_deg_max = pmax * kRadToDeg;
  s.motion.velocity_rmse = std::sqrt(sv / m);
  s.motion.accel_rmse = std::sqrt(sa / m);
  s.motion.accel_rmse_1hz = std::sqrt(sa1 / m);

  // Eq. (46) over the thickness range.
  s.palmer_croasdale.thickness = o.thickness;
  for (int i = 0; i < 3; ++i) {
    s.palmer_croasdale.load[i] =
        palmer_croasdale_load(o.managed_ice, o.beam, o.length, o.thickness[i]);
  }
  return s;
}

std::string format_scores(const Scores& s) {
  std::string out;
  auto o = std::back_inserter(out);
  fmt::format_to(o, "scenario {}  pipeline {}  scored {:.0f} s (after {:.0f} s)\n", s.scenario,
                 s.pipeline, s.duration, s.skip);
  fmt::format_to(o, "{:<4} {:>12} {:>12} {:>8}", "DoF", "mean true", "mean est", "rel err");
  // RMSE in kN (kN m for moments); NRMSE = RMSE / std(truth) (0 where the truth is constant).
  if (!s.dofs.empty()) {
    for (const BandScore& b : s.dofs.front().bands) {
      fmt::format_to(o, " | {:>5g} Hz: {:>8} {:>6} {:>6}", b.cutoff_hz, "RMSE", "NRMSE", "corr");
    }
  }
  fmt::format_to(o, "\n");
  for (const DofScore& d : s.dofs) {
    const bool moment = d.dof == "K" || d.dof == "M" || d.dof == "N";
    fmt::format_to(o, "{:<4} {:>9.1f} {:<2} {:>9.1f} {:<2} {:>7.1f}%", d.dof, d.mean_true / 1e3,
                   moment ? "kNm" : "kN", d.mean_est / 1e3, moment ? "kNm" : "kN",
                   100.0 * d.mean_rel_error);
    for (const BandScore& b : d.bands) {
      fmt::format_to(o, " | {:>9.1f} {:>8} {:>6.3f} {:>6.3f}", b.rmse / 1e3, "", b.nrmse, b.corr);
    }
    fmt::format_to(o, "\n");
  }
  for (const DofScore& d : s.dofs) {
    const ConsistencyScore& c = d.consistency;
    if (!c.available) continue;
    fmt::format_to(o,
                   "ice_sigma_{}: mean {:.1f} {}, NEES {:.2f} (1 if honest), {:.1f} % within 2σ "
                   "(both low-passed at {:g} Hz)",
                   d.dof, c.mean_sigma / 1e3,
                   d.dof == "X" || d.dof == "Y" || d.dof == "Z" ? "kN" : "kNm", c.nees,
                   100.0 * c.coverage, c.cutoff_hz);
    if (c.windows > 0)
      fmt::format_to(o, "; NEES of {:g} s means {:.2f} ({} windows)", c.mean_window,
                     c.nees_of_means, c.windows);
    fmt::format_to(o, "\n");
  }
  const MotionScore& m = s.motion;
  fmt::format_to(o,
                 "motion RMSE: roll {:.3f}°, pitch {:.3f}° (max {:.3f}°), heading {:.3f}°, "
                 "velocity {:.3f} m/s, acceleration {:.4f} m/s² ({:.4f} at 1 Hz)\n",
                 m.roll_deg_rmse, m.pitch_deg_rmse, m.pitch_deg_max, m.heading_deg_rmse,
                 m.velocity_rmse, m.accel_rmse, m.accel_rmse_1hz);
  const PalmerCroasdaleCheck& p = s.palmer_croasdale;
  fmt::format_to(o,
                 "eq. (46) surge resistance: {:.1f} / {:.1f} / {:.1f} kN at h = {:.2f} / {:.2f} / "
                 "{:.2f} m; mean estimated {:.1f} kN, true {:.1f} kN\n",
                 p.load[0] / 1e3, p.load[1] / 1e3, p.load[2] / 1e3, p.thickness[0], p.thickness[1],
                 p.thickness[2], p.mean_est_surge / 1e3, p.mean_true_surge / 1e3);
  return out;
}

}  // namespace iceload::scenarios
