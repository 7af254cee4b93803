// The CSV reader and writer with threads (rundir/csv.hpp): CsvPrefetcher gives the plain
// reader's rows, in order, and its errors at the same row; the background CsvWriter writes the
// plain writer's bytes.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "iceload/rundir/csv.hpp"
#include "iceload/rundir/error.hpp"
#include "temp_dir.hpp"

namespace iceload {
namespace {

// A file of `rows` rows t, a, b (more than two of the prefetcher's blocks), one line broken.
std::filesystem::path write_rows(const std::filesystem::path& dir, int rows, int broken_line) {
  const std::filesystem::path p = dir / fmt::format("rows_{}_{}.csv", rows, broken_line);
  std::ofstream out(p);
  out << "# a comment\nt,a,b\n";
  for (int i = 0; i < rows; ++i) {
    if (i + 3 == broken_line) {
      out << i << ",1.5,x\n";
    } else {
      out << fmt::format("{},{},{}\n", 0.01 * i, std::sin(i), i * 1e-300);
    }
  }
  return p;
}

TEST(CsvThreads, PrefetcherGivesThePlainReadersRows) {
  const test::TempDir dir("prefetch_rows");
  const auto file = write_rows(dir.path(), 5000, -1);
  CsvReader plain(file, {"t", "b", "a"});
  CsvPrefetcher ahead(CsvReader(file, {"t", "b", "a"}));
  int rows = 0;
  while (plain.next()) {
    ASSERT_TRUE(ahead.next()) << rows;
    ASSERT_EQ(ahead.line(), plain.line());
    ASSERT_EQ(ahead.time(), plain.time());
    ASSERT_EQ(ahead.values().size(), 3u);
    for (size_t c = 0; c < 3; ++c)
      ASSERT_EQ(ahead.value(c), plain.value(c)) << "row " << rows;
    ++rows;
  }
  EXPECT_EQ(rows, 5000);
  EXPECT_FALSE(ahead.next());
  EXPECT_FALSE(ahead.next());  // the end stays the end
  EXPECT_EQ(ahead.path(), file);
}

TEST(CsvThreads, PrefetcherRaisesTheReadersErrorAtItsRow) {
  const test::TempDir dir("prefetch_error");
  for (const int broken : {3, 2050, 4099, 4999}) {
    const auto file = write_rows(dir.path(), 5000, broken);
    std::string plain_error;
    int plain_rows = 0;
    try {
      CsvReader plain(file, {"t", "a", "b"});
      while (plain.next())
        ++plain_rows;
    } catch (const InputError& e) {
      plain_error = e.what();
    }
    ASSERT_NE(plain_error.find(fmt::format(":{}:", broken)), std::string::npos) << plain_error;
    CsvPrefetcher ahead(CsvReader(file, {"t", "a", "b"}));
    int rows = 0;
    try {
      while (ahead.next())
        ++rows;
      ADD_FAILURE() << "no error at line " << broken;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), plain_error);
    }
    EXPECT_EQ(rows, plain_rows) << "line " << broken;
  }
}

TEST(CsvThreads, PrefetcherStopsCleanlyWhenLeftEarly) {
  const test::TempDir dir("prefetch_early");
  const auto file = write_rows(dir.path(), 20000, -1);
  CsvPrefetcher ahead(CsvReader(file, {"t"}));
  ASSERT_TRUE(ahead.next());
  // destroyed with blocks held and the thread waiting for room: joins at once
}

TEST(CsvThreads, NumbersAreWrittenAsFmtWritesThem) {
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                0.1,
                                0.0001,
                                0.00001,
                                1e15,
                                1e16,
                                9.5e15,
                                123456789012345680.0,
                                5e-324,
                                2.2250738585072014e-308,
                                1.7976931348623157e308,
                                0.3,
                                2.0 / 3.0,
                                100000.0,
                                1e100,
                                1e-100,
                                std::numeric_limits<double>::quiet_NaN(),
                                -std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity()};
  for (int e = -330; e <= 310; ++e)
    values.push_back(std::pow(10.0, e));
  std::mt19937_64 rng(11);
  for (int i = 0; i < 2000000; ++i) {
    values.push_back(std::bit_cast<double>(rng()));  // every exponent and payload
    values.push_back(std::ldexp(double(rng() >> 11), -int(rng() % 80)));  // logged magnitudes
  }
  char buf[32];
  for (const double v : values) {
    const std::string mine(buf, format_shortest(v, buf));
    ASSERT_EQ(mine, fmt::format("{}", v)) << std::bit_cast<std::uint64_t>(v);
  }
}

TEST(CsvThreads, BackgroundWriterWritesThePlainWritersBytes) {
  const test::TempDir dir("writer");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  std::vector<std::vector<double>> rows(10000);
  for (size_t i = 0; i < rows.size(); ++i) {
    rows[i] = {double(i) * 0.01,
               u(rng),
               u(rng) * 1e-12,
               std::ldexp(u(rng), 900),
               std::numeric_limits<double>::quiet_NaN(),
               -0.0};
    if (i % 7 == 0) rows[i].resize(3);  // rows of another width
  }
  for (const bool background : {false, true}) {
    CsvWriter w(dir.path() / (background ? "b.csv" : "a.csv"), {"t", "x", "y", "z", "n", "m"},
                "a comment", CsvWriterOptions{background});
    for (size_t i = 0; i < rows.size(); ++i) {
      w.row(rows[i]);
      if (i == 5000) w.flush();
    }
    w.commit();
  }
  auto text = [&](const char* name) {
    std::ifstream in(dir.path() / name);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string a = text("a.csv"), b = text("b.csv");
  EXPECT_GT(a.size(), 500000u);
  EXPECT_EQ(a, b);
  // an uncommitted background writer leaves nothing
  {
    CsvWriter w(dir.path() / "c.csv", {"t"}, "", CsvWriterOptions{true});
    for (int i = 0; i < 9000; ++i)
      w.row(std::vector<double>{double(i)});
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "c.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "c.csv.tmp"));
}

}  // namespace
}  // namespace iceload
