// The binary estimate table (npy.hpp): NumPy's .npy 1.0 layout byte for byte — magic, header
// length, a dict literal whose shape is the committed row count, data 64-byte aligned — the
// values the doubles themselves, and nothing left by an uncommitted writer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "iceload/rundir/npy.hpp"

namespace iceload::rundir {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "iceload-test-npy";
  std::filesystem::create_directories(dir);
  return dir / name;
}

TEST(Npy, LayoutIsNumpysVersionOne) {
  const auto file = scratch("table.npy");
  const std::vector<std::string> columns{"t", "ice_X", "ice_sigma_X"};
  {
    NpyWriter w(file, columns);
    for (int k = 0; k < 1234; ++k) {
      const double row[3] = {0.01 * k, -1.5e6 + k, std::nan("")};
      w.row(row);
    }
    w.commit();
  }
  const std::string bytes = slurp(file);
  ASSERT_GE(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const size_t header_len = static_cast<unsigned char>(bytes[8]) |
                            (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
  const size_t data = 10 + header_len;
  EXPECT_EQ(data % 64, 0u) << "the data start at a multiple of 64 bytes";
  const std::string header = bytes.substr(10, header_len);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(header.rfind("{'descr': [('t', '<f8'), ('ice_X', '<f8'), ('ice_sigma_X', '<f8'), ], "
                         "'fortran_order': False, 'shape': (1234,), }",
                         0),
            0u)
      << header;
  ASSERT_EQ(bytes.size(), data + 1234 * 3 * sizeof(double));
  for (int k = 0; k < 1234; k += 77) {
    double v[3];
    std::memcpy(v, bytes.data() + data + k * 3 * sizeof(double), sizeof v);
    EXPECT_EQ(v[0], 0.01 * k);
    EXPECT_EQ(v[1], -1.5e6 + k);
    EXPECT_TRUE(std::isnan(v[2]));
  }
}

TEST(Npy, HeaderLengthDoesNotDependOnTheRowCount) {
  const std::vector<std::string> columns{"t", "u"};
  EXPECT_EQ(npy_header(columns, 0).size(), npy_header(columns, 18446744073709551615ull).size());
  EXPECT_THROW(npy_header({"t", "bad name"}, 0), std::logic_error);
}

TEST(Npy, UncommittedWriterLeavesNothing) {
  const auto file = scratch("uncommitted.npy");
  std::filesystem::remove(file);
  {
    NpyWriter w(file, {"t"});
    const double v = 1.0;
    w.row(std::span<const double>(&v, 1));
  }
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
}

}  // namespace
}  // namespace iceload::rundir
