// Reading a sweep directory back: plan.json, each case's status and metrics; summary.csv.
#include "iceload/scenarios/sweep_results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>

#include "iceload/estimator/error.hpp"
#include "text_file.hpp"

namespace iceload::scenarios {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using detail::read_text;

namespace {

constexpr std::pair<CaseStatus, std::string_view> kStatusNames[] = {
    {CaseStatus::ok, "ok"}, {CaseStatus::failed, "failed"}, {CaseStatus::missing, "missing"}};

void flatten(const json& j, const std::string& prefix,
             std::vector<std::pair<std::string, double>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      flatten(j[i], fmt::format("{}.{}", prefix, i), out);
  } else if (j.is_number()) {
    out.emplace_back(prefix, j.get<double>());
  }
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}

// The case's status from the files of the directory, with its error or metrics.
void read_case(const fs::path& dir, SweepCaseResult& c, std::vector<std::string>& metric_keys) {
  const fs::path metrics = dir / "cases" / c.id / "metrics.json";
  const fs::path failed = dir / "failed" / (c.id + ".txt");
  if (fs::exists(metrics)) {
    c.status = CaseStatus::ok;
    try {
      flatten(json::parse(read_text(metrics)), "", c.metrics);
    } catch (const std::exception& e) {
      throw InputError(fmt::format("{}: {}", metrics.string(), e.what()));
    }
    for (const auto& [k, v] : c.metrics) {
      if (std::find(metric_keys.begin(), metric_keys.end(), k) == metric_keys.end())
        metric_keys.push_back(k);
    }
  } else if (fs::exists(failed)) {
    c.status = CaseStatus::failed;
    c.error = read_text(failed);
    while (!c.error.empty() && (c.error.back() == '\n' || c.error.back() == '\r'))
      c.error.pop_back();
  } else {
    c.status = CaseStatus::missing;
  }
}

// An integer of plan.json within T (nlohmann's get<int>() of 1e300 is undefined behaviour).
template <typename T>
T integer_of(const json& v, const fs::path& file, std::string_view key) {
  if (v.is_number_unsigned() && std::in_range<T>(v.get<uint64_t>()))
    return static_cast<T>(v.get<uint64_t>());
  if (v.is_number_integer() && !v.is_number_unsigned() && std::in_range<T>(v.get<int64_t>()))
    return static_cast<T>(v.get<int64_t>());
  throw InputError(fmt::format("{}: '{}': {} is not an integer within [{}, {}]", file.string(), key,
                               v.dump(), std::numeric_limits<T>::min(),
                               std::numeric_limits<T>::max()));
}

// What summary.csv and the sweep report index by: values for every axis, and each case a plain
// name (a directory of DIR/cases/) with a level of every axis within its values.
void check_plan(const SweepResults& r, const fs::path& file) {
  for (const SweepAxis& a : r.axes) {
    if (a.labels.empty() || (!a.numeric.empty() && a.numeric.size() != a.labels.size())) {
      throw InputError(fmt::format("{}: axis '{}': {} labels and {} numeric values", file.string(),
                                   a.key, a.labels.size(), a.numeric.size()));
    }
  }
  for (const SweepCaseResult& c : r.cases) {
    if (c.id.empty() || c.id == "." || c.id == ".." || c.id.find_first_of("/\\") != c.id.npos)
      throw InputError(fmt::format("{}: case id '{}' is not a plain name", file.string(), c.id));
    if (c.levels.size() != r.axes.size()) {
      throw InputError(fmt::format("{}: case {}: {} levels for {} axes", file.string(), c.id,
                                   c.levels.size(), r.axes.size()));
    }
    for (size_t i = 0; i < c.levels.size(); ++i) {
      if (c.levels[i] < 0 || static_cast<size_t>(c.levels[i]) >= r.axes[i].labels.size()) {
        throw InputError(fmt::format("{}: case {}: level {} of axis '{}' (values 0..{})",
                                     file.string(), c.id, c.levels[i], r.axes[i].key,
                                     r.axes[i].labels.size() - 1));
      }
    }
  }
}

}  // namespace

std::string_view to_string(CaseStatus status) {
  for (const auto& [s, name] : kStatusNames) {
    if (s == status) return name;
  }
  return "?";  // unreachable: every enumerator is in the table
}

CaseStatus parse_case_status(std::string_view text, const std::string& where) {
  for (const auto& [s, name] : kStatusNames) {
    if (name == text) return s;
  }
  throw InputError(
      fmt::format("{}: unknown case status '{}' (known: ok, failed, missing)", where, text));
}

double SweepResults::metric(const SweepCaseResult& c, const std::string& key) const {
  for (const auto& [k, v] : c.metrics) {
    if (k == key) return v;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

int SweepResults::count(CaseStatus s) const {
  return static_cast<int>(
      std::count_if(cases.begin(), cases.end(), [s](const auto& c) { return c.status == s; }));
}

SweepResults collect_sweep(const fs::path& dir) {
  const fs::path file = dir / "plan.json";
  if (!fs::exists(file)) {
    throw InputError(fmt::format("{}: no plan.json (not a sweep directory)", dir.string()));
  }
  SweepResults r;
  try {
    const json j = json::parse(read_text(file));
    r.name = j.at("name").get<std::string>();
    r.repeat = integer_of<int>(j.at("repeat"), file, "repeat");
    for (const json& a : j.at("axes")) {
      SweepAxis ax;
      ax.key = a.at("key").get<std::string>();
      ax.line = integer_of<int>(a.at("line"), file, "line");
      ax.labels = a.at("labels").get<std::vector<std::string>>();
      ax.numeric = a.at("numeric").get<std::vector<double>>();
      r.axes.push_back(std::move(ax));
    }
    for (const json& cj : j.at("cases")) {
      SweepCaseResult c;
      c.id = cj.at("id").get<std::string>();
      for (const json& level : cj.at("levels").get_ref<const json::array_t&>())
        c.levels.push_back(integer_of<int>(level, file, "levels"));
      c.repeat = integer_of<int>(cj.at("repeat"), file, "repeat");
      c.seed = integer_of<uint64_t>(cj.at("seed"), file, "seed");
      r.cases.push_back(std::move(c));
    }
  } catch (const json::exception& e) {
    // not JSON, or not of a plan's shape (a key missing, a value of another type)
    throw InputError(fmt::format("{}: not a sweep plan ({})", file.string(), e.what()));
  }
  check_plan(r, file);
  for (SweepCaseResult& c : r.cases)
    read_case(dir, c, r.metric_keys);
  return r;
}

void write_summary_csv(const SweepResults& r, const fs::path& file) {
  std::string out = "id,status,repeat,seed";
  for (const SweepAxis& a : r.axes) {
    out += ',';
    out += csv_field(a.key);
  }
  for (const std::string& k : r.metric_keys) {
    out += ',';
    out += csv_field(k);
  }
  out += ",error\n";
  for (const SweepCaseResult& c : r.cases) {
    out += fmt::format("{},{},{},{}", c.id, to_string(c.status), c.repeat, c.seed);
    for (size_t i = 0; i < r.axes.size(); ++i) {
      out += ',';
      out += csv_field(r.axes[i].labels.at(static_cast<size_t>(c.levels.at(i))));
    }
    for (const std::string& k : r.metric_keys) {
      const double v = r.metric(c, k);
      out += std::isfinite(v) ? fmt::format(",{}", v) : std::string(",");
    }
    out += ',';
    out += csv_field(c.error);
    out += '\n';
  }
  detail::write_text_atomic(file, out);
}

}  // namespace iceload::scenarios
