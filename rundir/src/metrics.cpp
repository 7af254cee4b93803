#include "iceload/rundir/metrics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "iceload/rundir/atomic.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"

namespace iceload::rundir {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::vector<std::pair<const char*, double>> motion_fields(const MotionMetrics& m) {
  return {{"roll_deg_rmse", m.roll_deg_rmse},       {"pitch_deg_rmse", m.pitch_deg_rmse},
          {"heading_deg_rmse", m.heading_deg_rmse}, {"pitch_deg_max", m.pitch_deg_max},
          {"velocity_rmse", m.velocity_rmse},       {"accel_rmse", m.accel_rmse},
          {"accel_rmse_1hz", m.accel_rmse_1hz}};
}

// ---- writer ----------------------------------------------------------------------------------

std::string metrics_json(const Metrics& s) {
  json j;
  j["scenario"] = s.scenario;
  j["pipeline"] = s.pipeline;
  j["duration"] = s.duration;
  j["skip"] = s.skip;
  j["samples"] = s.samples;
  for (const DofMetrics& d : s.dofs) {
    json dj;
    dj["mean_true"] = d.mean_true;
    dj["mean_est"] = d.mean_est;
    dj["mean_rel_error"] = d.mean_rel_error;
    for (const BandMetrics& b : d.bands) {
      dj["bands"][fmt::format("{:g}", b.cutoff_hz)] = {
          {"rmse", b.rmse}, {"nrmse", b.nrmse}, {"corr", b.corr}};
    }
    if (d.consistency.available) {
      dj["consistency"] = {{"cutoff_hz", d.consistency.cutoff_hz},
                           {"nees", d.consistency.nees},
                           {"coverage_2sigma", d.consistency.coverage},
                           {"mean_sigma", d.consistency.mean_sigma}};
      if (d.consistency.windows > 0) {
        dj["consistency"]["mean_window_s"] = d.consistency.mean_window;
        dj["consistency"]["windows"] = d.consistency.windows;
        dj["consistency"]["nees_of_means"] = d.consistency.nees_of_means;
      }
    }
    j["dofs"][d.dof] = dj;
  }
  json motion = json::object();
  for (const auto& [key, value] : motion_fields(s.motion))
    motion[key] = value;
  j["motion"] = motion;
  const PalmerCroasdaleMetrics& p = s.palmer_croasdale;
  j["palmer_croasdale"] = {{"thickness", p.thickness},
                           {"load", p.load},
                           {"mean_est_surge", p.mean_est_surge},
                           {"mean_true_surge", p.mean_true_surge}};
  if (const IdentificationMetrics& id = s.identification; id.available) {
    j["identification"] = {{"ice_free_precision", id.precision},
                           {"ice_free_recall", id.recall},
                           {"true_ice_free_s", id.true_ice_free},
                           {"detected_ice_free_s", id.detected_ice_free},
                           {"fit_seconds", id.fit_seconds}};
  }
  return j.dump(2) + "\n";
}

void write_metrics(const Metrics& m, const fs::path& file) {
  write_file_atomic(file, metrics_json(m));
}

// ---- reader ----------------------------------------------------------------------------------

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const json* member(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

double number(const json& j, const char* key) {
  const json* v = member(j, key);
  return v && v->is_number() ? v->get<double>() : kNaN;
}

// A count (samples, windows): a number within long, truncated; else 0, as when absent (a cast of
// NaN or 1e300 would be undefined behaviour).
long count(const json& j, const char* key) {
  const json* v = member(j, key);
  if (!v || !v->is_number()) return 0;
  if (v->is_number_unsigned()) {
    const uint64_t u = v->get<uint64_t>();
    return std::in_range<long>(u) ? static_cast<long>(u) : 0;
  }
  if (v->is_number_integer()) return v->get<long>();
  const double d = v->get<double>();
  return std::isfinite(d) && std::abs(d) < 9.0e18 ? static_cast<long>(d) : 0;
}

std::string text(const json& j, const char* key) {
  const json* v = member(j, key);
  return v && v->is_string() ? v->get<std::string>() : std::string{};
}

std::array<double, 3> triple(const json& j, const char* key) {
  const json* v = member(j, key);
  if (!v || !v->is_array() || v->size() != 3) return {kNaN, kNaN, kNaN};
  std::array<double, 3> out{};
  for (size_t i = 0; i < 3; ++i) {
    if (!(*v)[i].is_number()) return {kNaN, kNaN, kNaN};
    out[i] = (*v)[i].get<double>();
  }
  return out;
}

DofMetrics read_dof(const json& d, const char* dof) {
  DofMetrics m;
  m.dof = dof;
  m.mean_true = number(d, "mean_true");
  m.mean_est = number(d, "mean_est");
  m.mean_rel_error = number(d, "mean_rel_error");
  if (const json* bands = member(d, "bands"); bands && bands->is_object()) {
    for (const auto& [key, b] : bands->items()) {
      m.bands.push_back({std::strtod(key.c_str(), nullptr), number(b, "rmse"), number(b, "nrmse"),
                         number(b, "corr")});
    }
  }
  if (const json* c = member(d, "consistency"); c && c->is_object()) {
    m.consistency = {true, number(*c, "cutoff_hz"), number(*c, "nees"),
                     number(*c, "coverage_2sigma"), number(*c, "mean_sigma")};
    if (member(*c, "windows")) {
      m.consistency.mean_window = number(*c, "mean_window_s");
      m.consistency.windows = count(*c, "windows");
      m.consistency.nees_of_means = number(*c, "nees_of_means");
    }
  }
  return m;
}

}  // namespace

Metrics read_metrics(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open file", file.string()));
  std::stringstream contents;
  contents << in.rdbuf();
  return parse_metrics_text(contents.str(), file.string());
}

Metrics parse_metrics_text(std::string_view contents, const std::string& source_name) {
  json j;
  try {
    j = json::parse(contents);
  } catch (const json::exception& e) {
    // a syntax error, or a number out of range (out_of_range.406)
    throw InputError(fmt::format("{}: not JSON ({})", source_name, e.what()));
  }
  Metrics m;
  m.scenario = text(j, "scenario");
  m.pipeline = text(j, "pipeline");
  m.duration = number(j, "duration");
  m.skip = number(j, "skip");
  m.samples = count(j, "samples");
  if (const json* dofs = member(j, "dofs"); dofs && dofs->is_object()) {
    for (const char* dof : kDofNames) {
      if (const json* d = member(*dofs, dof)) m.dofs.push_back(read_dof(*d, dof));
    }
  }
  const json* motion = member(j, "motion");
  MotionMetrics& mm = m.motion;
  for (double* v : {&mm.roll_deg_rmse, &mm.pitch_deg_rmse, &mm.heading_deg_rmse, &mm.pitch_deg_max,
                    &mm.velocity_rmse, &mm.accel_rmse, &mm.accel_rmse_1hz})
    *v = kNaN;
  if (motion) {
    mm.roll_deg_rmse = number(*motion, "roll_deg_rmse");
    mm.pitch_deg_rmse = number(*motion, "pitch_deg_rmse");
    mm.heading_deg_rmse = number(*motion, "heading_deg_rmse");
    mm.pitch_deg_max = number(*motion, "pitch_deg_max");
    mm.velocity_rmse = number(*motion, "velocity_rmse");
    mm.accel_rmse = number(*motion, "accel_rmse");
    mm.accel_rmse_1hz = number(*motion, "accel_rmse_1hz");
  }
  const json none = json::object();
  const json* pc = member(j, "palmer_croasdale");
  const json& p = pc ? *pc : none;
  m.palmer_croasdale = {triple(p, "thickness"), triple(p, "load"), number(p, "mean_est_surge"),
                        number(p, "mean_true_surge")};
  if (const json* id = member(j, "identification"); id && id->is_object()) {
    m.identification = {true,
                        number(*id, "ice_free_precision"),
                        number(*id, "ice_free_recall"),
                        number(*id, "true_ice_free_s"),
                        number(*id, "detected_ice_free_s"),
                        number(*id, "fit_seconds")};
  }
  return m;
}

}  // namespace iceload::rundir
