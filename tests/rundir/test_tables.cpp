// Every table of the run directory round-trips through CsvWriter and read_table by the layout's
// column names, and a missing column is an error naming the file and the column.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/table.hpp"
#include "rundir/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace iceload;

namespace {

// Three rows of awkward values for `columns` (t strictly increasing).
std::vector<std::vector<double>> rows_for(size_t columns) {
  std::vector<std::vector<double>> rows;
  for (int r = 0; r < 3; ++r) {
    std::vector<double> row{0.01 * r + 1e-9};
    for (size_t c = 1; c < columns; ++c)
      row.push_back(std::pow(-1.0, double(c)) * (1.0 / 3.0 + double(c)) * std::pow(10.0, r * 7));
    rows.push_back(row);
  }
  return rows;
}

void round_trip(const fs::path& file, const std::vector<std::string>& columns) {
  const auto rows = rows_for(columns.size());
  {
    fs::create_directories(file.parent_path());
    CsvWriter w(file, columns, "round trip");
    for (const auto& r : rows)
      w.row(r);
    w.commit();
  }
  const rundir::Table t = rundir::read_table(file, columns);
  ASSERT_EQ(t.rows(), rows.size()) << file;
  EXPECT_EQ(t.names, columns);
  for (size_t c = 0; c < columns.size(); ++c) {
    const std::vector<double>& col = t.at(columns[c]);
    for (size_t r = 0; r < rows.size(); ++r)
      EXPECT_EQ(col[r], rows[r][c]) << file << " " << columns[c];  // lossless
  }
}

}  // namespace

TEST(Tables, EveryTableRoundTrips) {
  const test::TempDir dir("tables");
  const fs::path& d = dir.path();
  round_trip(d / rundir::imu_file(1), rundir::imu_columns());
  round_trip(d / rundir::kGnssFile, rundir::gnss_columns());
  round_trip(d / rundir::kHeadingFile, rundir::heading_columns());
  round_trip(d / rundir::kWindFile, rundir::wind_columns());
  round_trip(d / rundir::kPropulsionFile, rundir::propulsion_columns());
  round_trip(d / rundir::kSpeedLogFile, rundir::speed_log_columns());
  round_trip(d / rundir::kTruthMotionFile, rundir::truth_motion_columns());
  round_trip(d / rundir::kTruthLoadsFile, rundir::truth_load_columns());
  round_trip(d / rundir::kEstimateFile,
             rundir::estimate_columns({true, true, false, true, false, true}, true));
}

TEST(Tables, OptionalColumnsAreReadWhenPresentAndTimeComesFirst) {
  const test::TempDir dir("tables_optional");
  const fs::path file = dir.path() / "x.csv";
  {
    CsvWriter w(file, {"a", "t", "b"});
    w.row(std::vector<double>{1, 0, 2});
    w.row(std::vector<double>{3, 1, 4});
    w.commit();
  }
  const rundir::Table t = rundir::read_table(file, {"b"}, {"a", "missing"});
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "b", "a"}));
  EXPECT_EQ(t.at("a")[1], 3.0);
  EXPECT_EQ(t.find("missing"), nullptr);
}

TEST(Tables, EachLineOfTheCommentIsACommentLine) {
  const test::TempDir dir("tables_comment");
  const fs::path file = dir.path() / "x.csv";
  {
    CsvWriter w(file, {"t", "a"}, "iceload simulate, seed 1\nfault injected: x");
    w.row(std::vector<double>{0, 1});
    w.commit();
  }
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "# iceload simulate, seed 1\n# fault injected: x\nt,a\n0,1\n");
  EXPECT_EQ(rundir::read_table(file, {"a"}).at("a")[0], 1.0);
}

TEST(Tables, MissingColumnsNameTheFileAndTheColumn) {
  const test::TempDir dir("tables_missing");
  const fs::path file = dir.path() / "gnss.csv";
  {
    CsvWriter w(file, {"t", "lat", "lon"});
    w.row(std::vector<double>{0, 1, 2});
    w.commit();
  }
  try {
    rundir::read_table(file, rundir::gnss_columns());
    FAIL() << "no error";
  } catch (const InputError& e) {
    // CsvReader's message, unchanged by the move: file:line, the column, the header.
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":1: missing column 'alt' (header has: t,lat,lon)");
  }
  const rundir::Table t = rundir::read_table(file, {"t", "lat"});
  try {
    t.at("alt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": missing column 'alt'");
  }
  try {
    rundir::read_table(dir.path() / "none.csv", {"t"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir.path() / "none.csv").string() + ": file not found");
  }
}

TEST(Tables, CsvReaderMessagesAreKept) {
  const test::TempDir dir("tables_messages");
  const fs::path file = dir.path() / "x.csv";
  { std::ofstream(file) << "# c\nt,a\n0,1\n0,2\n"; }
  try {
    rundir::read_table(file, {"t", "a"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":4: column 't': time 0 does not increase (previous 0)");
  }
  { std::ofstream(file) << "t,a\n0,x\n"; }
  try {
    rundir::read_table(file, {"t", "a"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ":2: column 'a': 'x' is not a number");
  }
}
