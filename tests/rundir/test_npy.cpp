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

#include "iceload/rundir/error.hpp"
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

namespace iceload::rundir {
namespace {

TEST(Npy, ReadBackIsWhatWasWritten) {
  const auto file = scratch("roundtrip.npy");
  {
    NpyWriter w(file, {"t", "x", "y"});
    for (int k = 0; k < 10000; ++k) {
      const double row[3] = {0.01 * k, std::sin(k), -std::exp(1e-3 * k)};
      w.row(row);
    }
    w.commit();
  }
  const NpyTable t = read_npy_table(file);
  ASSERT_EQ(t.names, (std::vector<std::string>{"t", "x", "y"}));
  ASSERT_EQ(t.columns[0].size(), 10000u);
  for (int k = 0; k < 10000; ++k) {
    ASSERT_EQ(t.columns[0][k], 0.01 * k);
    ASSERT_EQ(t.columns[1][k], std::sin(k));
    ASSERT_EQ(t.columns[2][k], -std::exp(1e-3 * k));
  }
}

// Each broken file names the file and what is wrong.
TEST(Npy, BrokenFilesAreRefusedByName) {
  const auto good = scratch("good.npy");
  {
    NpyWriter w(good, {"t", "x"});
    const double row[2] = {1.0, 2.0};
    w.row(row);
    w.row(row);
    w.commit();
  }
  const std::string bytes = slurp(good);
  auto refused = [&](const std::string& name, const std::string& content) {
    const auto file = scratch(name);
    std::ofstream(file, std::ios::binary) << content;
    try {
      read_npy_table(file);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      return std::string(e.what());
    }
    ADD_FAILURE() << name << " was read";
    return std::string();
  };
  EXPECT_NE(refused("text.npy", "t,x\n1,2\n").find("not a .npy"), std::string::npos);
  EXPECT_NE(refused("short.npy", bytes.substr(0, bytes.size() - 8)).find("needs"),
            std::string::npos);
  std::string f4 = bytes;
  f4.replace(f4.find("<f8"), 3, "<f4");
  EXPECT_NE(refused("f4.npy", f4).find("'<f4'"), std::string::npos);
  std::string fortran = bytes;
  fortran.replace(fortran.find("False"), 5, "True ");
  EXPECT_NE(refused("fortran.npy", fortran).find("fortran_order"), std::string::npos);
  EXPECT_NE(refused("cut.npy", bytes.substr(0, 30)).find("cut short"), std::string::npos);
  // A header length beyond the file (fuzz_npy's finding: 2.4 GB asked of a 26-byte file).
  std::string v3 = std::string("\x93NUMPY\x03\x00", 8) + std::string("\x8d\x92\x8b\x8d", 4) + "{'";
  EXPECT_NE(refused("huge_header.npy", v3).find("cut short"), std::string::npos);
  std::string huge_shape = bytes;
  huge_shape.replace(huge_shape.find("(2,)"), 4, "(99999999999999999999999,)");
  EXPECT_NE(refused("huge_shape.npy", huge_shape).find("64 bits"), std::string::npos);
}

}  // namespace
}  // namespace iceload::rundir
