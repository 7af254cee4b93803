// The estimate as a binary table (`iceload estimate -o FILE.npy`): NumPy's .npy format, version
// 1.0 (numpy.lib.format, "NEP 1"), one record per row whose fields are the CSV's columns, all
// little-endian float64. `numpy.load(FILE)` gives a structured array (`a["ice_X"]`;
// `pandas.DataFrame(a)`), `numpy.load(FILE, mmap_mode="r")` maps a log of days without reading
// it. The bytes are the doubles themselves: no formatting on the way out, none on the way in.
//
// Layout: the magic "\x93NUMPY", version 1.0, a little-endian uint16 header length, the header —
// a Python dict literal {'descr': [('t', '<f8'), ...], 'fortran_order': False, 'shape': (N,), }
// padded with spaces and ended by '\n' so that the data start at a multiple of 64 bytes — then
// N × columns doubles, row-major.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "iceload/rundir/atomic.hpp"

namespace iceload::rundir {

// The header of a table of `rows` rows with these columns (names of letters, digits and '_'),
// padded for `rows` up to 20 digits so that it can be rewritten in place.
std::string npy_header(const std::vector<std::string>& columns, std::uint64_t rows);

// Writes to `file`.tmp; commit() writes the row count into the header and renames the file into
// place. Destroying an uncommitted writer removes the temporary (AtomicFile).
class NpyWriter {
 public:
  NpyWriter(const std::filesystem::path& file, const std::vector<std::string>& columns);
  NpyWriter(const NpyWriter&) = delete;
  NpyWriter& operator=(const NpyWriter&) = delete;

  void row(std::span<const double> values);  // values.size() == columns
  void commit();
  std::uint64_t rows() const { return rows_; }

 private:
  std::vector<char> buffer_;  // the stream's buffer: declared first, it outlives the stream
  AtomicFile file_;
  std::vector<std::string> columns_;
  std::uint64_t rows_ = 0;
};

// A table NpyWriter wrote (or any .npy of one record of '<f8' fields per row, version 1–3), read
// whole: its column names and values. InputError "FILE: ..." naming what is wrong (not .npy, a
// field that is not '<f8', Fortran order, a shape or size that does not match).
struct NpyTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};
NpyTable read_npy_table(const std::filesystem::path& file);

}  // namespace iceload::rundir
