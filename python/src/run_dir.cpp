// read_run: a run directory's tables (README, "The run directory") as numpy arrays, read by the
// project's own CSV reader so that its rules are those of every other reader of the run.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <utility>

#include "bindings.hpp"
#include "iceload/estimator/vessel.hpp"
#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/npy.hpp"
#include "iceload/rundir/utc.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace iceload::python {

Columns read_columns(const fs::path& file) {
  if (!fs::exists(file)) throw InputError(fmt::format("{}: file not found", file.string()));
  if (file.extension() == ".npy") {  // the binary estimate table (rundir/npy.hpp)
    rundir::NpyTable t = rundir::read_npy_table(file);
    return Columns{std::move(t.names), std::move(t.columns)};
  }
  CsvOptions options;
  options.allow_nan = true;
  CsvReader reader(file, csv_header(file), options);
  Columns table;
  table.names = reader.columns();
  table.values.resize(table.names.size());
  while (reader.next()) {
    for (size_t i = 0; i < table.names.size(); ++i)
      table.values[i].push_back(reader.value(i));
  }
  return table;
}

namespace {

// One vector as a numpy array that owns it.
py::array_t<double> to_array(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(),
                             free_when_done);
}

// The run's clock in UTC: a `utc` column (Unix s) after `t`, unless the table has one.
void add_utc(Columns& table, double utc_start) {
  if (std::find(table.names.begin(), table.names.end(), "utc") != table.names.end()) return;
  // `t` is there: the reader requires it
  const auto t = std::find(table.names.begin(), table.names.end(), "t") - table.names.begin();
  std::vector<double> utc = table.values[static_cast<size_t>(t)];
  for (double& x : utc)
    x = utc_start + x;  // as estimate_row computes estimate.csv's utc
  table.names.insert(table.names.begin() + t + 1, "utc");
  table.values.insert(table.values.begin() + t + 1, std::move(utc));
}

struct RunTables {
  std::vector<std::pair<std::string, fs::path>> files;  // name → file, in reading order
  std::vector<Columns> tables;
  std::optional<double> utc_start;
};

// The sensor streams vessel.toml names (required as the estimator requires them), the speed
// log when there is one, truth/*.csv and estimate.csv when present.
RunTables read_run_tables(const fs::path& dir) {
  if (!fs::is_directory(dir))
    throw InputError(fmt::format("{}: not a run directory", dir.string()));
  const fs::path vessel_file = dir / rundir::kVesselFile;
  if (!fs::exists(vessel_file))
    throw InputError(fmt::format("{}: file not found", vessel_file.string()));
  const VesselParams vessel = parse_vessel_toml(vessel_file);
  RunTables run;
  for (size_t k = 0; k < vessel.imus.size(); ++k)
    run.files.emplace_back(fmt::format("imu{}", k + 1), dir / vessel.imus[k].file);
  run.files.emplace_back("gnss", dir / rundir::kGnssFile);
  run.files.emplace_back("heading", dir / rundir::kHeadingFile);
  run.files.emplace_back("wind", dir / rundir::kWindFile);
  run.files.emplace_back("propulsion", dir / rundir::kPropulsionFile);
  const fs::path speed_log =
      dir / (vessel.speed_log.present ? vessel.speed_log.file : fs::path(rundir::kSpeedLogFile));
  if (vessel.speed_log.present || fs::exists(speed_log))
    run.files.emplace_back("speed_log", speed_log);
  // truth/*.csv by name, in order
  std::vector<fs::path> truth;
  if (fs::is_directory(dir / rundir::kTruthDir)) {
    for (const fs::directory_entry& e : fs::directory_iterator(dir / rundir::kTruthDir)) {
      if (e.is_regular_file() && e.path().extension() == ".csv") truth.push_back(e.path());
    }
  }
  std::sort(truth.begin(), truth.end());
  for (const fs::path& p : truth)
    run.files.emplace_back(fmt::format("truth/{}", p.stem().string()), p);
  if (fs::exists(dir / rundir::kEstimateFile))
    run.files.emplace_back("estimate", dir / rundir::kEstimateFile);

  run.utc_start = rundir::read_utc_start(dir / rundir::kUtcStartFile);
  for (const auto& [name, file] : run.files) {
    run.tables.push_back(read_columns(file));
    if (run.utc_start) add_utc(run.tables.back(), *run.utc_start);
  }
  return run;
}

}  // namespace

py::dict to_dict(Columns&& table) {
  py::dict d;
  for (size_t i = 0; i < table.names.size(); ++i)
    d[py::str(table.names[i])] = to_array(std::move(table.values[i]));
  return d;
}

void bind_run_dir(py::module_& m) {
  m.def(
      "read_run",
      [](const std::string& dir) {
        RunTables run;
        {
          py::gil_scoped_release unlocked;  // the files are read without the interpreter
          run = read_run_tables(dir);
        }
        py::dict tables, files;
        for (size_t i = 0; i < run.files.size(); ++i) {
          const py::str name(run.files[i].first);
          tables[name] = to_dict(std::move(run.tables[i]));
          files[name] = run.files[i].second.string();
        }
        py::dict out;
        out["tables"] = tables;
        out["files"] = files;
        out["utc_start"] = run.utc_start ? py::object(py::float_(*run.utc_start)) : py::none();
        return out;
      },
      py::arg("dir"),
      "The run directory's tables: {'tables': {name: {column: array}}, 'files': {name: path}, "
      "'utc_start': float or None}");
  m.def(
      "read_csv",
      [](const std::string& file) {
        Columns table;
        {
          py::gil_scoped_release unlocked;
          table = read_columns(file);
        }
        return to_dict(std::move(table));
      },
      py::arg("file"), "One CSV table of the run directory: {column: array}");
}

}  // namespace iceload::python
