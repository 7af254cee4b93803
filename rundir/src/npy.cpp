#include "iceload/rundir/npy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstring>
#include <fstream>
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

namespace {
// The header dict's parts, as NpyWriter writes them (and numpy.save for such a table).
struct HeaderParser {
  const std::filesystem::path& file;
  std::string_view text;
  size_t at = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}: .npy header: {}", file.string(), what));
  }
  void skip_space() {
    while (at < text.size() && (text[at] == ' ' || text[at] == '\n'))
      ++at;
  }
  bool accept(char c) {
    skip_space();
    if (at < text.size() && text[at] == c) return ++at, true;
    return false;
  }
  void expect(char c) {
    if (!accept(c)) fail(fmt::format("expected '{}' at byte {}", c, at));
  }
  std::string quoted() {
    skip_space();
    if (at >= text.size() || (text[at] != '\'' && text[at] != '"'))
      fail(fmt::format("expected a string at byte {}", at));
    const char q = text[at++];
    const size_t end = text.find(q, at);
    if (end == std::string_view::npos) fail("unterminated string");
    std::string s(text.substr(at, end - at));
    at = end + 1;
    return s;
  }
  std::string word() {
    skip_space();
    const size_t from = at;
    while (at < text.size() && (std::isalnum(static_cast<unsigned char>(text[at])) != 0))
      ++at;
    return std::string(text.substr(from, at - from));
  }
};
}  // namespace

NpyTable read_npy_table(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read file", file.string()));
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0)
    throw InputError(fmt::format("{}: not a .npy file (no \\x93NUMPY magic)", file.string()));
  const int major = static_cast<unsigned char>(magic[6]);
  if (major < 1 || major > 3)
    throw InputError(fmt::format("{}: .npy version {} (1 to 3 are read)", file.string(), major));
  unsigned char len_bytes[4] = {0, 0, 0, 0};
  const int len_size = major == 1 ? 2 : 4;
  if (!in.read(reinterpret_cast<char*>(len_bytes), len_size))
    throw InputError(fmt::format("{}: .npy header cut short", file.string()));
  const size_t header_len = len_bytes[0] | (size_t{len_bytes[1]} << 8) |
                            (size_t{len_bytes[2]} << 16) | (size_t{len_bytes[3]} << 24);
  // The header's length against the file's before anything is allocated for it.
  const std::uint64_t file_bytes = std::filesystem::file_size(file);
  if (header_len > file_bytes - 8 - static_cast<std::uint64_t>(len_size))
    throw InputError(fmt::format("{}: .npy header cut short", file.string()));
  std::string header(header_len, '\0');
  if (!in.read(header.data(), static_cast<std::streamsize>(header_len)))
    throw InputError(fmt::format("{}: .npy header cut short", file.string()));

  // {'descr': [('name', '<f8'), ...], 'fortran_order': False, 'shape': (N,), }
  HeaderParser p{file, header};
  NpyTable table;
  bool have_descr = false, have_order = false, have_shape = false;
  std::uint64_t rows = 0;
  p.expect('{');
  while (!p.accept('}')) {
    const std::string key = p.quoted();
    p.expect(':');
    if (key == "descr") {
      if (!p.accept('[')) p.fail("key 'descr': not a list of fields (a plain array, not a table)");
      while (!p.accept(']')) {
        p.expect('(');
        std::string name = p.quoted();
        p.expect(',');
        const std::string type = p.quoted();
        if (type != "<f8")
          p.fail(fmt::format("key 'descr': field '{}' is '{}'; iceload reads '<f8'", name, type));
        p.accept(',');
        p.expect(')');
        p.accept(',');
        table.names.push_back(std::move(name));
      }
      have_descr = true;
    } else if (key == "fortran_order") {
      if (p.word() != "False") p.fail("key 'fortran_order': only False is read");
      have_order = true;
    } else if (key == "shape") {
      p.expect('(');
      const std::string n = p.word();
      if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos)
        p.fail("key 'shape': not one row count");
      if (std::from_chars(n.data(), n.data() + n.size(), rows).ec != std::errc())
        p.fail("key 'shape': a row count beyond 64 bits");
      p.accept(',');
      p.expect(')');
      have_shape = true;
    } else {
      p.fail(fmt::format("unknown key '{}'", key));
    }
    p.accept(',');
  }
  if (!have_descr || !have_order || !have_shape)
    p.fail(fmt::format("key '{}' missing", !have_descr   ? "descr"
                                           : !have_order ? "fortran_order"
                                                         : "shape"));
  // The data: rows × fields doubles, nothing more.
  const std::uint64_t data_at = static_cast<std::uint64_t>(in.tellg());
  const std::uint64_t size = file_bytes;
  const size_t n = table.names.size();
  const std::uint64_t data_bytes = size - data_at;
  if (n == 0 || rows > data_bytes / (n * sizeof(double)) || data_bytes != rows * n * sizeof(double))
    throw InputError(
        fmt::format("{}: .npy data of {} bytes, the header's shape ({},) of {} "
                    "fields needs {}",
                    file.string(), data_bytes, rows, n, rows * n * 8));
  table.columns.assign(n, std::vector<double>(rows));
  std::vector<double> block;
  constexpr std::uint64_t kRowsPerRead = 4096;
  for (std::uint64_t from = 0; from < rows; from += kRowsPerRead) {
    const std::uint64_t count = std::min(kRowsPerRead, rows - from);
    block.resize(count * n);
    if (!in.read(reinterpret_cast<char*>(block.data()),
                 static_cast<std::streamsize>(block.size() * sizeof(double))))
      throw InputError(fmt::format("{}: .npy data cut short", file.string()));
    for (std::uint64_t r = 0; r < count; ++r)
      for (size_t c = 0; c < n; ++c)
        table.columns[c][from + r] = block[r * n + c];
  }
  return table;
}

}  // namespace iceload::rundir
