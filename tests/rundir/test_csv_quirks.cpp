// What spreadsheets write: a UTF-8 byte-order mark and CRLF line endings are read exactly as the
// plain file; a `;` or tab separator, quoted fields, decimal commas, UTF-16 and CR-only line
// endings are refused with a message naming the file, the line and the quirk.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/table.hpp"
#include "rundir/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace iceload;

namespace {

const std::string kPlain = "# made by a spreadsheet\nt,fx,fy\n0,1.5,-2\n0.01,0.25,3e2\n";

// `text` with every "\n" made "\r\n".
std::string crlf(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

fs::path write(const test::TempDir& dir, const std::string& text) {
  const fs::path file = dir.path() / "file.csv";
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

// Every row of columns t, fx, fy read from `file`, and its header.
struct Read {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> lines;
  bool operator==(const Read&) const = default;
};
Read read(const fs::path& file) {
  Read r;
  r.header = csv_header(file);
  CsvReader reader(file, {"t", "fx", "fy"});
  while (reader.next()) {
    r.rows.emplace_back(reader.values().begin(), reader.values().end());
    r.lines.push_back(reader.line());
  }
  return r;
}

// The InputError message of reading `text` whole (header and rows), or "" when it reads.
std::string error_of(const test::TempDir& dir, const std::string& text) {
  try {
    read(write(dir, text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CsvQuirks, ByteOrderMarkAndCrlfReadAsThePlainFile) {
  const test::TempDir dir("csv_accepted");
  const Read plain = read(write(dir, kPlain));
  ASSERT_EQ(plain.rows.size(), 2u);
  EXPECT_EQ(plain.header, (std::vector<std::string>{"t", "fx", "fy"}));
  EXPECT_EQ(plain.rows[1], (std::vector<double>{0.01, 0.25, 300.0}));
  EXPECT_EQ(plain.lines, (std::vector<int>{3, 4}));
  EXPECT_EQ(read(write(dir, "\xEF\xBB\xBF" + kPlain)), plain) << "BOM";
  EXPECT_EQ(read(write(dir, crlf(kPlain))), plain) << "CRLF";
  EXPECT_EQ(read(write(dir, "\xEF\xBB\xBF" + crlf(kPlain))), plain) << "BOM + CRLF";
  // A BOM before the header itself (no comment line), and on a table read whole.
  const fs::path file = write(dir, "\xEF\xBB\xBFt,fx,fy\r\n0,1,2\r\n");
  const rundir::Table t = rundir::read_table(file, {"t", "fy"}, {"fx"});
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "fy", "fx"}));
  EXPECT_EQ(t.at("fy"), (std::vector<double>{2.0}));
}

TEST(CsvQuirks, InMemoryReaderReadsAsTheFile) {
  const test::TempDir dir("csv_memory");
  const fs::path file = write(dir, "\xEF\xBB\xBF" + crlf(kPlain));
  CsvReader reader(std::make_unique<std::istringstream>("\xEF\xBB\xBF" + crlf(kPlain)), file,
                   {"t", "fx", "fy"});
  Read r;
  std::istringstream header_text(kPlain);
  r.header = csv_header(header_text, file);
  while (reader.next()) {
    r.rows.emplace_back(reader.values().begin(), reader.values().end());
    r.lines.push_back(reader.line());
  }
  EXPECT_EQ(r, read(file));
}

TEST(CsvQuirks, SemicolonSeparatorIsRefusedNamingIt) {
  const test::TempDir dir("csv_semicolon");
  const std::string file = (dir.path() / "file.csv").string();
  EXPECT_EQ(error_of(dir, "t;fx;fy\n0;1,5;2\n"),
            file + ":1: the separator is ';' — iceload reads comma-separated files");
  // Under a comma header, in a data row.
  EXPECT_EQ(error_of(dir, "t,fx,fy\n0,1,2\n0.01;1;2\n"),
            file + ":3: the separator is ';' — iceload reads comma-separated files");
}

TEST(CsvQuirks, TabSeparatorIsRefusedNamingIt) {
  const test::TempDir dir("csv_tab");
  const std::string file = (dir.path() / "file.csv").string();
  EXPECT_EQ(error_of(dir, "# c\nt\tfx\tfy\n0\t1\t2\n"),
            file + ":2: the separator is a tab — iceload reads comma-separated files");
  EXPECT_EQ(error_of(dir, "t,fx,fy\n0\t1\t2\n"),
            file + ":2: the separator is a tab — iceload reads comma-separated files");
  // Tabs beside commas are white space, as before.
  EXPECT_EQ(error_of(dir, "t,\tfx,\tfy\n0,\t1,\t2\n"), "");
}

TEST(CsvQuirks, QuotedFieldsAreRefusedNamingThem) {
  const test::TempDir dir("csv_quoted");
  const std::string file = (dir.path() / "file.csv").string();
  EXPECT_EQ(error_of(dir, "\"t\",\"fx\",\"fy\"\n0,1,2\n"),
            file + ":1: quoted field '\"t\"' — iceload reads fields without quotes");
  EXPECT_EQ(error_of(dir, "t,fx,fy\n0,\"1\",2\n"),
            file + ":2: quoted field '\"1\"' — iceload reads fields without quotes");
  // A quoted decimal comma splits into two fields, each with its quote.
  EXPECT_EQ(error_of(dir, "t,fx,fy\n0,\"0,25\",2\n"),
            file + ":2: quoted field '\"0' — iceload reads fields without quotes");
}

TEST(CsvQuirks, DecimalCommaIsRefusedNamingIt) {
  const test::TempDir dir("csv_decimal_comma");
  const std::string file = (dir.path() / "file.csv").string();
  const std::string message =
      ":2: 5 fields, the header has 3, as decimal commas make (1,5 for 1.5) — iceload reads a "
      "decimal point and commas between fields only";
  EXPECT_EQ(error_of(dir, "t,fx,fy\n0,1,5,-2,25\n"), file + message);
  EXPECT_EQ(error_of(dir, "t,fx,fy\n0,0,25,2,5\n"), file + message);
  // A long row that decimal commas do not explain keeps the plain message.
  EXPECT_EQ(error_of(dir, "t,fx,fy\n0,1.5,2.5,3.5\n"),
            file + ":2: column 't': 4 fields, the header has 3");
  EXPECT_EQ(error_of(dir, "t,fx,fy\n0,1,2,\n"),
            file + ":2: column 't': 4 fields, the header has 3");
}

TEST(CsvQuirks, Utf16AndCrOnlyLineEndingsAreRefusedNamingThem) {
  const test::TempDir dir("csv_encoding");
  const std::string file = (dir.path() / "file.csv").string();
  EXPECT_EQ(error_of(dir, std::string("\xFF\xFEt\0,\0", 6)),
            file + ":1: the text is UTF-16 — iceload reads UTF-8");
  EXPECT_EQ(error_of(dir, "t,fx,fy\r0,1,2\r"),
            file + ":1: the lines end in CR alone — iceload reads LF or CRLF line endings");
}
