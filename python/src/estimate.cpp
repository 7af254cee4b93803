// estimate: the offline estimate of a run directory, through the library function that
// `iceload estimate` calls (estimate_run_directory), its CSV read back, so that the numbers are
// those of the command's estimate.csv bit for bit. Estimator: the streaming seam, one sample at
// a time in the run directory's units, each converted by run_log's one conversion of a row.
#include <fmt/format.h>
#include <pybind11/stl.h>
#include <stdlib.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>

#include "bindings.hpp"
#include "iceload/estimator/pipeline.hpp"
#include "iceload/estimator/run_log.hpp"
#include "iceload/estimator/vessel.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace iceload::python {

namespace {

using Events = std::vector<std::pair<double, std::string>>;

// The options file or the options TOML text (the Python side tells which), or the defaults.
PipelineOptions options_of(const std::optional<std::string>& file,
                           const std::optional<std::string>& text) {
  if (file) return parse_pipeline_options(*file);
  if (text) return parse_pipeline_options_text(*text, "<options>");
  return PipelineOptions{};
}

VesselParams vessel_of(const fs::path& file) {
  if (!fs::exists(file)) throw InputError(fmt::format("{}: file not found", file.string()));
  return parse_vessel_toml(file);
}

// A directory of our own under the system's temporary directory, removed with what it holds.
class TempDir {
 public:
  TempDir() {
    std::string name = (fs::temp_directory_path() / "iceload-python-XXXXXX").string();
    if (!mkdtemp(name.data())) throw std::runtime_error(fmt::format("{}: cannot create", name));
    path_ = name;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct EstimateArgs {
  std::vector<std::string> run_dirs;  // one, or several of consecutive logs read as one
  std::string pipeline;
  bool smooth = false;
  std::optional<std::string> options_file, options_text, output, vessel_file;
};

// `iceload estimate RUN_DIR... --pipeline P [--smooth] [--options F] [--vessel V] [-o OUT]`, its
// output read back.
std::pair<Columns, Events> estimate(const EstimateArgs& a) {
  const std::vector<fs::path> run_dirs(a.run_dirs.begin(), a.run_dirs.end());
  if (run_dirs.empty()) throw InputError("estimate: no run directory given");
  for (const fs::path& dir : run_dirs) {
    if (!fs::is_directory(dir))
      throw InputError(fmt::format("{}: not a run directory", dir.string()));
  }
  const VesselParams vessel =
      vessel_of(a.vessel_file ? fs::path(*a.vessel_file) : run_dirs[0] / rundir::kVesselFile);
  EstimateRequest request;
  request.pipeline = pipeline_kind(a.pipeline, "pipeline");
  request.options = options_of(a.options_file, a.options_text);
  request.smooth = a.smooth;
  Events events;
  request.on_event = [&](double t, const std::string& message) { events.emplace_back(t, message); };
  std::optional<TempDir> temp;
  if (!a.output) temp.emplace();
  const fs::path out = a.output ? fs::path(*a.output) : temp->path() / rundir::kEstimateNpyFile;
  estimate_run_directory(run_dirs, vessel, request, out);
  return {read_columns(out), std::move(events)};
}

py::list to_list(Events&& events) {
  py::list out;
  for (auto& [t, message] : events)
    out.append(py::make_tuple(t, std::move(message)));
  events.clear();
  return out;
}

// The streaming estimator: samples in, one estimate.csv row per IMU epoch out, through
// make_pipeline (the ingestion guard), as `iceload estimate` and `iceload live` run it.
class StreamingEstimator {
 public:
  StreamingEstimator(const std::string& vessel_file, const std::string& pipeline,
                     const std::optional<std::string>& options_file,
                     const std::optional<std::string>& options_text,
                     std::optional<double> utc_start)
      : vessel_(vessel_of(vessel_file)),
        pipeline_(make_pipeline(pipeline_kind(pipeline, "pipeline"), vessel_,
                                options_of(options_file, options_text))) {
    pipeline_->set_event_sink(
        [this](double t, const std::string& message) { events_.emplace_back(t, message); });
    layout_.dofs = pipeline_->estimated_dofs();
    layout_.uncertainty = pipeline_->reports_uncertainty();
    if (utc_start) layout_.utc_start = *utc_start;
    columns_ = estimate_columns(layout_);
    for (const std::string& c : columns_)
      keys_.emplace_back(c);
    epoch_.count = static_cast<int>(vessel_.imus.size());
  }
  StreamingEstimator(const StreamingEstimator&) = delete;
  StreamingEstimator& operator=(const StreamingEstimator&) = delete;

  // gnss.csv's row: t, lat, lon, alt, fix_quality (−1: not logged), hdop (NaN: not logged).
  void gnss(double t, double lat_deg, double lon_deg, double alt, double fix_quality, double hdop) {
    const std::array<double, 6> v = {t, lat_deg, lon_deg, alt, fix_quality, hdop};
    pipeline_->on_gnss(gnss_fix_of_row(v, fix_quality == -1.0 ? -1 : 4, 5));
  }
  void heading(double t, double heading_deg) {
    pipeline_->on_heading(heading_of_row(std::array<double, 2>{t, heading_deg}));
  }
  void wind(double t, double speed, double angle_deg) {
    pipeline_->on_wind(wind_of_row(std::array<double, 3>{t, speed, angle_deg}));
  }
  void propulsion(double t, double rpm_port, double rpm_stbd, double pd_port, double pd_stbd,
                  double rudder_port_deg, double rudder_stbd_deg) {
    pipeline_->on_propulsion(propulsion_of_row(std::array<double, 7>{
        t, rpm_port, rpm_stbd, pd_port, pd_stbd, rudder_port_deg, rudder_stbd_deg}));
  }
  void speed_log(double t, double along, double across) {
    pipeline_->on_speed_log(speed_log_of_row(std::array<double, 3>{t, along, across}));
  }

  // One IMU epoch: f and omega (n_imus, 3) in each IMU's own axes; the row, or None.
  py::object imu(double t, const py::array_t<double, py::array::c_style | py::array::forcecast>& f,
                 const py::array_t<double, py::array::c_style | py::array::forcecast>& omega,
                 const std::optional<std::vector<bool>>& valid) {
    const auto n = static_cast<py::ssize_t>(epoch_.count);
    for (const auto* a : {&f, &omega}) {
      if (a->ndim() != 2 || a->shape(0) != n || a->shape(1) != 3) {
        throw py::value_error(fmt::format("imu: {} must have shape ({}, 3), one row per IMU",
                                          a == &f ? "f" : "omega", n));
      }
    }
    if (valid && valid->size() != static_cast<size_t>(n))
      throw py::value_error(fmt::format("imu: valid must have {} entries, one per IMU", n));
    const auto fv = f.unchecked<2>();
    const auto wv = omega.unchecked<2>();
    epoch_.t = t;
    for (py::ssize_t k = 0; k < n; ++k) {
      ImuSample& s = epoch_.imu[static_cast<size_t>(k)];
      s.f_s = Vec3(fv(k, 0), fv(k, 1), fv(k, 2));
      s.omega_s = Vec3(wv(k, 0), wv(k, 1), wv(k, 2));
      epoch_.valid[static_cast<size_t>(k)] = !valid || (*valid)[static_cast<size_t>(k)];
    }
    if (!pipeline_->on_imu(epoch_, estimate_)) return py::none();
    estimate_row(estimate_, layout_, row_);
    py::dict out;
    for (size_t i = 0; i < row_.size(); ++i)
      out[keys_[i]] = row_[i];
    return out;
  }

  const std::vector<std::string>& columns() const { return columns_; }
  std::string pipeline() const { return std::string(pipeline_->name()); }
  int imu_count() const { return epoch_.count; }
  // The pipeline's events since the last call: [(t, message)].
  py::list events() { return to_list(std::move(events_)); }
  // The end of the stream: the health summary as events (as at the end of `iceload estimate`).
  py::list finish() {
    pipeline_->report_health();
    return events();
  }

 private:
  VesselParams vessel_;
  std::unique_ptr<Pipeline> pipeline_;
  EstimateLayout layout_;
  std::vector<std::string> columns_;
  std::vector<py::str> keys_;
  ImuEpoch epoch_;
  Estimate estimate_;
  std::vector<double> row_;
  Events events_;
};

}  // namespace

void bind_estimate(py::module_& m) {
  m.def(
      "estimate",
      [](std::vector<std::string> run_dirs, std::string pipeline, bool smooth,
         std::optional<std::string> options_file, std::optional<std::string> options_text,
         std::optional<std::string> output, std::optional<std::string> vessel_file) {
        const EstimateArgs a{.run_dirs = std::move(run_dirs),
                             .pipeline = std::move(pipeline),
                             .smooth = smooth,
                             .options_file = std::move(options_file),
                             .options_text = std::move(options_text),
                             .output = std::move(output),
                             .vessel_file = std::move(vessel_file)};
        std::pair<Columns, Events> result;
        {
          py::gil_scoped_release unlocked;  // the whole log, without the interpreter
          result = estimate(a);
        }
        return py::make_tuple(to_dict(std::move(result.first)), to_list(std::move(result.second)));
      },
      py::arg("run_dirs"), py::arg("pipeline"), py::arg("smooth"), py::arg("options_file"),
      py::arg("options_text"), py::arg("output"), py::arg("vessel"),
      "(columns, events) of `iceload estimate` with these arguments");

  py::class_<StreamingEstimator>(m, "Estimator")
      .def(py::init<const std::string&, const std::string&, const std::optional<std::string>&,
                    const std::optional<std::string>&, std::optional<double>>(),
           py::arg("vessel"), py::arg("pipeline"), py::arg("options_file"), py::arg("options_text"),
           py::arg("utc_start"))
      .def("gnss", &StreamingEstimator::gnss, py::arg("t"), py::arg("lat_deg"), py::arg("lon_deg"),
           py::arg("alt"), py::arg("fix_quality") = -1.0,
           py::arg("hdop") = std::numeric_limits<double>::quiet_NaN())
      .def("heading", &StreamingEstimator::heading, py::arg("t"), py::arg("heading_deg"))
      .def("wind", &StreamingEstimator::wind, py::arg("t"), py::arg("speed"), py::arg("angle_deg"))
      .def("propulsion", &StreamingEstimator::propulsion, py::arg("t"), py::arg("rpm_port"),
           py::arg("rpm_stbd"), py::arg("pd_port"), py::arg("pd_stbd"), py::arg("rudder_port_deg"),
           py::arg("rudder_stbd_deg"))
      .def("speed_log", &StreamingEstimator::speed_log, py::arg("t"), py::arg("along"),
           py::arg("across"))
      .def("imu", &StreamingEstimator::imu, py::arg("t"), py::arg("f"), py::arg("omega"),
           py::arg("valid") = py::none())
      .def_property_readonly("columns", &StreamingEstimator::columns)
      .def_property_readonly("pipeline", &StreamingEstimator::pipeline)
      .def_property_readonly("imu_count", &StreamingEstimator::imu_count)
      .def("events", &StreamingEstimator::events)
      .def("finish", &StreamingEstimator::finish);
}

}  // namespace iceload::python
