#include "iceload/render/ice_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "figure_helpers.hpp"
#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/lowpass.hpp"

namespace iceload::render {

namespace {

using detail::hline;
using detail::line;
using detail::load_scale;
using detail::load_unit;
using detail::panel;
using detail::scaled;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSlowHz = 0.05;  // low-pass of u and r for finding the key moments

// Mean sample rate of a time column, as the scoring computes it.
double rate_hz(const std::vector<double>& t) {
  return t.size() > 1 ? (double(t.size()) - 1.0) / (t.back() - t.front()) : 1.0;
}

// `y_src(t_src)` at `t`, the ends held where `t` runs past `t_src` (as the scoring clamps).
std::vector<double> held_at(const std::vector<double>& t_src, const std::vector<double>& y_src,
                            const std::vector<double>& t) {
  std::vector<double> y = interpolate(t_src, y_src, t);
  for (size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i]) && !t_src.empty())
      y[i] = t[i] < t_src.front() ? y_src.front() : y_src.back();
  }
  return y;
}

std::vector<double> lowpassed(const std::vector<double>& t, const std::vector<double>& y,
                              double fc) {
  return lowpass_zero_phase(y, fc, rate_hz(t));
}

// The y range of `series` over x in [from, to], padded by `pad` of its span.
Range range_over(const std::vector<const Series*>& series, double from, double to,
                 double pad = 0.08) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series* s : series) {
    for (const std::vector<double>* ys : {&s->y, &s->y2}) {
      for (size_t i = 0; i < std::min(s->x.size(), ys->size()); ++i) {
        if (s->x[i] < from || s->x[i] > to || !std::isfinite((*ys)[i])) continue;
        lo = std::min(lo, (*ys)[i]), hi = std::max(hi, (*ys)[i]);
      }
    }
  }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  const double span = std::max(hi - lo, 1e-9 * std::max(1.0, std::abs(hi)));
  return {lo - pad * span, hi + pad * span};
}

// The time of the largest `score(i)` over samples with t ≥ skip; NaN when there is none.
template <class F>
std::pair<double, double> arg_max(const std::vector<double>& t, double skip, F score) {
  double best = -std::numeric_limits<double>::infinity(), tb = kNaN;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < skip) continue;
    const double v = score(i);
    if (v > best) best = v, tb = t[i];
  }
  return {tb, best};
}

// The DoFs any shown estimate has and the truth has too, in X Y Z K M N order.
std::vector<std::string> shown_dofs(const RunData& run, const std::vector<ShownEstimate>& shown) {
  std::vector<std::string> out;
  for (const char* d : {"X", "Y", "Z", "K", "M", "N"}) {
    const std::string col = fmt::format("ice_{}", d);
    if (!run.loads->find(col)) continue;
    if (std::any_of(shown.begin(), shown.end(),
                    [&](const ShownEstimate& e) { return e.table->find(col) != nullptr; }))
      out.emplace_back(d);
  }
  return out;
}

// Truth and estimates of one DoF low-passed at `fc`, the truth at the first estimate's times.
struct LowPassed {
  Series raw_truth, truth;
  std::vector<Series> estimates;
};
LowPassed low_passed(const RunData& run, const std::vector<ShownEstimate>& shown,
                     const std::string& dof, double fc, bool labels) {
  const std::string col = "ice_" + dof;
  const double k = load_scale(dof);
  const std::vector<double>& tt = run.loads->at("t");
  LowPassed out;
  out.raw_truth =
      line(labels ? "true, raw" : "", tt, scaled(run.loads->at(col), k), colors::faint, 0.7);
  const std::vector<double>& t0 = shown.front().table->at("t");
  out.truth =
      line(labels ? "true" : "", t0,
           scaled(lowpassed(t0, held_at(tt, run.loads->at(col), t0), fc), k), colors::truth, 1.6);
  for (const ShownEstimate& e : shown) {
    const std::vector<double>* est = e.table->find(col);
    if (!est) continue;
    const std::vector<double>& te = e.table->at("t");
    out.estimates.push_back(
        line(labels ? e.label : "", te, scaled(lowpassed(te, *est, fc), k), e.color, 1.3));
  }
  return out;
}

// A panel of `lp` over [from, to]: y scaled to the low-passed curves, the raw truth behind.
Panel lowpassed_panel(std::string title, const std::string& dof, LowPassed lp, double from,
                      double to, double pad) {
  Panel p = panel(std::move(title), fmt::format("ice {} ({})", dof, load_unit(dof)));
  std::vector<const Series*> scaled_by = {&lp.truth};
  for (const Series& s : lp.estimates)
    scaled_by.push_back(&s);
  p.y_range = range_over(scaled_by, from, to, pad);
  p.series.push_back(std::move(lp.raw_truth));
  p.series.push_back(std::move(lp.truth));
  for (Series& s : lp.estimates)
    p.series.push_back(std::move(s));
  return p;
}

ReportPlot overview(const RunData& run, const std::vector<ShownEstimate>& shown,
                    const std::vector<std::string>& dofs, const std::vector<double>& cutoffs,
                    int width, double skip) {
  ReportPlot pl{"ice.png",
                fmt::format("Ice load per DoF (rows) low-passed at the scoring's cutoffs "
                            "(columns; zero-phase Butterworth, as the scoring): the truth black, "
                            "the raw 100 Hz truth faint behind (clipped), the estimates in colour. "
                            "The y axis fits the low-passed curves after t = {:g} s.",
                            skip),
                {}};
  Figure& f = pl.figure;
  f.title = "Ice load: estimated and true, low-passed";
  f.width = width;
  f.columns = int(cutoffs.size());
  f.height = 280 * int(dofs.size()) + 40;
  const std::vector<double>& t = shown.front().table->at("t");
  for (const std::string& d : dofs) {
    for (size_t c = 0; c < cutoffs.size(); ++c) {
      f.panels.push_back(
          lowpassed_panel(fmt::format("ice {}, low-passed at {:g} Hz", d, cutoffs[c]), d,
                          low_passed(run, shown, d, cutoffs[c], c == 0), skip, t.back(), 0.08));
      f.panels.back().x_range = Range{t.front(), t.back()};
    }
  }
  return pl;
}

std::optional<ReportPlot> zoom(const RunData& run, const std::vector<ShownEstimate>& shown,
                               const std::vector<std::string>& dofs, double fc, int width,
                               double skip) {
  const std::vector<KeyWindow> windows = key_windows(run, skip);
  if (windows.empty()) return std::nullopt;
  ReportPlot pl{"ice_zoom.png",
                fmt::format("Key moments (columns): the surge speed u and the ice load per DoF, "
                            "low-passed at {:g} Hz, the raw truth faint behind",
                            fc),
                {}};
  Figure& f = pl.figure;
  f.title = "Ice load at the key moments";
  f.width = width;
  f.columns = int(windows.size());
  f.height = 260 * int(dofs.size() + 1) + 40;
  const Table& mot = run.motion ? *run.motion : run.estimate;
  for (const KeyWindow& w : windows) {
    Panel u = panel(w.why, "u (m/s)");
    u.x_range = Range{w.from, w.to};
    u.series.push_back(line("true", mot.at("t"), mot.at("u"), colors::truth, 1.6));
    for (const ShownEstimate& e : shown)
      u.series.push_back(line(e.label, e.table->at("t"), e.table->at("u"), e.color, 1.2));
    f.panels.push_back(std::move(u));
  }
  for (const std::string& d : dofs) {
    for (const KeyWindow& w : windows) {
      f.panels.push_back(lowpassed_panel(fmt::format("ice {} at {:g} Hz, t = {:.0f} s", d, fc, w.t),
                                         d, low_passed(run, shown, d, fc, false), w.from, w.to,
                                         0.15));
      f.panels.back().x_range = Range{w.from, w.to};
    }
  }
  return pl;
}

ReportPlot errors(const RunData& run, const std::vector<ShownEstimate>& shown,
                  const std::vector<std::string>& dofs, double fc, int width, double skip) {
  ReportPlot pl{"ice_error.png",
                fmt::format("Ice-load error, estimate − truth, both low-passed at {:g} Hz (the "
                            "scoring's consistency check), one column per estimate; shaded: the "
                            "estimate's own ±2σ (ice_sigma_*) where it reports one",
                            fc),
                {}};
  Figure& f = pl.figure;
  f.title = "Ice-load error and the reported ±2σ";
  f.width = width;
  f.columns = int(shown.size());
  f.height = 260 * int(dofs.size()) + 40;
  const std::vector<double>& tt = run.loads->at("t");
  for (const std::string& d : dofs) {
    const std::string col = "ice_" + d;
    const double k = load_scale(d);
    for (const ShownEstimate& e : shown) {
      const std::vector<double>* est = e.table->find(col);
      Panel p = panel(fmt::format("{}: error {}", e.label, d),
                      fmt::format("error {} ({})", d, load_unit(d)));
      if (!est) {
        p.title += " (not estimated)";
        p.x_range = Range{run.estimate.at("t").front(), run.estimate.at("t").back()};
        f.panels.push_back(std::move(p));
        continue;
      }
      const std::vector<double>& te = e.table->at("t");
      const std::vector<double> truth = lowpassed(te, held_at(tt, run.loads->at(col), te), fc);
      const std::vector<double> lp = lowpassed(te, *est, fc);
      std::vector<double> err(te.size());
      for (size_t i = 0; i < te.size(); ++i)
        err[i] = (lp[i] - truth[i]) * k;
      if (const std::vector<double>* sigma = e.table->find("ice_sigma_" + d)) {
        Series band = line("±2σ reported", te, scaled(*sigma, -2.0 * k), e.color);
        band.y2 = scaled(*sigma, 2.0 * k);
        band.style = SeriesStyle::band;
        p.series.push_back(std::move(band));
      }
      p.series.push_back(line("estimate − truth", te, std::move(err), colors::error, 1.0));
      p.series.push_back(hline("", 0.0, colors::truth, false, 0.8));
      std::vector<const Series*> all;
      for (const Series& s : p.series)
        all.push_back(&s);
      p.y_range = range_over(all, skip, te.back(), 0.08);
      p.x_range = Range{te.front(), te.back()};
      f.panels.push_back(std::move(p));
    }
  }
  return pl;
}

}  // namespace

std::vector<double> score_cutoffs(const RunData& run) {
  std::vector<double> out;
  if (run.metrics) {
    for (const DofMetrics& d : run.metrics->dofs) {
      for (const BandMetrics& b : d.bands) {
        const double fc = b.cutoff_hz;
        if (fc > 0.0 && std::find(out.begin(), out.end(), fc) == out.end()) out.push_back(fc);
      }
    }
  }
  if (out.empty()) out = {0.05, 0.2, 1.0};
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<ShownEstimate> shown_estimates(const RunData& run) {
  std::vector<ShownEstimate> out;
  for (const ComparedRun& c : run.compared) {
    const Rgb color = c.name == "paper"                 ? colors::orange
                      : c.name == "aided"               ? colors::estimate
                      : c.name == "smoothed"            ? colors::green
                      : c.name == "aided_identified"    ? colors::purple
                      : c.name == "smoothed_identified" ? colors::brown
                                                        : colors::error;
    out.push_back({c.metrics && !c.metrics->pipeline.empty() ? c.metrics->pipeline : c.name,
                   &c.estimate, color});
  }
  if (out.empty()) {
    const std::string label =
        run.metrics && !run.metrics->pipeline.empty() ? run.metrics->pipeline : "estimated";
    out.push_back({label, &run.estimate, colors::estimate});
  }
  return out;
}

std::vector<KeyWindow> key_windows(const RunData& run, double skip) {
  std::vector<KeyWindow> out;
  const std::vector<double>& te = run.estimate.at("t");
  if (te.size() < 3) return out;
  const double half = std::clamp(0.1 * (te.back() - te.front()), 5.0, 40.0);
  auto add = [&](std::string name, std::string why, double t) {
    if (!std::isfinite(t)) return;
    const double from = std::max(te.front(), t - half), to = std::min(te.back(), t + half);
    out.push_back({std::move(name), std::move(why), t, from, to});
  };
  const Table& mot = run.motion ? *run.motion : run.estimate;
  const std::vector<double>& tm = mot.at("t");
  // Deceleration: the steepest fall of the slow surge speed, by central differences.
  const std::vector<double> u = lowpassed(tm, mot.at("u"), kSlowHz);
  const auto [t_dec, dec] = arg_max(tm, skip, [&](size_t i) {
    if (i == 0 || i + 1 >= tm.size()) return -std::numeric_limits<double>::infinity();
    return -(u[i + 1] - u[i - 1]) / (tm[i + 1] - tm[i - 1]);
  });
  // Turn: the largest slow yaw rate.
  const std::vector<double> r = lowpassed(tm, mot.at("r"), kSlowHz);
  const auto [t_turn, turn] = arg_max(tm, skip, [&](size_t i) { return std::abs(r[i]); });
  const bool has_turn = turn * kRadToDeg > 0.2;
  // A turn slows the ship: a deceleration inside the turn's window is the turn's.
  if (dec > 0.01 && !(has_turn && std::abs(t_dec - t_turn) < half))
    add("deceleration", fmt::format("deceleration ({:.3f} m/s², t = {:.0f} s)", -dec, t_dec),
        t_dec);
  if (run.loads) {
    const std::vector<double>& tl = run.loads->at("t");
    const double fc = score_cutoffs(run).back();
    const std::vector<double>* fx = run.loads->find("ice_X");
    const std::vector<double>* fy = run.loads->find("ice_Y");
    const std::vector<double> x = fx ? lowpassed(tl, *fx, fc) : std::vector<double>(tl.size());
    const std::vector<double> y = fy ? lowpassed(tl, *fy, fc) : std::vector<double>(tl.size());
    const auto [t, f] =
        arg_max(tl, std::max(skip, te.front()), [&](size_t i) { return std::hypot(x[i], y[i]); });
    if (f > 1e3)  // N: open water has none
      add("largest_load",
          fmt::format("largest ice load ({:.0f} kN at {:g} Hz, t = {:.0f} s)", f * 1e-3, fc, t), t);
  }
  if (has_turn)
    add("turn", fmt::format("turn ({:.2f} °/s, t = {:.0f} s)", turn * kRadToDeg, t_turn), t_turn);
  return out;
}

std::vector<ReportPlot> ice_plots(const RunData& run, int width, double skip) {
  std::vector<ReportPlot> plots;
  if (!run.loads) return plots;
  const std::vector<ShownEstimate> shown = shown_estimates(run);
  const std::vector<std::string> dofs = shown_dofs(run, shown);
  if (dofs.empty()) return plots;
  const std::vector<double> cutoffs = score_cutoffs(run);
  plots.push_back(overview(run, shown, dofs, cutoffs, width, skip));
  if (auto z = zoom(run, shown, dofs, cutoffs.back(), width, skip)) plots.push_back(std::move(*z));
  plots.push_back(errors(run, shown, dofs, cutoffs.back(), width, skip));
  return plots;
}

}  // namespace iceload::render
