#include "iceload/scenarios/scenario.hpp"

#include <fmt/format.h>

#include "iceload/estimator/error.hpp"
#include "iceload/estimator/toml_reader.hpp"
#include "iceload/simulator/run.hpp"
#include "iceload/simulator/scenario.hpp"

#include <fstream>
#include <sstream>

namespace iceload::scenarios {

namespace {

// [vessel]: the truth ship by name or file, with the vessel.toml tables as overrides.
void read_truth_vessel(TomlTable& t, const std::filesystem::path& base_dir, VesselParams& v) {
  std::string name = "oden", file;
  t.read("name", name);
  t.read("file", file);
  if (!file.empty()) {
    const std::filesystem::path p = base_dir / file;
    if (!std::filesystem::exists(p)) t.fail("file", fmt::format("{}: file not found", p.string()));
    v = parse_vessel_toml(p);
  } else if (name == "oden") {
    v = oden_vessel();
  } else {
    t.fail("name", fmt::format("unknown vessel '{}' (known: oden; or give file = ...)", name));
  }
  read_vessel_model(t, v);
  if (t.has("imu")) read_imu_layout(t, v);
}

}  // namespace

Scenario parse_scenario_text(std::string_view text, const std::string& source_name,
                             const std::filesystem::path& base_dir) {
  const toml::table doc = parse_toml_text(text, source_name);
  TomlTable root(doc, source_name, "");
  Scenario s;
  s.name = std::filesystem::path(source_name).stem().string();

  TomlTable meta = root.table("scenario");
  meta.read("name", s.name);
  meta.read("description", s.description);
  meta.finish();

  TomlTable vessel = root.table("vessel");
  read_truth_vessel(vessel, base_dir, s.sim.vessel);
  vessel.finish();

  sim::read_scenario_tables(root, s.sim);

  // [estimator]: pipeline, filter tuning, and the model as the estimator is told it.
  TomlTable est = root.table("estimator");
  // The names become enums here, once (the messages are the library's).
  std::string pipeline(to_string(s.pipeline));
  est.read("pipeline", pipeline);
  if (const auto kind = parse_pipeline_kind(pipeline)) {
    s.pipeline = *kind;
  } else {
    est.fail("pipeline", unknown_pipeline_message(pipeline));
  }
  est.read("smooth", s.smooth);
  if (s.smooth && !make_pipeline(s.pipeline, oden_vessel(), {})->can_smooth()) {
    est.fail("smooth", fmt::format("pipeline '{}' cannot smooth (aided can)", pipeline));
  }
  read_pipeline_options(est, s.estimator);
  std::string calibration(to_string(s.calibration));
  est.read("calibration", calibration);
  if (const auto method = parse_calibration_method(calibration)) {
    s.calibration = *method;
  } else {
    est.fail("calibration", unknown_calibration_message(calibration));
  }
  est.read("calibration_from", s.calibration_from, 0.0, 1e12);
  est.read("calibration_to", s.calibration_to, 0.0, 1e12);
  if (s.calibration_to <= s.calibration_from) {
    est.fail("calibration_to", "must be later than calibration_from");
  }
  std::string identify = "none";
  est.read("identify", identify);
  if (identify != "none" && identify != "open-water")
    est.fail("identify", fmt::format("unknown '{}' (known: none, open-water)", identify));
  s.identify = identify == "open-water";
  s.told = sim::told_vessel(s.sim);
  TomlTable told = est.table("vessel");
  const std::string before = vessel_to_toml(s.told);
  read_vessel_model(told, s.told);
  told.finish();
  s.model_mismatch = vessel_to_toml(s.told) != before;
  est.finish();

  // [score]
  TomlTable score = root.table("score");
  score.read("skip", s.score.skip, 0.0, 1e6);
  if (score.has("cutoffs")) {
    Vec3 c;
    score.read_vec3("cutoffs", c);
    for (int i = 0; i < 3; ++i) {
      if (c[i] <= 0.0) score.fail("cutoffs", "cutoff frequencies must be positive (Hz)");
    }
    s.score.cutoffs_hz = {c.x(), c.y(), c.z()};
  }
  score.finish();
  root.finish();

  // Eq. (46) over the field's thickness range (mean ± 2σ) with the truth ship's dimensions.
  const double h = s.sim.ice.thickness_mean, dh = 2.0 * s.sim.ice.thickness_std;
  s.score.thickness = {std::max(0.05, h - dh), h, h + dh};
  s.score.beam = s.sim.vessel.ship.beam;
  s.score.length = s.sim.vessel.ship.length_waterline;
  s.score.scenario = s.name;
  s.score.pipeline = std::string(to_string(s.pipeline)) + (s.smooth ? " --smooth" : "");
  return s;
}

Scenario parse_scenario(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) {
    throw InputError(fmt::format("{}: file not found", file.string()));
  }
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario_text(ss.str(), file.string(), file.parent_path());
}

}  // namespace iceload::scenarios
