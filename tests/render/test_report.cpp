// The report of a synthetic run: files in place, bad input leaves no report, and headless
// Chromium renders it with every image loaded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "iceload/estimator/csv.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/lowpass.hpp"
#include "iceload/render/ice_plots.hpp"
#include "iceload/render/image.hpp"
#include "iceload/render/report.hpp"
#include "iceload/render/run_data.hpp"
#include "render/scene_fixtures.hpp"

namespace iceload::render {
namespace {

namespace fs = std::filesystem;

// A 60 s run at 10 Hz: a slow turn, a sinusoidal ice load with a peak at t = 40 s, a scene
// recorded at 1 Hz with five floes.
// With `decelerate` the truth's surge speed falls from 6 to 3 m/s over 20–30 s. With `degraded`
// estimate.csv has a quality column: a sample dropped at t = 10 s, a GNSS outage over
// 20.0–29.9 s, IMU 2 excluded over 45.0–47.0 s.
fs::path make_run(const std::string& name, bool with_scene = true, bool decelerate = false,
                  bool degraded = false) {
  const fs::path run = fs::path(ICELOAD_BINARY_DIR) / name;
  fs::remove_all(run);
  fs::create_directories(run / "truth");
  const std::vector<std::string> motion{"t",  "n",  "e",      "d",      "roll",  "pitch", "yaw",
                                        "u",  "v",  "w",      "p",      "q",     "r",     "ax",
                                        "ay", "az", "alphax", "alphay", "alphaz"};
  std::vector<std::string> est = motion;
  for (const char* c : {"roll_meas", "pitch_meas", "ax_uncomp", "ay_uncomp", "az_uncomp", "ax_meas",
                        "ay_meas", "az_meas"})
    est.emplace_back(c);
  for (const char* comp : {"inertia", "prop", "hydro", "wind", "ice"})
    for (const char* d : {"X", "Y", "N"})
      est.push_back(std::string(comp) + "_" + d);
  if (degraded) est.emplace_back("quality");
  std::vector<std::string> loads{"t",     "ice_X", "ice_Y", "ice_Z",
                                 "ice_K", "ice_M", "ice_N", "contacts"};
  CsvWriter we(run / "estimate.csv", est), wm(run / "truth" / "motion.csv", motion),
      wl(run / "truth" / "loads.csv", loads);
  auto ice = [](double t) {
    return -6e5 - 2e5 * std::sin(0.3 * t) - 3e6 * std::exp(-std::pow(t - 40.0, 2));
  };
  for (int i = 0; i <= 600; ++i) {
    const double t = 0.1 * i;
    const double yaw = 0.5 + 0.002 * t * t, r = 0.004 * t;
    const double u = decelerate ? 6.0 - 0.3 * std::clamp(t - 20.0, 0.0, 10.0) : 6.0;
    const std::vector<double> m{t,
                                6 * t,
                                0,
                                0,
                                0.01 * std::sin(t),
                                0.005 * std::cos(t),
                                yaw,
                                u,
                                0,
                                0,
                                0.01 * std::cos(t),
                                0,
                                r,
                                0,
                                6 * r,
                                0,
                                0,
                                0,
                                0.004};
    wm.row(m);
    std::vector<double> e = m;
    for (double v : {m[4] + 0.002, m[5] - 0.001, 0.1, 0.2, -9.8, 0.0, 6 * r, 0.0})
      e.push_back(v);
    for (double v :
         {1e5, 0.0, 0.0, 1.4e6, 0.0, 0.0, -4e5, 0.0, 0.0, 1e4, -1e5, 0.0, ice(t) + 5e4, 1e4, 2e5})
      e.push_back(v);
    if (degraded) {
      std::uint32_t q = 0;
      if (i == 100) q |= 1u << 7;               // sample dropped
      if (i >= 200 && i < 300) q |= 1u << 2;    // GNSS outage
      if (i >= 450 && i <= 470) q |= 1u << 17;  // IMU 2 excluded
      e.push_back(double(q));
    }
    we.row(e);
    wl.row(std::vector<double>{t, ice(t), 0, 0, 0, 0, 2.1e5, 1});
  }
  we.commit();
  wm.commit();
  wl.commit();
  std::ofstream(run / "metrics.json")
      << R"({"scenario": "synthetic <test>", "pipeline": "paper", "duration": 60, "skip": 5,
            "dofs": {"X": {"mean_true": -6.1e5, "mean_est": -5.6e5, "mean_rel_error": 0.08,
                           "bands": {"0.05": {"rmse": 5e4, "nrmse": 0.1, "corr": 0.99}, "1": {"rmse": 5e4}}},
                     "N": {"mean_true": 2.1e5}},
            "motion": {"roll_deg_rmse": 0.11},
            "palmer_croasdale": {"thickness": [0.7, 0.9, 1.2], "load": [5.5e5, 7.0e5, 9.8e5],
                                 "mean_est_surge": -5.6e5, "mean_true_surge": -6.1e5}})";
  if (with_scene) {
    SceneRecorder rec(run, 1.0);
    const Mesh hull = test::box_hull(100, 20, 5, 8);
    rec.set_hull(hull.vertices, hull.triangles);
    for (int k = 0; k < 5; ++k) {
      const FloeShape f = test::square_floe(k, 10.0, 0.6 + 0.15 * k);
      rec.add_floe(k, f.polygon_f, f.thickness);
    }
    for (int i = 0; i <= 60; ++i) {
      const double t = i;
      rec.begin_frame(t, Vec3(6 * t, 0, 0), Vec3(0, 0, 0.5 + 0.002 * t * t));
      for (int k = 0; k < 5; ++k) {
        const FloePose p =
            test::floe_at(k, 6 * t + 60 + 15 * k, -30 + 15 * k, 0.6 + 0.15 * k, k == 2);
        rec.floe(k, p.c_n, p.q_nf, p.contact);
      }
      rec.contact(Vec3(6 * t + 50, 0, 0), Vec3(-2e6, 0, 0));
    }
    rec.commit();
  }
  return run;
}

TEST(Report, WritesIndexPlotsAndScenes) {
  const fs::path run = make_run("test_render_report");
  const ReportSummary s = write_report(run);
  EXPECT_TRUE(fs::exists(run / "report" / "index.html"));
  EXPECT_FALSE(fs::exists(run / "report.tmp"));
  EXPECT_EQ(s.plots, 10);  // 8 before ice_zoom.png and ice_error.png
  EXPECT_EQ(s.scenes, 6);  // two key moments × plan, side, bow
  for (const char* f : {"plots/euler.png", "plots/loads.png", "plots/ice.png", "plots/eq46.png",
                        "plots/ice_zoom.png", "plots/ice_error.png", "scene/max_ice_plan.png",
                        "scene/manoeuvre_bow.png"}) {
    EXPECT_TRUE(fs::exists(run / "report" / f)) << f;
  }
  std::stringstream html;
  html << std::ifstream(run / "report" / "index.html").rdbuf();
  EXPECT_NE(html.str().find("synthetic &lt;test&gt;"), std::string::npos);  // escaped
  EXPECT_NE(html.str().find("t = 40.0 s"), std::string::npos);              // the largest load
  EXPECT_EQ(html.str().find("src=\"/"), std::string::npos);                 // relative links only
}

// The report names each fault class of the quality column with its rows and time ranges, and
// says so when every row is healthy or the column is absent.
TEST(Report, MarksDegradedIntervals) {
  const fs::path run = make_run("test_render_report_degraded", false, false, true);
  const ReportSummary s = write_report(run);
  EXPECT_EQ(s.degraded_rows, 1 + 100 + 21);
  std::stringstream html;
  html << std::ifstream(run / "report" / "index.html").rdbuf();
  const std::string h = html.str();
  EXPECT_NE(h.find("122 of 601 rows"), std::string::npos);
  EXPECT_NE(h.find("<td style=\"text-align:left\">GNSS outage</td><td>2</td><td>100</td>"),
            std::string::npos);
  EXPECT_NE(h.find("20.00–29.90"), std::string::npos);
  EXPECT_NE(h.find("IMU 2 excluded</td><td>17</td><td>21</td>"), std::string::npos);
  EXPECT_NE(h.find("45.00–47.00"), std::string::npos);
  EXPECT_NE(h.find("sample dropped</td><td>7</td><td>1</td>"), std::string::npos);
  EXPECT_EQ(h.find("IMU 1 excluded"), std::string::npos);

  const fs::path bare = make_run("test_render_report_no_quality", false);
  EXPECT_EQ(write_report(bare).degraded_rows, 0);
  std::stringstream html2;
  html2 << std::ifstream(bare / "report" / "index.html").rdbuf();
  EXPECT_NE(html2.str().find("has no <code>quality</code> column"), std::string::npos);
}

TEST(Report, AnimateWritesEveryFrame) {
  const fs::path run = make_run("test_render_report_anim");
  ReportOptions o;
  o.animate = true;
  o.frame_width = 320;
  o.frame_height = 180;
  const ReportSummary s = write_report(run, o);
  EXPECT_EQ(s.frames, 61);
  EXPECT_TRUE(fs::exists(run / "report" / "frames" / "frame_00060.png"));
  // ffmpeg is optional: the video exists exactly when ffmpeg is on PATH.
  EXPECT_EQ(s.video, std::system("command -v ffmpeg > /dev/null 2>&1") == 0);
}

TEST(Report, WithoutSceneOrTruthStillReports) {
  const fs::path run = make_run("test_render_report_bare", false);
  fs::remove_all(run / "truth");
  fs::remove(run / "metrics.json");
  const ReportSummary s = write_report(run);
  EXPECT_EQ(s.scenes, 0);
  EXPECT_EQ(s.plots, 6);  // no truth: no ice-vs-truth or error histograms
}

void expect_input_error_and_no_report(const fs::path& run, const std::string& file,
                                      const std::string& what) {
  try {
    write_report(run);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(run / "report"));
  EXPECT_FALSE(fs::exists(run / "report.tmp"));
}

TEST(Report, BadInputNamesFileAndColumnAndLeavesNoReport) {
  const fs::path run = make_run("test_render_report_bad", false);
  // a missing column
  {
    std::ifstream in(run / "estimate.csv");
    std::string header, rest;
    std::getline(in, header);
    std::stringstream body;
    body << in.rdbuf();
    header = std::regex_replace(header, std::regex(",pitch,"), ",pitch_x,");
    std::ofstream(run / "estimate.csv") << header << "\n" << body.str();
  }
  expect_input_error_and_no_report(run, "estimate.csv", "'pitch'");
  // truth present but without a needed column
  make_run("test_render_report_bad", false);
  std::ofstream(run / "truth" / "loads.csv") << "t,ice_X,ice_Y\n0,1,2\n";
  expect_input_error_and_no_report(run, "loads.csv", "'ice_N'");
  // no estimate at all
  fs::remove(run / "estimate.csv");
  expect_input_error_and_no_report(run, "estimate.csv", "not found");
}

std::string fmt_metrics(const std::string& pipeline) {
  return R"({"scenario": "synthetic", "pipeline": ")" + pipeline +
         R"(", "skip": 5, "dofs": {"X": {"mean_rel_error": 0.08, "bands": {"0.05": {"nrmse": 0.1, "corr": 0.99}}}}})";
}

// RUN/compare/ as `iceload run --compare` leaves it: the run's estimate as paper's, and two
// more with ice_sigma_* (aided, smoothed), each offset so that they differ.
void write_compared(const fs::path& run) {
  std::ifstream in(run / "estimate.csv");
  std::string header;
  std::getline(in, header);
  std::vector<std::string> rows;
  for (std::string l; std::getline(in, l);)
    rows.push_back(l);
  const struct {
    const char* name;
    const char* pipeline;
    bool sigma;
  } compared[] = {
      {"paper", "paper", false}, {"aided", "aided", true}, {"smoothed", "aided --smooth", true}};
  for (const auto& c : compared) {
    const fs::path dir = run / "compare" / c.name;
    fs::create_directories(dir);
    std::ofstream out(dir / "estimate.csv");
    out << header << (c.sigma ? ",ice_sigma_X,ice_sigma_Y,ice_sigma_N" : "") << "\n";
    for (const std::string& r : rows)
      out << r << (c.sigma ? ",5e4,1e4,2e4" : "") << "\n";
    std::ofstream(dir / "metrics.json") << fmt_metrics(c.pipeline);
  }
}

const ReportPlot& plot_named(const std::vector<ReportPlot>& plots, const std::string& file) {
  for (const ReportPlot& p : plots)
    if (p.file == file) return p;
  throw std::runtime_error("no plot " + file);
}

TEST(IcePlots, LowPassedAsTheScoringWithTheRawTruthFaintAndTheAxesFitToTheLowPassed) {
  const RunData run = read_run(make_run("test_render_ice_lowpass", false));
  const std::vector<ReportPlot> plots = ice_plots(run, 1400, 5.0);
  ASSERT_EQ(plots.size(), 3u);
  const Figure& f = plot_named(plots, "ice.png").figure;
  EXPECT_EQ(f.columns, 2);              // metrics.json's bands: 0.05 and 1 Hz
  ASSERT_EQ(f.panels.size(), 3u * 2u);  // X, Y, N × the two cutoffs
  const Panel& x1 = f.panels[1];        // X at 1 Hz
  EXPECT_NE(x1.title.find("1 Hz"), std::string::npos) << x1.title;
  ASSERT_GE(x1.series.size(), 3u);
  // Behind: the raw truth, faint, with its 3 MN spike at t = 40 s.
  const Series& raw = x1.series[0];
  EXPECT_EQ(raw.color.r, colors::faint.r);
  EXPECT_LT(*std::min_element(raw.y.begin(), raw.y.end()), -3000.0);  // kN
  // The low-passed truth is the scoring's filter (one implementation), at the estimate's rate.
  const std::vector<double>& truth = run.loads->at("ice_X");
  const std::vector<double> lp = lowpass_zero_phase(truth, 1.0, 10.0);
  const Series& lp_truth = x1.series[1];
  ASSERT_EQ(lp_truth.y.size(), lp.size());
  for (size_t i = 0; i < lp.size(); i += 37)
    EXPECT_NEAR(lp_truth.y[i], lp[i] * 1e-3, 1e-9) << i;
  // The axis fits the low-passed curves, so the raw spike is clipped at 0.05 Hz.
  const Panel& x005 = f.panels[0];
  ASSERT_TRUE(x005.y_range);
  EXPECT_GT(x005.y_range->lo, -1500.0);
  const std::vector<double> lp005 = lowpass_zero_phase(truth, 0.05, 10.0);
  EXPECT_LT(x005.y_range->lo, *std::min_element(lp005.begin() + 50, lp005.end()) * 1e-3);
}

TEST(IcePlots, KeyWindowsAtTheDecelerationTheLargestLoadAndTheTurn) {
  const RunData plain = read_run(make_run("test_render_ice_windows", false));
  std::vector<KeyWindow> w = key_windows(plain, 5.0);
  ASSERT_EQ(w.size(), 2u);  // a constant speed: no deceleration
  EXPECT_EQ(w[0].name, "largest_load");
  EXPECT_NEAR(w[0].t, 40.0, 0.3);
  EXPECT_NEAR(w[0].from, 34.0, 1e-9);  // ± a tenth of the 60 s run
  EXPECT_NEAR(w[0].to, 46.0, 1e-9);
  EXPECT_EQ(w[1].name, "turn");  // r grows to the end
  EXPECT_GT(w[1].t, 55.0);
  EXPECT_NEAR(w[1].to, 60.0, 1e-9);  // inside the estimate
  const RunData slowing = read_run(make_run("test_render_ice_windows_dec", false, true));
  w = key_windows(slowing, 5.0);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].name, "deceleration");
  EXPECT_NEAR(w[0].t, 25.0, 1.0);  // the middle of the 20–30 s ramp
  // No ice: no largest load; a deceleration inside the turn's window is the turn's.
  RunData calm = plain;
  auto column = [](Table& tab, const std::string& name) -> std::vector<double>& {
    return tab
        .columns[size_t(std::find(tab.names.begin(), tab.names.end(), name) - tab.names.begin())];
  };
  for (const char* c : {"ice_X", "ice_Y", "ice_N"})
    std::fill(column(*calm.loads, c).begin(), column(*calm.loads, c).end(), 0.0);
  const std::vector<double>& t = calm.motion->at("t");
  std::vector<double>& u = column(*calm.motion, "u");
  for (size_t i = 0; i < t.size(); ++i)
    u[i] = 6.0 - 0.3 * std::clamp(t[i] - 50.0, 0.0, 10.0);
  w = key_windows(calm, 5.0);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].name, "turn");
}

TEST(IcePlots, CompareFolderOverlaysTheThreeEstimatesAndTheirSigma) {
  const fs::path dir = make_run("test_render_ice_compare", false);
  write_compared(dir);
  const RunData run = read_run(dir);
  ASSERT_EQ(run.compared.size(), 3u);
  const std::vector<ShownEstimate> shown = shown_estimates(run);
  ASSERT_EQ(shown.size(), 3u);
  EXPECT_EQ(shown[2].label, "aided --smooth");
  const std::vector<ReportPlot> plots = ice_plots(run, 1400, 5.0);
  const Panel& x = plot_named(plots, "ice.png").figure.panels[0];
  std::vector<std::string> labels;
  for (const Series& s : x.series)
    labels.push_back(s.label);
  EXPECT_EQ(labels,
            (std::vector<std::string>{"true, raw", "true", "paper", "aided", "aided --smooth"}));
  // The error: one column per estimate; the ±2σ band only where ice_sigma_* is.
  const Figure& e = plot_named(plots, "ice_error.png").figure;
  EXPECT_EQ(e.columns, 3);
  ASSERT_EQ(e.panels.size(), 9u);
  EXPECT_EQ(e.panels[0].series.front().style, SeriesStyle::line);  // paper: no σ
  const Series& band = e.panels[1].series.front();
  ASSERT_EQ(band.style, SeriesStyle::band);
  EXPECT_NEAR(band.y2[100], 2 * 5e4 * 1e-3, 1e-9);  // +2σ in kN
  EXPECT_NEAR(band.y[100], -2 * 5e4 * 1e-3, 1e-9);
  // The zoom: the surge speed above, then the DoFs, one column per key moment.
  const Figure& z = plot_named(plots, "ice_zoom.png").figure;
  EXPECT_EQ(z.columns, 2);
  EXPECT_EQ(z.panels.size(), 2u * 4u);
  EXPECT_EQ(z.panels[0].ylabel, "u (m/s)");
  // The report: the comparison table beside the metrics.
  write_report(dir);
  std::stringstream html;
  html << std::ifstream(dir / "report" / "index.html").rdbuf();
  EXPECT_NE(html.str().find("three estimates (compare/)"), std::string::npos);
  EXPECT_NE(html.str().find("<th>aided --smooth</th>"), std::string::npos);
}

// Headless Chromium as the design's "known to work" recipe; none found is a failure, not a skip.
std::string find_chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string cmd = std::string("command -v ") + name + " > /dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return name;
  }
  return {};
}

TEST(Report, HeadlessChromiumLoadsEveryImage) {
  const std::string chromium = find_chromium();
  ASSERT_FALSE(chromium.empty())
      << "Chromium cannot be found on PATH (chromium, chromium-browser): the report cannot be "
         "checked in a browser. Install Debian's `chromium` (tools/setup.sh does).";
  const fs::path run = make_run("test_render_report_chromium");
  const ReportSummary s = write_report(run);
  const int images = s.plots + s.scenes;
  const fs::path dir = fs::path(ICELOAD_BINARY_DIR) / "test_render_chromium";
  fs::remove_all(dir);
  fs::create_directories(dir / "profile");
  const std::string flags =
      "--headless --no-sandbox --disable-gpu --disable-background-networking --no-first-run "
      "--user-data-dir='" +
      (dir / "profile").string() + "'";
  const std::string url = "file://" + fs::absolute(s.index).string();
  // The DOM after load: the report's script marks the body with loaded/total images.
  const fs::path dom = dir / "dom.html";
  const std::string dump = "timeout 120 " + chromium + " " + flags +
                           " --virtual-time-budget=10000 --dump-dom '" + url + "' > '" +
                           dom.string() + "' 2> '" + (dir / "dump.log").string() + "'";
  ASSERT_EQ(std::system(dump.c_str()), 0) << dump << " (see " << (dir / "dump.log") << ")";
  std::stringstream text;
  text << std::ifstream(dom).rdbuf();
  const std::string expected =
      "data-images-loaded=\"" + std::to_string(images) + "/" + std::to_string(images) + "\"";
  EXPECT_NE(text.str().find(expected), std::string::npos)
      << "expected " << expected << " in the DOM Chromium rendered (" << dom << ")";
  // A screenshot, as a person would see it: a PNG of the window size, not blank.
  const fs::path shot = dir / "screenshot.png";
  const std::string cmd = "timeout 120 " + chromium + " " + flags +
                          " --hide-scrollbars --window-size=1400,2400 --screenshot='" +
                          shot.string() + "' '" + url + "' > '" + (dir / "shot.log").string() +
                          "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const Image img = read_png(shot);
  EXPECT_EQ(img.width, 1400);
  EXPECT_EQ(img.height, 2400);
  int non_white = 0;
  for (int y = 0; y < img.height; y += 4) {
    for (int x = 0; x < img.width; x += 4) {
      const uint8_t* p = img.pixel(x, y);
      if (p[0] < 200 || p[1] < 200 || p[2] < 200) ++non_white;
    }
  }
  // Images and tables cover well over 5 % of the page; a page with broken images would not.
  EXPECT_GT(non_white, img.width * img.height / 16 / 20);
}

}  // namespace
}  // namespace iceload::render
