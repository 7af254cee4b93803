// iceload report: read the run (run_data), build the figures, render the key-moment scenes,
// write index.html — all into RUN/report.tmp/, renamed to RUN/report/ at the end.
#include "iceload/render/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>

#include "figure_helpers.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/quality.hpp"
#include "iceload/render/html.hpp"
#include "iceload/render/ice_plots.hpp"
#include "iceload/render/plot.hpp"
#include "iceload/render/run_data.hpp"
#include "iceload/render/scene_renderer.hpp"
#include "iceload/rundir/atomic.hpp"
#include "iceload/rundir/layout.hpp"

namespace iceload::render {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- small data helpers ----------------------------------------------------------------------

std::vector<double> unwrapped_deg(const std::vector<double>& rad) {
  std::vector<double> out(rad.size());
  double offset = 0.0;
  for (size_t i = 0; i < rad.size(); ++i) {
    if (i > 0) {
      const double d = rad[i] - rad[i - 1];
      if (d > kPi) offset -= 2 * kPi;
      if (d < -kPi) offset += 2 * kPi;
    }
    out[i] = (rad[i] + offset) * kRadToDeg;
  }
  return out;
}

// A metric; NaN (absent from metrics.json) as "–".
std::string num(double v, const char* f = "{:.4g}") {
  return std::isnan(v) ? std::string("–") : fmt::format(fmt::runtime(f), v);
}

bool known(double v) {
  return !std::isnan(v);
}
bool known(const std::array<double, 3>& v) {
  return known(v[0]) && known(v[1]) && known(v[2]);
}

// ---- figures -----------------------------------------------------------------------------------

using detail::hline;
using detail::is_moment;
using detail::line;
using detail::load_scale;
using detail::load_unit;
using detail::panel;
using detail::scaled;
using Plot = ReportPlot;

// Adds truth (black), estimate (blue) and optionally measurement (grey, underneath) of a motion
// quantity, multiplied by k.
void add_motion(Panel& p, const RunData& run, const std::string& name, double k,
                const std::string& meas = "", bool unwrap = false) {
  const Table& e = run.estimate;
  auto conv = [&](const std::vector<double>& v) {
    return unwrap ? unwrapped_deg(v) : scaled(v, k);
  };
  if (!meas.empty() && e.find(meas))
    p.series.push_back(line("measured", e.at("t"), conv(e.at(meas)), colors::measured, 1.0));
  if (e.find(name))
    p.series.push_back(line("estimated", e.at("t"), conv(e.at(name)), colors::estimate));
  if (run.motion && run.motion->find(name)) {
    p.series.push_back(
        line("true", run.motion->at("t"), conv(run.motion->at(name)), colors::truth, 1.0, true));
  }
}

std::vector<Plot> motion_plots(const RunData& run, int width) {
  std::vector<Plot> plots;
  {
    Plot pl{"euler.png",
            "Euler angles: measured (accelerometer tilt, before the attitude UKF), estimated, true",
            {}};
    Figure& f = pl.figure;
    f.title = "Euler angles";
    f.width = width;
    f.height = 800;
    Panel roll = panel("roll φ", "roll (deg)"), pitch = panel("pitch θ", "pitch (deg)"),
          yaw = panel("yaw ψ", "yaw (deg)");
    add_motion(roll, run, "roll", kRadToDeg, "roll_meas");
    add_motion(pitch, run, "pitch", kRadToDeg, "pitch_meas");
    add_motion(yaw, run, "yaw", kRadToDeg, "", true);
    f.panels = {roll, pitch, yaw};
    plots.push_back(std::move(pl));
  }
  {
    Plot pl{"rates.png", "Angular rates (body) and angular accelerations: estimated and true", {}};
    Figure& f = pl.figure;
    f.title = "Angular rates and accelerations";
    f.width = width;
    f.height = 900;
    f.columns = 2;
    const char* rates[] = {"p", "q", "r"};
    const char* accs[] = {"alphax", "alphay", "alphaz"};
    for (int i = 0; i < 3; ++i) {
      Panel a = panel(fmt::format("rate {}", rates[i]), fmt::format("{} (deg/s)", rates[i]));
      add_motion(a, run, rates[i], kRadToDeg);
      Panel b = panel(fmt::format("angular acceleration {}", accs[i]),
                      fmt::format("{} (deg/s²)", accs[i]));
      add_motion(b, run, accs[i], kRadToDeg);
      f.panels.push_back(a);
      f.panels.push_back(b);
    }
    plots.push_back(std::move(pl));
  }
  {
    Plot pl{"velocity.png", "Body velocities: estimated (linear-motion UKF) and true", {}};
    Figure& f = pl.figure;
    f.title = "Velocities";
    f.width = width;
    f.height = 800;
    for (const char* v : {"u", "v", "w"}) {
      Panel p = panel(fmt::format("{}", v), fmt::format("{} (m/s)", v));
      add_motion(p, run, v, 1.0);
      f.panels.push_back(p);
    }
    plots.push_back(std::move(pl));
  }
  {
    Plot pl{"accel.png",
            "Acceleration of CO (body): the virtual accelerometer before gravity compensation, "
            "after it, "
            "the filtered estimate and the truth",
            {}};
    Figure& f = pl.figure;
    f.title = "Acceleration before and after gravity compensation";
    f.width = width;
    f.height = 800;
    const Table& e = run.estimate;
    for (const char* a : {"ax", "ay", "az"}) {
      Panel p = panel(a, fmt::format("{} (m/s²)", a));
      const std::string before = fmt::format("{}_uncomp", a), after = fmt::format("{}_meas", a);
      if (e.find(before))
        p.series.push_back(
            line("before compensation", e.at("t"), e.at(before), colors::measured, 1.0));
      if (e.find(after))
        p.series.push_back(line("after compensation", e.at("t"), e.at(after), colors::orange, 1.0));
      if (e.find(a)) p.series.push_back(line("estimated", e.at("t"), e.at(a), colors::estimate));
      if (run.motion && run.motion->find(a))
        p.series.push_back(
            line("true", run.motion->at("t"), run.motion->at(a), colors::truth, 1.0, true));
      f.panels.push_back(p);
    }
    plots.push_back(std::move(pl));
  }
  return plots;
}

// Estimate minus truth for the ice load of `dof`, at the estimate's times; NaN before `skip`.
std::vector<double> ice_error(const RunData& run, const std::string& dof, double skip) {
  const Table& e = run.estimate;
  const std::vector<double> truth =
      interpolate(run.loads->at("t"), run.loads->at("ice_" + dof), e.at("t"));
  const std::vector<double>& est = e.at("ice_" + dof);
  const std::vector<double>& t = e.at("t");
  std::vector<double> err(t.size());
  for (size_t i = 0; i < t.size(); ++i)
    err[i] = t[i] < skip ? kNaN : est[i] - truth[i];
  return err;
}

std::vector<Plot> load_plots(const RunData& run, int width, double skip) {
  std::vector<Plot> plots;
  const Table& e = run.estimate;
  const std::vector<double>& t = e.at("t");
  {
    Plot pl{"loads.png",
            "Estimated load components per DoF (as the paper's Fig. 20): inertia, propulsion, "
            "hydrodynamic, wind, and the ice load as the residual",
            {}};
    Figure& f = pl.figure;
    f.title = "Load components";
    f.width = width;
    f.height = 300 * int(run.dofs.size()) + 40;
    for (const std::string& d : run.dofs) {
      const double k = load_scale(d);
      Panel p =
          panel(fmt::format("{} load components", d), fmt::format("{} ({})", d, load_unit(d)));
      const std::pair<const char*, Rgb> comps[] = {{"inertia", colors::purple},
                                                   {"prop", colors::green},
                                                   {"hydro", colors::brown},
                                                   {"wind", colors::orange},
                                                   {"ice", colors::estimate}};
      for (const auto& [c, col] : comps) {
        const std::string name = fmt::format("{}_{}", c, d);
        if (e.find(name)) p.series.push_back(line(name, t, scaled(e.at(name), k), col, 1.0));
      }
      f.panels.push_back(p);
    }
    plots.push_back(std::move(pl));
  }
  if (!run.loads) return plots;
  // Ice load against the truth, low-passed, zoomed and its error (ice_plots.cpp).
  for (Plot& p : ice_plots(run, width, skip))
    plots.push_back(std::move(p));
  {
    Plot pl{
        "error_hist.png",
        fmt::format("Histograms of the ice-load error (estimate − truth) after t = {:g} s", skip),
        {}};
    Figure& f = pl.figure;
    f.title = "Ice-load error histograms";
    f.width = width;
    f.height = 420;
    f.columns = int(run.dofs.size());
    for (const std::string& d : run.dofs) {
      Panel p;
      p.title = fmt::format("error {}", d);
      p.xlabel = fmt::format("estimate − truth ({})", load_unit(d));
      p.ylabel = "samples";
      p.series.push_back(
          histogram(scaled(ice_error(run, d, skip), load_scale(d)), 40, "", colors::error));
      f.panels.push_back(p);
    }
    plots.push_back(std::move(pl));
  }
  return plots;
}

// The eq. (46) comparison (the paper's Fig. 23): the surge ice resistance −ice_X with its mean,
// the Palmer–Croasdale load for the mean, least and greatest thickness, and the true mean.
std::optional<Plot> eq46_plot(const RunData& run, int width, double skip) {
  const Table& e = run.estimate;
  if (!e.find("ice_X")) return std::nullopt;
  Plot pl{
      "eq46.png",
      "Surge ice resistance −F_X: estimated history and mean, against the Palmer–Croasdale "
      "managed-ice "
      "load of eq. (46) for the least, mean and greatest ice thickness (as the paper's Fig. 23)",
      {}};
  Figure& f = pl.figure;
  f.title = "Ice resistance against eq. (46)";
  f.width = width;
  f.height = 480;
  Panel p = panel("surge ice resistance", "−F_X (kN)");
  const std::vector<double>& t = e.at("t");
  const std::vector<double> res = scaled(e.at("ice_X"), -1e-3);
  p.series.push_back(line("estimated −F_X", t, res, colors::estimate, 1.0));
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= skip && std::isfinite(res[i])) sum += res[i], ++n;
  }
  const rundir::PalmerCroasdaleMetrics* m = run.metrics ? &run.metrics->palmer_croasdale : nullptr;
  const double mean_est =
      m && known(m->mean_est_surge) ? std::abs(m->mean_est_surge) * 1e-3 : (n ? sum / n : kNaN);
  p.series.push_back(
      hline(fmt::format("mean estimate {:.0f} kN", mean_est), mean_est, colors::estimate));
  if (m && known(m->load)) {
    const auto& L = m->load;
    const std::string th =
        known(m->thickness) ? fmt::format(" (h = {:.2f} m)", m->thickness[1]) : "";
    p.series.push_back(
        hline(fmt::format("eq. (46){} {:.0f} kN", th, L[1] * 1e-3), L[1] * 1e-3, colors::error));
    const std::string lo = known(m->thickness) ? fmt::format("eq. (46), h = {:.2f} / {:.2f} m",
                                                             m->thickness[0], m->thickness[2])
                                               : "eq. (46), thickness range";
    p.series.push_back(hline(lo, L[0] * 1e-3, colors::error, true, 1.2));
    p.series.push_back(hline("", L[2] * 1e-3, colors::error, true, 1.2));
  }
  if (m && known(m->mean_true_surge)) {
    const double v = std::abs(m->mean_true_surge) * 1e-3;
    p.series.push_back(hline(fmt::format("true mean {:.0f} kN", v), v, colors::truth, true));
  } else if (run.loads && run.loads->find("ice_X")) {
    const std::vector<double>& tt = run.loads->at("t");
    const std::vector<double>& x = run.loads->at("ice_X");
    double s2 = 0;
    int n2 = 0;
    for (size_t i = 0; i < tt.size(); ++i) {
      if (tt[i] >= skip) s2 -= x[i] * 1e-3, ++n2;
    }
    if (n2)
      p.series.push_back(
          hline(fmt::format("true mean {:.0f} kN", s2 / n2), s2 / n2, colors::truth, true));
  }
  f.panels = {p};
  return pl;
}

// ---- scenes ------------------------------------------------------------------------------------

struct KeyMoment {
  std::string name, why;
  double t;
};

// Time of the largest horizontal ice force (truth when there is one) and of the sharpest turn
// (largest |r|), after `skip`.
std::vector<KeyMoment> key_moments(const RunData& run, double skip) {
  std::vector<KeyMoment> out;
  const Table& loads = run.loads ? *run.loads : run.estimate;
  const std::vector<double>& t = loads.at("t");
  const std::vector<double>* fx = loads.find("ice_X");
  const std::vector<double>* fy = loads.find("ice_Y");
  double best = -1, tb = kNaN;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < skip) continue;
    const double m = std::hypot(fx ? (*fx)[i] : 0.0, fy ? (*fy)[i] : 0.0);
    if (m > best) best = m, tb = t[i];
  }
  if (std::isfinite(tb))
    out.push_back({"max_ice", fmt::format("largest ice load ({:.0f} kN)", best * 1e-3), tb});
  const Table& mot = run.motion ? *run.motion : run.estimate;
  const std::vector<double>& tm = mot.at("t");
  const std::vector<double>& r = mot.at("r");
  best = -1, tb = kNaN;
  for (size_t i = 0; i < tm.size(); ++i) {
    if (tm[i] >= skip && std::abs(r[i]) > best) best = std::abs(r[i]), tb = tm[i];
  }
  if (std::isfinite(tb))
    out.push_back(
        {"manoeuvre", fmt::format("manoeuvre (yaw rate {:.2f} deg/s)", best * kRadToDeg), tb});
  return out;
}

struct SceneImage {
  std::string file, caption;
};

double value_at(const Table& tab, const std::string& name, double t) {
  const std::vector<double>* c = tab.find(name);
  const std::vector<double>& times = tab.at("t");
  // no arrow outside the table's time range (before the first estimate, say)
  if (!c || times.empty() || t < times.front() || t > times.back()) return 0.0;
  const double v = interpolate(times, *c, {t})[0];
  return std::isfinite(v) ? v : 0.0;
}

// Peak horizontal ice force over the run: the arrows' full scale.
double peak_force(const Table& tab) {
  double peak = 0;
  const std::vector<double>* fx = tab.find("ice_X");
  const std::vector<double>* fy = tab.find("ice_Y");
  for (size_t i = 0; i < tab.rows(); ++i) {
    peak = std::max(peak, std::hypot(fx ? (*fx)[i] : 0.0, fy ? (*fy)[i] : 0.0));
  }
  return peak;
}

std::vector<Arrow> load_arrows(const RunData& run, const SceneRecording& scene,
                               const SceneFrame& frame, double L, double deck_z, double peak) {
  std::vector<Arrow> arrows;
  if (peak <= 0) return arrows;
  const Mat3 R = rot_z(frame.euler.z());
  const Vec3 from = Vec3(frame.p_n.x(), frame.p_n.y(), deck_z);
  auto add = [&](const Table& tab, Rgb color, double width) {
    const Vec3 f_b(value_at(tab, "ice_X", frame.t), value_at(tab, "ice_Y", frame.t), 0.0);
    arrows.push_back({from, from + R * f_b * (0.6 * L / peak), color, width});
  };
  if (run.loads) add(*run.loads, {0.85, 0.1, 0.1}, 10.0);
  add(run.estimate, {0.15, 0.45, 1.0}, 5.0);
  // Recorded contact forces: short amber arrows at the contact points, on the same scale.
  for (const ContactForce& c : frame.contacts) {
    Vec3 fh = c.force_n;
    fh.z() = 0;
    arrows.push_back({Vec3(c.point_n.x(), c.point_n.y(), deck_z),
                      Vec3(c.point_n.x(), c.point_n.y(), deck_z) + fh * (0.6 * L / peak),
                      {1.0, 0.7, 0.1},
                      4.0});
  }
  (void)scene;
  return arrows;
}

struct SceneContext {
  double L = 100.0, deck_z = -5.0, thickness_min = 0.3, thickness_max = 1.5;
};

SceneContext scene_context(const SceneRecording& scene) {
  SceneContext c;
  if (!scene.hull.vertices.empty()) {
    double x0 = 1e300, x1 = -1e300, z0 = 1e300;
    for (const Vec3& v : scene.hull.vertices)
      x0 = std::min(x0, v.x()), x1 = std::max(x1, v.x()), z0 = std::min(z0, v.z());
    c.L = x1 - x0;
    c.deck_z = z0 - 1.5;
  }
  if (!scene.floes.empty()) {
    c.thickness_min = 1e300, c.thickness_max = -1e300;
    for (const FloeShape& f : scene.floes)
      c.thickness_min = std::min(c.thickness_min, f.thickness),
      c.thickness_max = std::max(c.thickness_max, f.thickness);
    if (c.thickness_max - c.thickness_min < 0.1) c.thickness_min -= 0.05, c.thickness_max += 0.05;
  }
  return c;
}

std::vector<SceneImage> key_scenes(const RunData& run, const fs::path& out_dir,
                                   const ReportOptions& o, double skip) {
  std::vector<SceneImage> images;
  const std::vector<KeyMoment> moments = key_moments(run, skip);
  std::vector<double> wanted;
  for (const KeyMoment& k : moments)
    wanted.push_back(k.t);
  const SceneRecording scene = read_scene(run.dir / "scene", wanted);
  if (scene.frames.empty()) return images;
  const SceneContext ctx = scene_context(scene);
  const double peak = std::max(run.loads ? peak_force(*run.loads) : 0.0, peak_force(run.estimate));
  SceneRenderer renderer(o.scene_width, o.scene_height, 2);
  fs::create_directories(out_dir / "scene");
  for (const KeyMoment& k : moments) {
    const auto it = std::min_element(scene.frames.begin(), scene.frames.end(),
                                     [&](const SceneFrame& a, const SceneFrame& b) {
                                       return std::abs(a.t - k.t) < std::abs(b.t - k.t);
                                     });
    const SceneFrame& frame = *it;
    const std::vector<Arrow> arrows = load_arrows(run, scene, frame, ctx.L, ctx.deck_z, peak);
    SceneStyle by_thickness;
    by_thickness.thickness_min = ctx.thickness_min;
    by_thickness.thickness_max = ctx.thickness_max;
    SceneStyle by_contact = by_thickness;
    by_contact.shading = FloeShading::contact;
    const struct {
      const char* view;
      const char* label;
      Camera cam;
      const SceneStyle* style;
    } views[] = {
        {"plan", "plan view, heading up, floes by thickness", plan_camera(frame, 1.1 * ctx.L),
         &by_thickness},
        {"side", "side view from starboard, floes in contact amber", side_camera(frame, ctx.L),
         &by_contact},
        {"bow", "bow close-up, floes in contact amber", bow_camera(frame, ctx.L), &by_contact},
    };
    for (const auto& v : views) {
      const std::string file = fmt::format("scene/{}_{}.png", k.name, v.view);
      const std::string caption = fmt::format("t = {:.1f} s, {}: {}", frame.t, k.why, v.label);
      write_png(renderer.render(scene, frame, v.cam, arrows, *v.style), out_dir / file,
                fmt::format("t = {:.1f} s  {}", frame.t, v.view));
      images.push_back({file, caption});
    }
  }
  return images;
}

std::optional<fs::path> find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::string p(path);
  size_t start = 0;
  while (start <= p.size()) {
    const size_t end = std::min(p.find(':', start), p.size());
    const fs::path cand = fs::path(p.substr(start, end - start)) / name;
    std::error_code ec;
    if (end > start && fs::exists(cand, ec) && !fs::is_directory(cand, ec)) return cand;
    start = end + 1;
  }
  return std::nullopt;
}

// Every recorded frame in plan view; a video when ffmpeg is on PATH.
std::pair<int, bool> animation(const RunData& run, const fs::path& out_dir,
                               const ReportOptions& o) {
  const SceneRecording scene = read_scene(run.dir / "scene");
  if (scene.frames.empty()) return {0, false};
  const SceneContext ctx = scene_context(scene);
  const double peak = std::max(run.loads ? peak_force(*run.loads) : 0.0, peak_force(run.estimate));
  SceneRenderer renderer(o.frame_width, o.frame_height, 2);
  fs::create_directories(out_dir / "frames");
  SceneStyle style;
  style.shading = FloeShading::contact;
  int n = 0;
  for (const SceneFrame& frame : scene.frames) {
    const std::vector<Arrow> arrows = load_arrows(run, scene, frame, ctx.L, ctx.deck_z, peak);
    write_png(renderer.render(scene, frame, plan_camera(frame, 1.1 * ctx.L), arrows, style),
              out_dir / fmt::format("frames/frame_{:05d}.png", n),
              fmt::format("t = {:.1f} s", frame.t));
    ++n;
  }
  bool video = false;
  if (const auto ffmpeg = find_program("ffmpeg")) {
    const double fps = scene.frames.size() > 1
                           ? std::clamp(1.0 / (scene.frames[1].t - scene.frames[0].t), 1.0, 30.0)
                           : 1.0;
    const std::string cmd = fmt::format(
        "'{}' -y -loglevel error -framerate {:g} -i '{}' -pix_fmt yuv420p -vf "
        "'scale=trunc(iw/2)*2:trunc(ih/2)*2' '{}' < /dev/null",
        ffmpeg->string(), fps, (out_dir / "frames" / "frame_%05d.png").string(),
        (out_dir / "animation.mp4").string());
    video = std::system(cmd.c_str()) == 0 && fs::exists(out_dir / "animation.mp4");
  }
  return {n, video};
}

// ---- HTML --------------------------------------------------------------------------------------

std::string metrics_html(const RunData& run) {
  if (!run.metrics)
    return "<p>No metrics.json in the run directory (run the scorer to add one).</p>\n";
  const Metrics& m = *run.metrics;
  std::string h;
  std::vector<double> bands;  // cutoffs, Hz, ascending
  for (const DofMetrics& d : m.dofs) {
    for (const BandMetrics& b : d.bands) {
      if (std::find(bands.begin(), bands.end(), b.cutoff_hz) == bands.end())
        bands.push_back(b.cutoff_hz);
    }
  }
  std::sort(bands.begin(), bands.end());
  h += "<table><tr><th rowspan=2>DoF</th><th rowspan=2>mean true</th><th rowspan=2>mean "
       "estimate</th>"
       "<th rowspan=2>mean rel. error</th>";
  for (double b : bands)
    h += fmt::format("<th colspan=3>low-pass {:g} Hz</th>", b);
  h += "</tr><tr>";
  for (size_t i = 0; i < bands.size(); ++i)
    h += "<th>RMSE</th><th>NRMSE</th><th>corr</th>";
  h += "</tr>\n";
  for (const DofMetrics& d : m.dofs) {
    const std::string unit = is_moment(d.dof) ? "N·m" : "N";
    h +=
        fmt::format("<tr><td>{}</td><td>{} {}</td><td>{} {}</td><td>{}</td>", d.dof,
                    num(d.mean_true), unit, num(d.mean_est), unit, num(d.mean_rel_error, "{:.3f}"));
    for (double b : bands) {
      auto it = std::find_if(d.bands.begin(), d.bands.end(),
                             [&](const BandMetrics& x) { return x.cutoff_hz == b; });
      if (it == d.bands.end()) {
        h += "<td>–</td><td>–</td><td>–</td>";
      } else {
        h += fmt::format("<td>{}</td><td>{}</td><td>{}</td>", num(it->rmse),
                         num(it->nrmse, "{:.3f}"), num(it->corr, "{:.3f}"));
      }
    }
    h += "</tr>\n";
  }
  h += "</table>\n";
  std::vector<std::pair<const char*, double>> motion = rundir::motion_fields(m.motion);
  std::erase_if(motion, [](const auto& kv) { return !known(kv.second); });
  std::sort(motion.begin(), motion.end(),  // by name, as the report has always listed them
            [](const auto& x, const auto& y) { return std::string_view(x.first) < y.first; });
  if (!motion.empty()) {
    h += "<h3>Motion</h3><table><tr><th>quantity</th><th>value</th></tr>\n";
    for (const auto& [k, v] : motion)
      h += fmt::format("<tr><td>{}</td><td>{:.4g}</td></tr>\n", html_escape(k), v);
    h += "</table>\n";
  }
  const rundir::PalmerCroasdaleMetrics& pc = m.palmer_croasdale;
  if (known(pc.load) || known(pc.mean_est_surge)) {
    h += "<h3>Palmer–Croasdale, eq. "
         "(46)</h3><table><tr><th></th><th>least</th><th>mean</th><th>greatest</th></tr>\n";
    if (known(pc.thickness))
      h += fmt::format(
          "<tr><td>thickness (m)</td><td>{:.3g}</td><td>{:.3g}</td><td>{:.3g}</td></tr>\n",
          pc.thickness[0], pc.thickness[1], pc.thickness[2]);
    if (known(pc.load))
      h += fmt::format("<tr><td>load (kN)</td><td>{:.1f}</td><td>{:.1f}</td><td>{:.1f}</td></tr>\n",
                       pc.load[0] * 1e-3, pc.load[1] * 1e-3, pc.load[2] * 1e-3);
    h += "</table>\n";
    h += fmt::format("<p>mean estimated surge ice load {} kN, mean true {} kN</p>\n",
                     num(pc.mean_est_surge * 1e-3, "{:.1f}"),
                     num(pc.mean_true_surge * 1e-3, "{:.1f}"));
  }
  return h;
}

// The estimates of RUN/compare/ side by side: per DoF the mean relative error and, per band,
// NRMSE / correlation (the table `iceload run --compare` prints).
std::string comparison_html(const RunData& run) {
  if (run.compared.empty()) return {};
  std::vector<double> bands;  // cutoffs, Hz, ascending
  for (const ComparedRun& c : run.compared) {
    if (!c.metrics) continue;
    for (const DofMetrics& d : c.metrics->dofs)
      for (const BandMetrics& b : d.bands)
        if (std::find(bands.begin(), bands.end(), b.cutoff_hz) == bands.end())
          bands.push_back(b.cutoff_hz);
  }
  std::sort(bands.begin(), bands.end());
  std::string h =
      "<h3>Comparison: the same log, three estimates (compare/)</h3>\n<table><tr>"
      "<th>DoF</th><th></th>";
  for (const ComparedRun& c : run.compared) {
    const std::string label =
        c.metrics && !c.metrics->pipeline.empty() ? c.metrics->pipeline : c.name;
    h += fmt::format("<th>{}</th>", html_escape(label));
  }
  h += "</tr>\n";
  auto dof_of = [](const ComparedRun& c, const char* d) -> const DofMetrics* {
    if (!c.metrics) return nullptr;
    for (const DofMetrics& m : c.metrics->dofs)
      if (m.dof == d) return &m;
    return nullptr;
  };
  for (const char* d : rundir::kDofNames) {
    if (std::none_of(run.compared.begin(), run.compared.end(),
                     [&](const ComparedRun& c) { return dof_of(c, d) != nullptr; }))
      continue;
    h += fmt::format("<tr><td rowspan={}>{}</td><td>mean rel. error</td>", bands.size() + 1, d);
    for (const ComparedRun& c : run.compared) {
      const DofMetrics* m = dof_of(c, d);
      h += fmt::format("<td>{}</td>", m ? num(m->mean_rel_error, "{:+.3f}") : "–");
    }
    h += "</tr>\n";
    for (double b : bands) {
      h += fmt::format("<tr><td>{:g} Hz: NRMSE / corr</td>", b);
      for (const ComparedRun& c : run.compared) {
        const DofMetrics* m = dof_of(c, d);
        const auto it = m ? std::find_if(m->bands.begin(), m->bands.end(),
                                         [&](const BandMetrics& x) { return x.cutoff_hz == b; })
                          : std::vector<BandMetrics>::const_iterator{};
        h += m && it != m->bands.end() ? fmt::format("<td>{} / {}</td>", num(it->nrmse, "{:.3f}"),
                                                     num(it->corr, "{:.3f}"))
                                       : std::string("<td>–</td>");
      }
      h += "</tr>\n";
    }
  }
  return h + "</table>\n";
}

// ---- degraded intervals -------------------------------------------------------------------------

// The rows of estimate.csv whose `quality` is not 0, per fault class (QualityLog: rows within 1 s
// join one range, as in the end-of-run summary), and their union as time spans for the plots:
// rows closer than two row intervals join one span; a span reaches one row interval past its
// last row (that row stands for the interval it ends).
struct DegradedIntervals {
  bool has_column = false;
  QualityLog log;
  std::vector<double> spans;  // [t0, t1, t0, t1, …] for SeriesStyle::spans
};

DegradedIntervals degraded_intervals(const Table& e) {
  DegradedIntervals d;
  const std::vector<double>* quality = e.find("quality");
  if (!quality || e.rows() == 0) return d;
  d.has_column = true;
  const std::vector<double>& t = e.at("t");
  std::vector<double> dts;
  for (size_t i = 1; i < t.size(); ++i)
    dts.push_back(t[i] - t[i - 1]);
  double dt = 0.0;
  if (!dts.empty()) {
    std::nth_element(dts.begin(), dts.begin() + long(dts.size() / 2), dts.end());
    dt = dts[dts.size() / 2];
  }
  // the table's ranges as the end-of-run summary joins them (rows within 1 s), or closer rows
  d.log = QualityLog(std::max(1.0, 2.0 * dt));
  for (size_t i = 0; i < t.size(); ++i) {
    const double q = (*quality)[i];
    const auto bits = std::isfinite(q) && q > 0 ? static_cast<std::uint32_t>(q) : 0u;
    d.log.add(t[i], bits);
    if (bits == 0) continue;
    if (!d.spans.empty() && t[i] - d.spans.back() <= dt * 1.0001) {
      d.spans.back() = t[i] + dt;
    } else {
      d.spans.push_back(t[i]);
      d.spans.push_back(t[i] + dt);
    }
  }
  return d;
}

// Shades the degraded spans behind every time-series panel; the first panel of each figure
// names them in its legend.
void mark_degraded(std::vector<Plot>& plots, const DegradedIntervals& d) {
  if (d.spans.empty()) return;
  for (Plot& pl : plots) {
    bool labelled = false;
    for (Panel& p : pl.figure.panels) {
      if (p.xlabel != "t (s)") continue;
      Series s;
      s.label = labelled ? "" : "degraded (quality ≠ 0)";
      s.x = d.spans;
      s.color = colors::orange;
      s.style = SeriesStyle::spans;
      p.series.insert(p.series.begin(), std::move(s));
      labelled = true;
    }
  }
}

std::string quality_html(const DegradedIntervals& d) {
  if (!d.has_column)
    return "<p>estimate.csv has no <code>quality</code> column: the rows' health is unknown.</p>\n";
  const long rows = d.log.rows(), bad = d.log.degraded_rows();
  if (bad == 0) return fmt::format("<p>All {} rows are healthy (quality 0).</p>\n", rows);
  std::string h = fmt::format(
      "<p>{} of {} rows ({:.3g} %) are degraded, shaded orange in the plots. Per fault class "
      "(the bits of the <code>quality</code> column):</p>\n<table><tr><th>fault class</th>"
      "<th>bit</th><th>rows</th><th>% of rows</th><th>intervals</th><th>time ranges (s)</th></tr>",
      bad, rows, 100.0 * double(bad) / double(rows));
  constexpr size_t kMaxRanges = 12;
  for (int bit = 0; bit < 32; ++bit) {
    const QualityLog::Entry& e = d.log.entry(bit);
    if (e.rows == 0) continue;
    std::string ranges;
    for (size_t i = 0; i < std::min(e.ranges.size(), kMaxRanges); ++i) {
      ranges +=
          fmt::format("{}{:.2f}–{:.2f}", i ? ", " : "", e.ranges[i].t_first, e.ranges[i].t_last);
    }
    if (e.ranges.size() > kMaxRanges)
      ranges += fmt::format(" and {} more", e.ranges.size() - kMaxRanges);
    h += fmt::format(
        "<tr><td style=\"text-align:left\">{}</td><td>{}</td><td>{}</td><td>{:.3g}</td>"
        "<td>{}</td><td style=\"text-align:left\">{}</td></tr>",
        html_escape(quality_name(bit)), bit, e.rows, 100.0 * double(e.rows) / double(rows),
        e.ranges.size(), ranges);
  }
  return h + "</table>\n";
}

void write_html(const fs::path& file, const RunData& run, const std::vector<Plot>& plots,
                const std::vector<SceneImage>& scenes, int frames, bool video, double skip,
                const DegradedIntervals& degraded) {
  const std::string scenario = run.metrics && !run.metrics->scenario.empty()
                                   ? run.metrics->scenario
                                   : fs::absolute(run.dir).filename().string();
  const Table& e = run.estimate;
  const double t0 = e.rows() ? e.at("t").front() : 0.0, t1 = e.rows() ? e.at("t").back() : 0.0;
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  h += fmt::format("<title>iceload report: {}</title>\n", html_escape(scenario));
  h += "<style>body{font-family:sans-serif;max-width:1450px;margin:1em auto;color:#222}"
       "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:3px "
       "8px;text-align:right}"
       "th{background:#eee}figure{margin:1em 0}img{max-width:100%;border:1px solid #ddd}"
       ".scenes{display:grid;grid-template-columns:repeat(3,1fr);gap:8px}.scenes img{width:100%}"
       "figcaption{font-size:0.9em;color:#555}</style>\n";
  // Marks the body with how many images loaded, for a headless check (tests/render).
  h += "<script>window.addEventListener('load',function(){var im=document.images,ok=0;"
       "for(var i=0;i<im.length;i++){if(im[i].complete&&im[i].naturalWidth>0)ok++;}"
       "document.body.setAttribute('data-images-loaded',ok+'/'+im.length);});</script>\n";
  h += "</head><body>\n";
  h += fmt::format("<h1>iceload report: {}</h1>\n", html_escape(scenario));
  h += "<table>";
  h += fmt::format("<tr><th>run directory</th><td>{}</td></tr>",
                   html_escape(fs::absolute(run.dir).string()));
  if (run.metrics && !run.metrics->pipeline.empty())
    h += fmt::format("<tr><th>pipeline</th><td>{}</td></tr>", html_escape(run.metrics->pipeline));
  h += fmt::format("<tr><th>estimate</th><td>{} rows, t = {:.2f} … {:.2f} s</td></tr>", e.rows(),
                   t0, t1);
  h += fmt::format("<tr><th>estimated DoFs</th><td>{}</td></tr>", fmt::join(run.dofs, ", "));
  h += fmt::format("<tr><th>truth</th><td>{}</td></tr>",
                   run.motion || run.loads ? "yes" : "no (real log)");
  h += fmt::format("<tr><th>scored after</th><td>{:g} s</td></tr>", skip);
  h += "</table>\n<h2>Metrics</h2>\n" + metrics_html(run) + comparison_html(run);
  h += "<h2>Data quality</h2>\n" + quality_html(degraded);
  if (!scenes.empty()) {
    h += "<h2>Scene at key moments</h2>\n<p>Arrows: horizontal ice force on the hull at CO — red "
         "true, blue "
         "estimated (full scale 0.6 L at the run's peak); amber: recorded contact forces.</p>\n";
    for (size_t i = 0; i < scenes.size(); i += 3) {
      h += "<div class=\"scenes\">";
      for (size_t j = i; j < std::min(scenes.size(), i + 3); ++j) {
        h += fmt::format("<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
                         scenes[j].file, html_escape(scenes[j].caption),
                         html_escape(scenes[j].caption));
      }
      h += "</div>\n";
    }
  } else {
    h += "<p>No scene recording (RUN/scene/) in this run.</p>\n";
  }
  if (frames > 0) {
    h += fmt::format("<h2>Animation</h2><p>{} frames in <a href=\"frames/\">frames/</a>", frames);
    if (video)
      h += " — <a href=\"animation.mp4\">animation.mp4</a></p><video controls "
           "src=\"animation.mp4\" width=\"960\"></video>\n";
    else
      h += " (no ffmpeg on PATH: no video)</p>\n";
  }
  h += "<h2>Plots</h2>\n";
  for (const Plot& p : plots) {
    h += fmt::format(
        "<figure><img src=\"plots/{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n", p.file,
        html_escape(p.figure.title), html_escape(p.caption));
  }
  h += "</body></html>\n";
  std::ofstream out(file);
  out << h;
  if (!out) throw InputError(fmt::format("{}: write failed", file.string()));
}

}  // namespace

ReportSummary write_report(const fs::path& run_dir, const ReportOptions& o) {
  auto log = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  // read: everything is parsed before anything is written
  const RunData run = read_run(run_dir);
  const double skip = run.metrics && known(run.metrics->skip) ? run.metrics->skip : 0.0;

  rundir::AtomicDir report_dir(run_dir / rundir::kReportDir);  // RUN/report.tmp until commit
  const fs::path& tmp = report_dir.tmp_path();
  fs::create_directories(tmp / "plots");

  // plots
  std::vector<Plot> plots = motion_plots(run, o.plot_width);
  for (Plot& p : load_plots(run, o.plot_width, skip))
    plots.push_back(std::move(p));
  if (auto p = eq46_plot(run, o.plot_width, skip)) plots.push_back(std::move(*p));
  const DegradedIntervals degraded = degraded_intervals(run.estimate);
  mark_degraded(plots, degraded);
  for (const Plot& p : plots)
    write_png(p.figure, tmp / "plots" / p.file);
  log(fmt::format("{} plots", plots.size()));

  // scenes
  std::vector<SceneImage> scenes;
  int frames = 0;
  bool video = false;
  if (run.has_scene) {
    scenes = key_scenes(run, tmp, o, skip);
    log(fmt::format("{} scene images", scenes.size()));
    if (o.animate) {
      std::tie(frames, video) = animation(run, tmp, o);
      log(fmt::format("{} animation frames{}", frames, video ? ", animation.mp4" : ""));
    }
  }

  write_html(tmp / "index.html", run, plots, scenes, frames, video, skip, degraded);
  if (degraded.log.degraded_rows() > 0) {
    log(fmt::format("{} degraded rows marked", degraded.log.degraded_rows()));
  }

  // commit: replace RUN/report with the finished one
  report_dir.commit();
  return {report_dir.path() / "index.html", int(plots.size()), int(scenes.size()), frames, video,
          degraded.log.degraded_rows()};
}

}  // namespace iceload::render
