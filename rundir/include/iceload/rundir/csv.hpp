// The run directory's CSV format: `#` comment lines, one header line of names, then numbers.
// Columns are found by name; `t` (when required) must be strictly increasing. What spreadsheets
// write is read as the plain file where it is harmless (a UTF-8 byte-order mark, CRLF line
// endings) and refused naming the quirk where it is not (a `;` or tab separator, quoted fields, a
// decimal comma, UTF-16, CR-only line endings). Reading streams one
// row at a time so memory stays flat in log length; writing goes to a temporary file that is
// renamed into place on commit() (rundir/atomic.hpp), so a failed run leaves no half-written
// output. In namespace iceload (not iceload::rundir): every module reads and writes through it.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <istream>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "iceload/rundir/atomic.hpp"

namespace iceload {

struct CsvOptions {
  bool check_time = true;  // column "t" must exist and increase strictly
  bool allow_nan = false;  // NaN and ±inf are errors unless allowed
};

class CsvReader {
 public:
  // Opens `file` and locates `columns` (in this order) in its header; throws InputError naming
  // the file and the missing column.
  CsvReader(const std::filesystem::path& file, std::vector<std::string> columns,
            CsvOptions options = {});
  // The same from a stream already open (e.g. a std::istringstream), `name` standing for the file
  // in messages.
  CsvReader(std::unique_ptr<std::istream> in, std::filesystem::path name,
            std::vector<std::string> columns, CsvOptions options = {});

  // Reads the next data row into values(); false at end of file. Throws InputError naming
  // file, line and column on a malformed number, NaN, a short row or non-increasing time.
  bool next();
  double value(size_t i) const { return values_[i]; }
  std::span<const double> values() const { return values_; }
  double time() const { return values_[time_index_]; }
  int line() const { return line_no_; }
  // Bytes consumed so far (for progress reporting).
  double bytes_read() const {
    return static_cast<double>(base_ + stream_bytes_ - (chunk_end_ - chunk_at_));
  }
  const std::filesystem::path& path() const { return path_; }
  const std::vector<std::string>& columns() const { return names_; }

 private:
  std::filesystem::path path_;
  std::unique_ptr<std::istream> in_;
  CsvOptions options_;
  std::vector<std::string> names_;
  std::vector<int> field_of_;  // field index of each requested column
  // The requested columns of each field: first_column_[f], then next_column_[c] (−1: none).
  std::vector<int> first_column_, next_column_;
  std::vector<double> values_;
  size_t time_index_ = 0;
  int line_no_ = 0;
  int header_fields_ = 0;
  double last_t_ = 0.0;
  bool have_row_ = false;
  std::string line_;  // the header's
  // The rows' text, read from the stream in large chunks and split in place.
  bool read_line(std::string_view& line);
  std::vector<char> chunk_;
  size_t chunk_at_ = 0, chunk_end_ = 0;
  std::uint64_t base_ = 0, stream_bytes_ = 0;  // the header's bytes; the chunks' so far
};

// A CsvReader on a thread of its own, a few blocks of rows ahead of its caller: the same rows in
// the same order, and an InputError of the reader raised when the caller reaches the row where
// it arose (so a malformed line stops the caller at the same place as the plain reader). For the
// large files (the IMUs'), whose parsing then runs beside the caller's work.
class CsvPrefetcher {
 public:
  explicit CsvPrefetcher(CsvReader reader);  // the header already read by the reader
  ~CsvPrefetcher();
  CsvPrefetcher(const CsvPrefetcher&) = delete;
  CsvPrefetcher& operator=(const CsvPrefetcher&) = delete;

  bool next();
  std::span<const double> values() const;
  double value(size_t i) const { return values()[i]; }
  double time() const;
  int line() const;
  double bytes_read() const;  // at the end of the block of the row last returned
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Shared;
  struct Block;
  std::filesystem::path path_;
  std::unique_ptr<Shared> shared_;
  std::unique_ptr<Block> block_;  // the block being read
  size_t row_ = 0;
  bool started_ = false;
};

// The column names of a CSV file's header (InputError when the file cannot be read, has no
// header or a spreadsheet's quirk in it), and the same from a stream named `name` in messages.
std::vector<std::string> csv_header(const std::filesystem::path& file);
std::vector<std::string> csv_header(std::istream& in, const std::filesystem::path& name);

// The text CsvWriter writes for a number: the shortest digits that read back to the same double,
// laid out as fmt's "{}" (fixed for exponents in [−4, 16), else d.ddde±XX; "nan", "inf"): at most
// 24 characters at `out` (24 bytes are written: the text, then filler); returns its end. fmt's own
// formatting, without its general machinery (a third of the cost of a large CSV): the same text
// (tests/rundir/test_csv_threads.cpp).
char* format_shortest(double v, char* out);

struct CsvWriterOptions {
  // Format and write the rows on a thread of the writer's own, blocks of rows handed over by
  // row() (at most a few blocks held: memory stays bounded): the numbers' text, most of the
  // cost of a large CSV, is then made beside the caller's work. The file is the same.
  bool background = false;
};

class CsvWriter {
 public:
  // Writes to `file`.tmp; commit() renames it to `file`. Destroying an uncommitted writer
  // removes the temporary. Each line of `comment` becomes a `#` line before the header.
  CsvWriter(const std::filesystem::path& file, const std::vector<std::string>& columns,
            const std::string& comment = "", CsvWriterOptions options = {});
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void row(std::span<const double> values);
  void flush();  // the rows so far onto the temporary (a live run's reader may follow it)
  void commit();
  size_t columns() const { return n_columns_; }

 private:
  struct RowFormatter;
  struct Background;
  rundir::AtomicFile file_;
  size_t n_columns_ = 0;
  std::string buffer_;
  std::unique_ptr<RowFormatter> formatter_;
  std::unique_ptr<Background> background_;
};

}  // namespace iceload
