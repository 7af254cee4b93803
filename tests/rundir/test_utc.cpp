// utc_start.txt: the offset between two run directories' UTC starts, from the decimal digits.
#include <gtest/gtest.h>

#include <fstream>

#include "iceload/rundir/error.hpp"
#include "iceload/rundir/utc.hpp"
#include "temp_dir.hpp"

namespace iceload::rundir {
namespace {

TEST(UtcStart, OffsetIsExactFromTheDigits) {
  const test::TempDir dir("utc_offset");
  const auto a = dir.path() / "a.txt", b = dir.path() / "b.txt";
  write_utc_start(a, 1440072000.123);
  write_utc_start(b, 1440072000.123 + 6.37);
  // The doubles' difference keeps their rounding (ulp 2.4e-7 s); the digits' does not.
  EXPECT_NE(*read_utc_start(b) - *read_utc_start(a), 6.37);
  EXPECT_EQ(utc_start_offset(a, b), 6.37);
  EXPECT_EQ(utc_start_offset(b, a), -6.37);
  EXPECT_EQ(utc_start_offset(a, a), 0.0);
}

TEST(UtcStart, OffsetOfOtherFormsIsTheDoublesDifference) {
  const test::TempDir dir("utc_offset_forms");
  const auto a = dir.path() / "a.txt", b = dir.path() / "b.txt";
  std::ofstream(a) << "unix 1.44e9\n";
  std::ofstream(b) << "unix 1440000003.5\n";
  EXPECT_EQ(utc_start_offset(a, b), 3.5);
  std::ofstream(b) << "unix 1440000003.1234567891\n";  // ten decimals
  EXPECT_EQ(utc_start_offset(a, b), *read_utc_start(b) - 1.44e9);
}

TEST(UtcStart, OffsetOfAMissingOrMalformedFileIsRefused) {
  const test::TempDir dir("utc_offset_bad");
  const auto a = dir.path() / "a.txt", b = dir.path() / "b.txt";
  write_utc_start(a, 1440072000.0);
  try {
    utc_start_offset(a, b);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), b.string() + ": file not found");
  }
  std::ofstream(b) << "unix 14400x\n";
  EXPECT_THROW(utc_start_offset(a, b), InputError);
}

}  // namespace
}  // namespace iceload::rundir
