// iceload design VESSEL.toml [--grade mems|tactical|FILE] [--gnss SIGMA_H,SIGMA_V,RATE]
//   [--imus N] [--candidates POINTS.csv] [--json] [-o DIR]: the predicted ice-load accuracy of an
// IMU layout from the sensors' noise alone, and with candidates the best layout of N IMUs
// (docs/design.md). Parsing here; the prediction is iceload::design's.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "iceload/design/optimize.hpp"
#include "iceload/design/prediction.hpp"
#include "iceload/estimator/csv.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/pipeline.hpp"
#include "iceload/render/plot.hpp"
#include "iceload/rundir/atomic.hpp"
#include "iceload/simulator/scenario.hpp"
#include "iceload/simulator/sensors.hpp"

namespace iceload::cli {

namespace {

namespace fs = std::filesystem;

struct DesignArgs {
  std::string vessel, grade = "mems", gnss, candidates, out, options_file;
  int imus = 0;
  bool json = false;
  double speed = 6.0, window = 600.0;
};

// The scenario's sensor description (a grade name, or a scenario-style file's [sensors]) as the
// prediction takes it.
design::SensorNoise sensor_noise(const std::string& grade) {
  sim::SensorParams s;
  if (grade == "mems") {
    s.imu = sim::ImuGrade::mems();
  } else if (grade == "tactical") {
    s.imu = sim::ImuGrade::tactical();
  } else if (fs::exists(grade)) {
    s = sim::parse_scenario_file(grade).sensors;
  } else {
    throw InputError(fmt::format(
        "--grade: '{}' is neither mems, tactical nor a file with a [sensors] table", grade));
  }
  design::SensorNoise n;
  n.grade = fs::exists(grade) ? fs::path(grade).filename().string() : grade;
  auto axis = [](const sim::InertialAxisGrade& g) {
    return design::InertialNoise{g.noise_density, g.bias_instability, g.bias_time,
                                 g.bias_random_walk};
  };
  n.accel = axis(s.imu.accel);
  n.gyro = axis(s.imu.gyro);
  n.imu_rate = s.imu_rate;
  n.gnss_sigma_horizontal = s.gnss_sigma_horizontal;
  n.gnss_sigma_vertical = s.gnss_sigma_vertical;
  n.gnss_rate = s.gnss_rate;
  n.heading_sigma = s.heading_sigma;
  n.heading_rate = s.heading_rate;
  return n;
}

void apply_gnss(const std::string& text, design::SensorNoise& n) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(fmt::format("--gnss: '{}' is not a number (SIGMA_H,SIGMA_V,RATE)", item));
    }
  }
  if (v.size() != 3 || !(v[0] > 0.0) || !(v[1] > 0.0) || !(v[2] > 0.0) || v[2] > 100.0)
    throw InputError(fmt::format(
        "--gnss '{}': three positive numbers SIGMA_H,SIGMA_V (m),RATE (Hz ≤ 100)", text));
  n.gnss_sigma_horizontal = v[0];
  n.gnss_sigma_vertical = v[1];
  n.gnss_rate = v[2];
}

struct Candidate {
  Vec3 l = Vec3::Zero();
  Vec3 installation = Vec3::Zero();  // rad
};

// POINTS.csv: x,y,z (m, body axes from CO) and optionally roll,pitch,yaw (deg, the IMU's
// installation there, carried into the written vessel.toml; the prediction does not depend on it).
std::vector<Candidate> read_candidates(const fs::path& file) {
  std::vector<Candidate> out;
  bool angles = true;
  try {
    CsvReader probe(file, {"x", "y", "z", "roll", "pitch", "yaw"}, CsvOptions{false, false});
  } catch (const InputError&) {
    angles = false;
  }
  std::vector<std::string> cols = {"x", "y", "z"};
  if (angles) cols.insert(cols.end(), {"roll", "pitch", "yaw"});
  CsvReader r(file, cols, CsvOptions{false, false});
  while (r.next()) {
    Candidate c;
    c.l = Vec3(r.value(0), r.value(1), r.value(2));
    if (c.l.norm() > 500.0)
      throw InputError(fmt::format("{}:{}: point {} m from CO (a ship is not that long)",
                                   file.string(), r.line(), c.l.norm()));
    if (angles) c.installation = Vec3(r.value(3), r.value(4), r.value(5)) * kDegToRad;
    out.push_back(c);
  }
  if (out.size() < 3)
    throw InputError(
        fmt::format("{}: {} candidate points (at least three)", file.string(), out.size()));
  return out;
}

std::string layout_text(const std::vector<Vec3>& l) {
  std::string s;
  for (size_t i = 0; i < l.size(); ++i)
    s += fmt::format("{}({:.2f}, {:.2f}, {:.2f})", i ? " " : "", l[i].x(), l[i].y(), l[i].z());
  return s;
}

// kN or MN·m per DoF for the table.
double display(int d, double v) {
  return d < 2 ? v / 1e3 : v / 1e6;
}
const char* display_unit(int d) {
  return d < 2 ? "kN" : "MN·m";
}

std::string prediction_table(const design::LayoutPrediction& p) {
  std::string s =
      fmt::format("condition number: G(l_c) {:.4g} (paper), least squares {:.4g} (aided)\n",
                  p.condition_G, p.condition_wls);
  s += fmt::format("{:<16} {:<3} {:>10} {:>10} {:>10}\n", "pipeline", "DoF", "0.05 Hz", "0.2 Hz",
                   "1 Hz");
  const std::array<std::pair<const char*, const design::PipelinePrediction*>, 3> rows = {
      {{"paper", &p.paper}, {"aided", &p.aided}, {"aided smoothed", &p.aided_smoothed}}};
  for (const auto& [name, q] : rows) {
    if (!q->available) {
      s += fmt::format("{:<16} —   not available: {}\n", name, q->why_not);
      continue;
    }
    for (int d = 0; d < 4; ++d) {
      if (!q->estimated[static_cast<size_t>(d)]) continue;
      s += fmt::format("{:<16} {:<3} {:>10.4g} {:>10.4g} {:>10.4g}  {}\n", name,
                       design::kDofNames[static_cast<size_t>(d)],
                       display(d, q->sigma[static_cast<size_t>(d)][0]),
                       display(d, q->sigma[static_cast<size_t>(d)][1]),
                       display(d, q->sigma[static_cast<size_t>(d)][2]), display_unit(d));
    }
  }
  return s;
}

std::string budget_table(const design::PipelinePrediction& q, const char* name) {
  if (!q.available) return "";
  std::string s =
      fmt::format("error budget, {} at 0.2 Hz (σ per source; their squares add):\n", name);
  s += fmt::format("{:<3}", "DoF");
  for (const char* src : design::kSourceNames)
    s += fmt::format(" {:>20}", src);
  s += "\n";
  for (int d = 0; d < 4; ++d) {
    if (!q.estimated[static_cast<size_t>(d)]) continue;
    s += fmt::format("{:<3}", design::kDofNames[static_cast<size_t>(d)]);
    for (int k = 0; k < design::kSources; ++k)
      s += fmt::format(
          " {:>17.4g} {:<2}",
          display(d, std::sqrt(q.budget[static_cast<size_t>(d)][1][static_cast<size_t>(k)])),
          d < 2 ? "kN" : "MN");
    s += "\n";
  }
  s += fmt::format("the same by path (σ of each alone; correlated, so they do not add):\n{:<3}",
                   "DoF");
  for (const char* path : design::kPathNames)
    s += fmt::format(" {:>20}", path);
  s += "\n";
  for (int d = 0; d < 4; ++d) {
    if (!q.estimated[static_cast<size_t>(d)]) continue;
    s += fmt::format("{:<3}", design::kDofNames[static_cast<size_t>(d)]);
    for (int k = 0; k < design::kPaths; ++k)
      s += fmt::format(" {:>17.4g} {:<2}",
                       display(d, q.path_sigma[static_cast<size_t>(d)][1][static_cast<size_t>(k)]),
                       d < 2 ? "kN" : "MN");
    s += "\n";
  }
  return s;
}

// The JSON of one pipeline: σ per DoF and band (the schema), the budget per source, or
// the σ per path (aided pipelines), apart so that "pipelines" holds DoFs only.
enum class JsonPart { sigma, budget, paths };
nlohmann::json pipeline_json(const design::PipelinePrediction& q, JsonPart part) {
  if (!q.available) return nlohmann::json{{"available", false}, {"why_not", q.why_not}};
  nlohmann::json j = nlohmann::json::object();
  for (size_t d = 0; d < 4; ++d) {
    if (!q.estimated[d]) continue;
    nlohmann::json dof;
    for (size_t b = 0; b < design::kBands.size(); ++b) {
      const char* band = design::kBandNames[b];
      if (part == JsonPart::sigma) {
        dof[band] = q.sigma[d][b];
      } else if (part == JsonPart::budget) {
        for (size_t k = 0; k < design::kSources; ++k)
          dof[band][design::kSourceNames[k]] = std::sqrt(q.budget[d][b][k]);
      } else {
        if (!std::isfinite(q.path_sigma[d][b][0])) return nullptr;
        for (size_t k = 0; k < design::kPaths; ++k)
          dof[band][design::kPathNames[k]] = q.path_sigma[d][b][k];
      }
    }
    j[design::kDofNames[d]] = dof;
  }
  return j;
}

nlohmann::json prediction_json(const design::LayoutPrediction& p, const std::vector<Vec3>& l) {
  nlohmann::json j;
  const std::array<std::pair<const char*, const design::PipelinePrediction*>, 3> pipes = {
      {{"paper", &p.paper}, {"aided", &p.aided}, {"aided_smoothed", &p.aided_smoothed}}};
  for (const auto& [name, q] : pipes) {
    j["pipelines"][name] = pipeline_json(*q, JsonPart::sigma);
    j["budget"][name] = pipeline_json(*q, JsonPart::budget);
    const nlohmann::json paths = pipeline_json(*q, JsonPart::paths);
    if (!paths.is_null()) j["paths"][name] = paths;
  }
  j["condition"] = {{"G", p.condition_G}, {"least_squares", p.condition_wls}};
  nlohmann::json arms = nlohmann::json::array();
  for (const Vec3& x : l)
    arms.push_back({x.x(), x.y(), x.z()});
  j["lever_arms"] = arms;
  return j;
}

// The report's figure: the hull's waterline in plan and its profile with the layouts, and the
// predicted σ per DoF of each layout (aided causal, 0.2 Hz) relative to the ice-load spread.
void write_figure(const fs::path& file, const VesselParams& v,
                  const std::vector<std::pair<std::string, std::vector<Vec3>>>& layouts,
                  const std::vector<design::LayoutPrediction>& predictions,
                  const std::vector<Vec3>& candidates) {
  render::Figure f;
  f.title = fmt::format("{}: IMU layouts and their predicted ice-load error", v.ship.name);
  f.width = 1500;
  f.height = 900;
  f.columns = 2;
  const double L = v.ship.length_overall, B = v.ship.beam, T = v.ship.draught;
  // A plan outline: parallel sides aft of midships, a fine bow to the stem (L_oa/2 forward).
  render::Series hull_plan, hull_profile;
  hull_plan.color = hull_profile.color = {0.3, 0.3, 0.3};
  hull_plan.width = hull_profile.width = 1.5;
  hull_plan.label = hull_profile.label = "hull (schematic from L_oa, B, T)";
  for (int k = 0; k <= 40; ++k) {
    const double s = k / 40.0;
    const double x = -L / 2 + s * L;
    const double half =
        x < 0.1 * L
            ? B / 2
            : B / 2 * std::sqrt(std::max(0.0, 1.0 - std::pow((x - 0.1 * L) / (0.4 * L), 2)));
    hull_plan.x.push_back(x);
    hull_plan.y.push_back(half);
  }
  for (int k = 40; k >= 0; --k) {
    hull_plan.x.push_back(hull_plan.x[static_cast<size_t>(k)]);
    hull_plan.y.push_back(-hull_plan.y[static_cast<size_t>(k)]);
  }
  hull_plan.x.push_back(hull_plan.x.front());
  hull_plan.y.push_back(hull_plan.y.front());
  // Profile: height above the waterline (−z) against x.
  // Keel, a straight raked stem to the deck at a freeboard of 0.9 T, deck, transom.
  const double freeboard = 0.9 * T;
  hull_profile.x = {-L / 2, 0.3 * L, L / 2, -L / 2, -L / 2};
  hull_profile.y = {-T, -T, freeboard, freeboard, -T};
  render::Series waterline;
  waterline.x = {-L / 2 - 5, L / 2 + 5};
  waterline.y = {0.0, 0.0};
  waterline.color = {0.2, 0.4, 0.9};
  waterline.label = "waterline";
  const std::array<render::Rgb, 4> colors = {
      render::Rgb{0.85, 0.33, 0.1}, render::Rgb{0.0, 0.45, 0.7}, render::Rgb{0.0, 0.6, 0.3},
      render::Rgb{0.6, 0.2, 0.6}};
  auto crosses = [](const std::vector<Vec3>& pts, int a, int b, double sb, double size) {
    render::Series s;
    for (const Vec3& p : pts) {
      s.x.insert(s.x.end(), {p(a) - size, p(a) + size, NAN, p(a), p(a), NAN});
      s.y.insert(s.y.end(), {sb * p(b), sb * p(b), NAN, sb * p(b) - size, sb * p(b) + size, NAN});
    }
    return s;
  };
  render::Panel plan{"Plan (x forward, y starboard)", "x (m)", "y (m)", {}, {}, {}};
  render::Panel profile{"Profile (height above the waterline = −z)", "x (m)", "−z (m)", {}, {}, {}};
  plan.series = {hull_plan};
  profile.series = {hull_profile, waterline};
  if (!candidates.empty()) {
    render::Series c = crosses(candidates, 0, 1, 1.0, 0.8);
    c.color = {0.6, 0.6, 0.6};
    c.label = "candidates";
    plan.series.push_back(c);
    render::Series cp = crosses(candidates, 0, 2, -1.0, 0.8);
    cp.color = c.color;
    profile.series.push_back(cp);
  }
  for (size_t i = 0; i < layouts.size() && i < colors.size(); ++i) {
    render::Series s = crosses(layouts[i].second, 0, 1, 1.0, 2.5);
    s.color = colors[i];
    s.width = 3.0;
    s.label = layouts[i].first;
    plan.series.push_back(s);
    render::Series p = crosses(layouts[i].second, 0, 2, -1.0, 2.5);
    p.color = colors[i];
    p.width = 3.0;
    profile.series.push_back(p);
  }
  plan.y_range = render::Range{-B, B};
  // σ per DoF relative to the spread, as bars side by side.
  const design::IceSpread spread = design::paper_case_spread();
  render::Panel bars{
      "Predicted σ / ice-load spread, aided causal, 0.2 Hz (X Y K N)", "DoF", "σ / s", {}, {}, {}};
  for (size_t i = 0; i < predictions.size() && i < colors.size(); ++i) {
    render::Series s;
    s.style = render::SeriesStyle::bars;
    s.color = colors[i];
    s.label = layouts[i].first;
    const double w = 0.8 / static_cast<double>(predictions.size());
    for (int d = 0; d < 4; ++d) {
      const double x0 = d + 0.1 + w * static_cast<double>(i);
      s.x = {x0, x0 + w};
      const design::PipelinePrediction& q = predictions[i].aided;
      s.y = {q.available && q.estimated[static_cast<size_t>(d)]
                 ? q.sigma[static_cast<size_t>(d)][1] / spread.sigma[static_cast<size_t>(d)]
                 : 0.0};
      render::Series one = s;
      if (d > 0) one.label.clear();
      bars.series.push_back(one);
    }
  }
  f.panels = {plan, profile, bars};
  render::write_png(f, file);
}

void design_command(const DesignArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const VesselParams vessel = parse_vessel_toml(a.vessel);
  design::SensorNoise sensors = sensor_noise(a.grade);
  if (!a.gnss.empty()) apply_gnss(a.gnss, sensors);
  const PipelineOptions options =
      a.options_file.empty() ? PipelineOptions{} : parse_pipeline_options(a.options_file);
  design::OperatingPoint op;
  op.speed = a.speed;
  op.window = a.window;
  const design::DesignModel model(vessel, sensors, options, op);
  std::vector<Vec3> own;
  for (const ImuMount& m : vessel.imus)
    own.push_back(m.lever_arm_b);
  const design::LayoutPrediction own_prediction = model.predict(own);
  const design::IceSpread spread = design::paper_case_spread();

  std::vector<Candidate> candidates;
  std::vector<Vec3> points;
  design::OptimizeResult opt;
  if (!a.candidates.empty()) {
    candidates = read_candidates(a.candidates);
    for (const Candidate& c : candidates)
      points.push_back(c.l);
    design::OptimizeOptions oo;
    oo.imus = a.imus > 0 ? a.imus : static_cast<int>(own.size());
    opt = design::optimize_layout(model, points, spread, oo);
  } else if (a.imus > 0) {
    throw InputError("--imus needs --candidates (the points to choose from)");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The vessel's layout against the chosen one.
  std::vector<std::pair<std::string, std::vector<Vec3>>> layouts = {
      {fmt::format("{} ({} IMUs)", fs::path(a.vessel).filename().string(), own.size()), own}};
  std::vector<design::LayoutPrediction> predictions = {own_prediction};
  const design::RankedLayout own_rank = design::rank_layout(
      model, own,
      [&] {
        std::vector<int> m(own.size());
        for (size_t i = 0; i < m.size(); ++i)
          m[i] = static_cast<int>(i);
        return m;
      }(),
      spread);
  std::vector<Vec3> best;
  if (!opt.ranking.empty()) {
    for (int i : opt.ranking.front().members)
      best.push_back(points[static_cast<size_t>(i)]);
    layouts.emplace_back(fmt::format("optimum of {} candidates", points.size()), best);
    predictions.push_back(model.predict(best));
  }

  std::string text = fmt::format(
      "{}: {} IMUs, grade {} (accel {:.3g} m/s²/√Hz, gyro {:.3g} rad/s/√Hz), GNSS {} / {} m at "
      "{} Hz, gyrocompass {:.3g}° at {} Hz; straight transit at {} m/s, window {} s\n"
      "σ of the ice-load error from sensor noise alone:\n",
      a.vessel, own.size(), sensors.grade, sensors.accel.noise_density, sensors.gyro.noise_density,
      sensors.gnss_sigma_horizontal, sensors.gnss_sigma_vertical, sensors.gnss_rate,
      sensors.heading_sigma * kRadToDeg, sensors.heading_rate, op.speed, op.window);
  text += prediction_table(own_prediction);
  text += budget_table(own_prediction.aided, "aided causal");
  text += fmt::format(
      "criterion Σ (σ/s)² at 0.2 Hz: {:.4g}; worst with one IMU lost: {:.4g} "
      "(IMU {} lost)\n",
      own_rank.criterion, own_rank.worst_one_lost, own_rank.worst_lost + 1);
  if (!opt.ranking.empty()) {
    text += fmt::format(
        "\nbest {} of {} candidates ({} evaluations), ranked by Σ (σ/s)² at "
        "0.2 Hz, aided causal:\n",
        opt.ranking.front().members.size(), points.size(), opt.evaluations);
    text += fmt::format("{:<4} {:<40} {:>10} {:>14} {:>8}\n", "rank", "candidate rows (1-based)",
                        "criterion", "one IMU lost", "lost");
    for (size_t r = 0; r < opt.ranking.size(); ++r) {
      const design::RankedLayout& x = opt.ranking[r];
      std::string rows;
      for (int i : x.members)
        rows += fmt::format("{}{}", rows.empty() ? "" : " ", i + 1);
      text += fmt::format("{:<4} {:<40} {:>10.4g} {:>14.4g} {:>8}\n", r + 1, rows, x.criterion,
                          x.worst_one_lost, x.worst_lost + 1);
    }
    text += fmt::format("the optimum: {}\n", layout_text(best));
    text += prediction_table(predictions.back());
  }
  text += "not predicted:\n";
  for (const std::string& c : design::DesignModel::caveats())
    text += "  - " + c + "\n";
  text += fmt::format("({:.3f} s)\n", seconds);

  nlohmann::json j = prediction_json(own_prediction, own);
  j["grade"] = sensors.grade;
  j["units"] = "N for X and Y, N m for K and N: the standard deviation of the error";
  j["criterion"] = own_rank.criterion;
  j["worst_one_lost"] = own_rank.worst_one_lost;
  j["not_predicted"] = design::DesignModel::caveats();
  if (!opt.ranking.empty()) {
    nlohmann::json ranking = nlohmann::json::array();
    for (const design::RankedLayout& x : opt.ranking) {
      nlohmann::json arms = nlohmann::json::array();
      for (int i : x.members) {
        const Vec3& p = points[static_cast<size_t>(i)];
        arms.push_back({p.x(), p.y(), p.z()});
      }
      ranking.push_back({{"candidate_rows", x.members},
                         {"lever_arms", arms},
                         {"criterion", x.criterion},
                         {"worst_one_lost", x.worst_one_lost}});
    }
    j["optimum"] = prediction_json(predictions.back(), best);
    j["ranking"] = ranking;
  }
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("{}", text);
  }
  if (a.out.empty()) return;

  // -o DIR: the table, the JSON, the figure, a page, and the optimum as a vessel.toml.
  rundir::AtomicDir dir(a.out);
  const fs::path d = dir.tmp_path();
  rundir::write_file_atomic(d / "design.txt", text);
  rundir::write_file_atomic(d / "design.json", j.dump(2) + "\n");
  write_figure(d / "design.png", vessel, layouts, predictions, points);
  if (!best.empty()) {
    VesselParams chosen = vessel;
    chosen.imus.clear();
    const std::vector<int>& members = opt.ranking.front().members;
    for (size_t k = 0; k < members.size(); ++k) {
      ImuMount m;
      m.file = fmt::format("sensors/imu{}.csv", k + 1);
      m.lever_arm_b = candidates[static_cast<size_t>(members[k])].l;
      m.installation = candidates[static_cast<size_t>(members[k])].installation;
      chosen.imus.push_back(m);
    }
    rundir::write_file_atomic(d / "vessel.toml", vessel_to_toml(chosen));
  }
  std::string html =
      "<!doctype html><html><head><meta charset=\"utf-8\"><title>iceload design</title>"
      "<style>body{font-family:sans-serif;max-width:1500px;margin:1em auto}"
      "pre{background:#f4f4f4;padding:1em;overflow-x:auto}</style></head><body>"
      "<h1>IMU layout design</h1><img src=\"design.png\" width=\"100%\"><pre>";
  for (char c : text) {
    if (c == '<')
      html += "&lt;";
    else if (c == '>')
      html += "&gt;";
    else if (c == '&')
      html += "&amp;";
    else
      html += c;
  }
  html += "</pre><p>Method and validation: docs/design.md.</p></body></html>\n";
  rundir::write_file_atomic(d / "report.html", html);
  dir.commit();
  if (!a.json) fmt::print("report: {}\n", (fs::path(a.out) / "report.html").string());
}

}  // namespace

void add_design_command(CLI::App& app) {
  auto a = std::make_shared<DesignArgs>();
  CLI::App* cmd = app.add_subcommand(
      "design",
      "Predict the ice-load accuracy of an IMU layout from the sensors' noise (per DoF and band, "
      "paper and aided pipelines, with the error budget); with --candidates, the best layout");
  cmd->add_option("vessel", a->vessel, "vessel.toml with the layout ([[imu]] lever arms)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--grade", a->grade,
                  "IMU grade: mems, tactical, or a file with a scenario's [sensors] table "
                  "(default mems)");
  cmd->add_option("--gnss", a->gnss, "GNSS σ horizontal, σ vertical (m) and rate (Hz): H,V,RATE");
  cmd->add_option("--imus", a->imus,
                  "IMUs to choose among the candidates (default: as many as "
                  "the vessel has)");
  cmd->add_option("--candidates", a->candidates,
                  "CSV of candidate points: x,y,z (m) [,roll,pitch,yaw (deg)]")
      ->check(CLI::ExistingFile);
  cmd->add_option("--options", a->options_file, "Estimator options (options.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--speed", a->speed, "Transit speed of the operating point, m/s (default 6)");
  cmd->add_option("--window", a->window,
                  "Scored window, s (the lowest frequency is 1/window; default 600)");
  cmd->add_flag("--json", a->json, "Print the prediction as JSON (SI units)");
  cmd->add_option("-o,--out", a->out,
                  "Write the table, JSON, figure, report.html and the "
                  "optimum's vessel.toml into this directory");
  cmd->callback([a] { design_command(*a); });
}

}  // namespace iceload::cli
