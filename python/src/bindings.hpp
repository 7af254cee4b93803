// The extension module iceload._iceload (docs/python.md), one file a part: run_dir.cpp (a run
// directory's tables as numpy arrays), estimate.cpp (the offline estimate and the streaming
// Estimator), testbed.cpp (simulate, score, run). The pure-Python package iceload wraps it.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <filesystem>
#include <string>
#include <vector>

namespace iceload::python {

void bind_run_dir(pybind11::module_& m);
void bind_estimate(pybind11::module_& m);
void bind_testbed(pybind11::module_& m);

// A whole CSV table of the run directory, every column of its header, as the project's reader
// reads it (CsvReader: BOM, CRLF, the spreadsheets' quirks refused naming file:line; `t`
// strictly increasing; NaN allowed, as the aided pipeline's reader allows it).
struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // one per name
};
Columns read_columns(const std::filesystem::path& file);

// Column name → 1-D float64 array, in the table's order (the vectors are moved, not copied).
pybind11::dict to_dict(Columns&& table);

}  // namespace iceload::python
