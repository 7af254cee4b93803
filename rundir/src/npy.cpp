#include "iceload/rundir/npy.hpp"

#include <fmt/format.h>

#include <bit>
#include <stdexcept>

#include "iceload/rundir/error.hpp"

namespace iceload::rundir {
namespace {
constexpr std::string_view kMagic("\x93NUMPY\x01\x00", 8);  // version 1.0
constexpr size_t kAlign = 64;
static_assert(std::endian::native == std::endian::little, "the .npy writer writes '<f8' as is");
}  // namespace

std::string npy_header(const std::vector<std::string>& columns, std::uint64_t rows) {
  std::string descr;
  for (const std::string& c : columns) {
    if (c.empty() || c.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789_") != std::string::npos)
      throw std::logic_error("npy column name must be an identifier: '" + c + "'");
    descr += fmt::format("('{}', '<f8'), ", c);
  }
  const std::string dict =
      fmt::format("{{'descr': [{}], 'fortran_order': False, 'shape': ({},), }}", descr, rows);
  // Room for a row count of 20 digits, then the padding to the alignment.
  const size_t digits = fmt::formatted_size("{}", rows);
  const size_t unpadded = kMagic.size() + 2 + dict.size() + (20 - digits) + 1;
  const size_t total = (unpadded + kAlign - 1) / kAlign * kAlign;
  const size_t header_len = total - kMagic.size() - 2;
  if (header_len > 0xFFFF) throw std::logic_error("npy header longer than version 1.0 allows");
  std::string out(kMagic);
  out.push_back(static_cast<char>(header_len & 0xFF));
  out.push_back(static_cast<char>(header_len >> 8));
  out += dict;
  out.append(total - out.size() - 1, ' ');
  out.push_back('\n');
  return out;
}

NpyWriter::NpyWriter(const std::filesystem::path& file, const std::vector<std::string>& columns)
    : buffer_(size_t{1} << 20), file_(file), columns_(columns) {
  std::setvbuf(file_.stream(), buffer_.data(), _IOFBF, buffer_.size());
  file_.write(npy_header(columns_, 0));
}

void NpyWriter::row(std::span<const double> values) {
  if (values.size() != columns_.size())
    throw std::logic_error(
        fmt::format("npy row of {} values for {} columns", values.size(), columns_.size()));
  if (std::fwrite(values.data(), sizeof(double), values.size(), file_.stream()) != values.size())
    throw InputError(fmt::format("{}: write failed (disk full?)", file_.tmp_path().string()));
  ++rows_;
}

void NpyWriter::commit() {
  // The final row count into the header (same length: it was padded for 20 digits).
  const std::string header = npy_header(columns_, rows_);
  if (std::fflush(file_.stream()) != 0 || std::fseek(file_.stream(), 0, SEEK_SET) != 0 ||
      std::fwrite(header.data(), 1, header.size(), file_.stream()) != header.size())
    throw InputError(fmt::format("{}: write failed", file_.tmp_path().string()));
  file_.commit();
}

}  // namespace iceload::rundir
