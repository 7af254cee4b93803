#include "iceload/rundir/csv.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>

#include "iceload/rundir/error.hpp"

namespace iceload {
namespace {

constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
constexpr std::string_view kCommaOnly = " — iceload reads comma-separated files";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

template <typename F>
int split(std::string_view line, F&& field) {
  int i = 0;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    field(i++, trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                       : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return i;
}

bool parse_double(std::string_view s, double& out) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// A spreadsheet's quirk in one (trimmed) field, as the end of a message; empty when none.
std::string quirk_of(std::string_view field) {
  if (field.find(';') != std::string_view::npos)
    return fmt::format("the separator is ';'{}", kCommaOnly);
  if (field.find('\t') != std::string_view::npos)
    return fmt::format("the separator is a tab{}", kCommaOnly);
  if (field.find('"') != std::string_view::npos) {
    return fmt::format("quoted field '{}' — iceload reads fields without quotes",
                       field.substr(0, 40));
  }
  if (field.find('\r') != std::string_view::npos)
    return "the lines end in CR alone — iceload reads LF or CRLF line endings";
  return {};
}

// The first quirk among the fields of `line`; empty when none.
std::string quirk_in_line(std::string_view line) {
  std::string quirk;
  split(line, [&](int, std::string_view f) {
    if (quirk.empty()) quirk = quirk_of(f);
  });
  return quirk;
}

// Whether decimal commas explain a row of more fields than the header: every field a number and
// enough disjoint pairs of an integer part and a field of digits ('1,5') to merge into the
// header's count (greedily from the left, which finds the most pairs).
bool decimal_commas(std::string_view line, int header_fields) {
  std::vector<std::string_view> f;
  bool numbers = true;
  split(line, [&](int, std::string_view s) {
    double x;
    numbers = numbers && parse_double(s, x);
    f.push_back(s);
  });
  const int n = static_cast<int>(f.size());
  if (!numbers || n <= header_fields) return false;
  int pairs = 0;
  for (size_t i = 0; i + 1 < f.size(); ++i) {
    const std::string_view whole = f[i].substr(f[i].front() == '-' ? 1 : 0);
    if (all_digits(whole) && all_digits(f[i + 1])) {
      ++pairs;
      ++i;  // the pair's second field is taken
    }
  }
  return pairs >= n - header_fields;
}

// Skips the comments and blank lines before the header and splits it (`line`: its number).
// A UTF-8 byte-order mark is dropped; InputError for no header or a quirk in it.
std::vector<std::string> read_header(std::istream& in, const std::string& name, std::string& buf,
                                     int& line) {
  while (std::getline(in, buf)) {
    ++line;
    if (line == 1 && buf.starts_with(kUtf8Bom)) buf.erase(0, kUtf8Bom.size());
    if (line == 1 && (buf.starts_with("\xFF\xFE") || buf.starts_with("\xFE\xFF"))) {
      throw InputError(fmt::format("{}:1: the text is UTF-16 — iceload reads UTF-8", name));
    }
    const std::string_view s = trim(buf);
    if (s.empty() || s.front() == '#') continue;
    std::vector<std::string> header;
    split(s, [&](int, std::string_view f) { header.emplace_back(f); });
    for (const std::string& f : header) {
      if (const std::string quirk = quirk_of(f); !quirk.empty())
        throw InputError(fmt::format("{}:{}: {}", name, line, quirk));
    }
    return header;
  }
  throw InputError(fmt::format("{}: no header line", name));
}

std::unique_ptr<std::istream> open_file(const std::filesystem::path& file) {
  auto in = std::make_unique<std::ifstream>(file, std::ios::binary);
  if (!*in) throw InputError(fmt::format("{}: cannot open file", file.string()));
  return in;
}

}  // namespace

CsvReader::CsvReader(const std::filesystem::path& file, std::vector<std::string> columns,
                     CsvOptions options)
    : CsvReader(open_file(file), file, std::move(columns), options) {}

CsvReader::CsvReader(std::unique_ptr<std::istream> in, std::filesystem::path name,
                     std::vector<std::string> columns, CsvOptions options)
    : path_(std::move(name)), in_(std::move(in)), options_(options), names_(std::move(columns)) {
  if (options_.check_time) {
    auto it = std::find(names_.begin(), names_.end(), "t");
    if (it == names_.end()) {
      names_.insert(names_.begin(), "t");
      it = names_.begin();
    }
    time_index_ = static_cast<size_t>(it - names_.begin());
  }
  const std::vector<std::string> header = read_header(*in_, path_.string(), line_, line_no_);
  header_fields_ = static_cast<int>(header.size());
  field_of_.assign(names_.size(), -1);
  for (size_t c = 0; c < names_.size(); ++c) {
    for (size_t f = 0; f < header.size(); ++f) {
      if (header[f] == names_[c]) field_of_[c] = static_cast<int>(f);
    }
    if (field_of_[c] < 0) {
      throw InputError(fmt::format("{}:{}: missing column '{}' (header has: {})", path_.string(),
                                   line_no_, names_[c], fmt::join(header, ",")));
    }
  }
  values_.assign(names_.size(), 0.0);
  first_column_.assign(header.size(), -1);
  next_column_.assign(names_.size(), -1);
  for (size_t c = names_.size(); c-- > 0;) {
    const auto f = static_cast<size_t>(field_of_[c]);
    next_column_[c] = first_column_[f];
    first_column_[f] = static_cast<int>(c);
  }
  const std::streamoff at = in_->tellg();
  base_ = at > 0 ? static_cast<std::uint64_t>(at) : 0;
}

bool CsvReader::read_line(std::string_view& line) {
  constexpr size_t kChunk = size_t{1} << 18;
  while (true) {
    const char* begin = chunk_.data() + chunk_at_;
    const void* nl =
        chunk_at_ < chunk_end_ ? std::memchr(begin, '\n', chunk_end_ - chunk_at_) : nullptr;
    if (nl) {
      const size_t length = static_cast<size_t>(static_cast<const char*>(nl) - begin);
      line = std::string_view(begin, length);
      chunk_at_ += length + 1;
      return true;
    }
    // No whole line left: the rest to the front, then more of the stream (a longer line than
    // the chunk grows it).
    const size_t rest = chunk_end_ - chunk_at_;
    if (chunk_.size() < kChunk) chunk_.resize(kChunk);
    if (rest == chunk_.size()) chunk_.resize(2 * chunk_.size());
    std::memmove(chunk_.data(), chunk_.data() + chunk_at_, rest);
    chunk_at_ = 0;
    chunk_end_ = rest;
    size_t got = 0;
    if (*in_) {
      in_->read(chunk_.data() + rest, static_cast<std::streamsize>(chunk_.size() - rest));
      got = static_cast<size_t>(in_->gcount());
    }
    stream_bytes_ += got;
    chunk_end_ += got;
    if (got == 0) {  // the end: a last line without its newline, or nothing
      if (rest == 0) return false;
      line = std::string_view(chunk_.data(), rest);
      chunk_at_ = chunk_end_;
      return true;
    }
  }
}

bool CsvReader::next() {
  std::string_view raw;
  while (read_line(raw)) {
    ++line_no_;
    const std::string_view s = trim(raw);
    if (s.empty() || s.front() == '#') continue;
    std::vector<double>& v = values_;
    int found = 0;
    const int n = split(s, [&](int f, std::string_view text) {
      if (f >= header_fields_) return;  // a long row: refused below
      for (int c = first_column_[static_cast<size_t>(f)]; c >= 0;
           c = next_column_[static_cast<size_t>(c)]) {
        const auto k = static_cast<size_t>(c);
        double x;
        if (!parse_double(text, x)) {
          if (const std::string quirk = quirk_of(text); !quirk.empty())
            throw InputError(fmt::format("{}:{}: {}", path_.string(), line_no_, quirk));
          throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", path_.string(),
                                       line_no_, names_[k], text));
        }
        if (!options_.allow_nan && !std::isfinite(x)) {
          throw InputError(fmt::format("{}:{}: column '{}': value is {}", path_.string(), line_no_,
                                       names_[k], text));
        }
        v[k] = x;
        ++found;
      }
    });
    if (n != header_fields_ || found != static_cast<int>(field_of_.size())) {
      // A spreadsheet's quirk first, then the first requested column the row does not reach (or
      // the first one, for a long row).
      if (const std::string quirk = quirk_in_line(s); !quirk.empty())
        throw InputError(fmt::format("{}:{}: {}", path_.string(), line_no_, quirk));
      if (decimal_commas(s, header_fields_)) {
        throw InputError(fmt::format(
            "{}:{}: {} fields, the header has {}, as decimal commas make (1,5 for 1.5) — iceload "
            "reads a decimal point and commas between fields only",
            path_.string(), line_no_, n, header_fields_));
      }
      std::string column = names_.empty() ? std::string() : names_.front();
      for (size_t c = 0; c < field_of_.size(); ++c) {
        if (field_of_[c] >= n) {
          column = names_[c];
          break;
        }
      }
      throw InputError(fmt::format("{}:{}: column '{}': {} fields, the header has {}",
                                   path_.string(), line_no_, column, n, header_fields_));
    }
    if (options_.check_time) {
      const double t = v[time_index_];
      if (!std::isfinite(t)) {
        throw InputError(fmt::format("{}:{}: column 't' is not finite", path_.string(), line_no_));
      }
      if (have_row_ && !(t > last_t_)) {
        throw InputError(fmt::format("{}:{}: column 't': time {} does not increase (previous {})",
                                     path_.string(), line_no_, t, last_t_));
      }
      last_t_ = t;
    }
    have_row_ = true;
    return true;
  }
  return false;
}

std::vector<std::string> csv_header(const std::filesystem::path& file) {
  return csv_header(*open_file(file), file);
}

std::vector<std::string> csv_header(std::istream& in, const std::filesystem::path& name) {
  std::string buf;
  int line = 0;
  return read_header(in, name.string(), buf, line);
}

char* format_shortest(double v, char* out) {
  // Composed in a scratch buffer with fixed-size copies (no variable-length memmove per
  // field), then its 24 bytes at `out` at once.
  char scratch[64];
  char* p = scratch;
  const auto bits = std::bit_cast<std::uint64_t>(v);
  if (bits >> 63) *p++ = '-', v = -v;
  if ((bits & 0x7ff0000000000000ull) == 0x7ff0000000000000ull) {
    std::memcpy(p, (bits & 0x000fffffffffffffull) ? "nan" : "inf", 3);
    p += 3;
  } else {
    // the shortest digits that round-trip (Dragonbox, as fmt finds them), then fmt's layout
    const auto dec = fmt::detail::dragonbox::to_decimal(v);
    char digits[40] = {};  // 17 digits at most; the rest lets a copy of 20 run past them
    const int n = fmt::detail::count_digits(dec.significand);
    fmt::detail::format_decimal(digits, dec.significand, n);  // two digits per division
    const int exponent = dec.exponent, output_exp = exponent + n - 1;
    if (output_exp < -4 || output_exp >= 16) {
      // d[.ddd]e±XX
      *p++ = digits[0];
      if (n > 1) {
        *p++ = '.';
        std::memcpy(p, digits + 1, 20);
        p += n - 1;
      }
      *p++ = 'e';
      int e = output_exp;
      *p++ = e < 0 ? '-' : '+';
      if (e < 0) e = -e;
      if (e >= 100) {
        if (e >= 1000) *p++ = static_cast<char>('0' + e / 1000);
        *p++ = static_cast<char>('0' + e / 100 % 10);
        e %= 100;
      }
      *p++ = static_cast<char>('0' + e / 10);
      *p++ = static_cast<char>('0' + e % 10);
    } else if (exponent >= 0) {  // 1234e5 → 123400000 (at most 15 zeros: output_exp < 16)
      std::memcpy(p, digits, 20);
      p += n;
      std::memset(p, '0', 16);
      p += exponent;
    } else if (exponent + n > 0) {  // 1234e-2 → 12.34
      const int whole = exponent + n;
      std::memcpy(p, digits, 20);
      p += whole;
      *p++ = '.';
      std::memcpy(p, digits + whole, 20);
      p += n - whole;
    } else {  // 1234e-6 → 0.001234 (at most 3 zeros: output_exp ≥ −4)
      std::memcpy(p, "0.000", 5);
      p += 2 - (exponent + n);
      std::memcpy(p, digits, 20);
      p += n;
    }
  }
  std::memcpy(out, scratch, 24);
  return out + (p - scratch);
}

// Rows' text, column by column: a value equal (bit for bit) to the one above it in its column
// is copied as the text made for it (a quarter of an estimate's values are: flags, counts, the
// IMUs used, values that hold between updates). `out` holds 25 chars per value + 1.
struct CsvWriter::RowFormatter {
  std::vector<std::uint64_t> bits;
  std::vector<std::array<char, 24>> text;
  std::vector<std::uint8_t> length;
  char* format(std::span<const double> values, char* out) {
    if (bits.size() < values.size()) {
      bits.resize(values.size(), 0x7ff8dead0000beefull);  // a NaN no value has
      text.resize(values.size());
      length.resize(values.size(), 0);
    }
    for (size_t i = 0; i < values.size(); ++i) {
      if (i) *out++ = ',';
      const auto b = std::bit_cast<std::uint64_t>(values[i]);
      if (b != bits[i] || length[i] == 0) {
        char* end = format_shortest(values[i], text[i].data());
        length[i] = static_cast<std::uint8_t>(end - text[i].data());
        bits[i] = b;
      }
      // All 24 bytes at once (the caller's buffer has 25 per value), then the length on.
      std::memcpy(out, text[i].data(), 24);
      out += length[i];
    }
    *out++ = '\n';
    return out;
  }
};

// The writer's threads: blocks of rows (their values and widths) in, their text onto the file.
// Two threads format alternate blocks, each with a formatter of its own (its repeat cache only
// saves work: the text of a value is the same whatever the cache holds), and write them in the
// order they were handed over.
struct CsvWriter::Background {
  struct Block {
    std::vector<double> values;
    std::vector<std::uint32_t> widths;
    std::uint64_t seq = 0;  // its place in the file
  };
  static constexpr size_t kRowsPerBlock = 4096, kBlocksHeld = 4, kThreads = 2;

  explicit Background(std::FILE* out) : file(out) {
    for (size_t k = 0; k < kThreads; ++k)
      threads.emplace_back([this] { run(); });
  }
  ~Background() {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    changed.notify_all();
    for (std::thread& t : threads)
      t.join();
  }
  // Hands the current block over, waiting while kBlocksHeld are queued.
  void submit() {
    if (current.widths.empty()) return;
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return queue.size() < kBlocksHeld; });
    current.seq = handed++;
    queue.push_back(std::move(current));
    // A written block back, its capacity kept (no reallocation, no fresh pages per block).
    if (!spare.empty()) {
      current = std::move(spare.back());
      spare.pop_back();
    } else {
      current = Block{};
    }
    changed.notify_all();
  }
  // Until every block handed over is on the file.
  void drain() {
    submit();
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return written == handed; });
  }
  void run() {
    RowFormatter formatter;
    std::string text;
    while (true) {
      Block block;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return stop || !queue.empty(); });
        if (queue.empty()) return;
        block = std::move(queue.front());
        queue.pop_front();
      }
      changed.notify_all();
      text.resize(block.values.size() * 25 + block.widths.size());
      char* out = text.data();
      size_t at = 0;
      for (const std::uint32_t w : block.widths) {
        out = formatter.format(std::span<const double>(block.values.data() + at, w), out);
        at += w;
      }
      // Its turn: every block before it on the file.
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return written == block.seq; });
      }
      std::fwrite(text.data(), 1, static_cast<size_t>(out - text.data()), file);
      block.values.clear();
      block.widths.clear();
      {
        std::lock_guard lock(mutex);
        ++written;
        spare.push_back(std::move(block));
      }
      changed.notify_all();
    }
  }

  std::FILE* file;
  Block current;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Block> queue;
  std::vector<Block> spare;               // written blocks, emptied, for submit() to reuse
  std::uint64_t handed = 0, written = 0;  // blocks handed over, and of them on the file
  bool stop = false;
  std::vector<std::thread> threads;  // last: started once the rest is built
};

CsvWriter::CsvWriter(const std::filesystem::path& file, const std::vector<std::string>& columns,
                     const std::string& comment, CsvWriterOptions options)
    : file_(file), n_columns_(columns.size()), formatter_(std::make_unique<RowFormatter>()) {
  // each line of the comment a `#` line
  std::string head;
  for (size_t from = 0; from < comment.size();) {
    const size_t end = std::min(comment.find('\n', from), comment.size());
    head += "# " + comment.substr(from, end - from) + "\n";
    from = end + 1;
  }
  head += fmt::format("{}\n", fmt::join(columns, ","));
  std::fputs(head.c_str(), file_.stream());
  if (options.background) background_ = std::make_unique<Background>(file_.stream());
}

CsvWriter::~CsvWriter() = default;  // the thread joined before the file is closed (and removed)

void CsvWriter::row(std::span<const double> values) {
  if (background_) {
    Background::Block& b = background_->current;
    if (b.widths.capacity() == 0) {  // a new block: its room once (no growth, no page faults)
      b.values.reserve(Background::kRowsPerBlock * values.size());
      b.widths.reserve(Background::kRowsPerBlock);
    }
    b.values.insert(b.values.end(), values.begin(), values.end());
    b.widths.push_back(static_cast<std::uint32_t>(values.size()));
    if (b.widths.size() >= Background::kRowsPerBlock) background_->submit();
    return;
  }
  buffer_.resize(values.size() * 25 + 1);
  char* out = formatter_->format(values, buffer_.data());
  std::fwrite(buffer_.data(), 1, static_cast<size_t>(out - buffer_.data()), file_.stream());
}

void CsvWriter::flush() {
  if (background_) background_->drain();
  std::fflush(file_.stream());
}

void CsvWriter::commit() {
  if (background_) {
    background_->drain();
    background_.reset();
  }
  file_.commit();
}

}  // namespace iceload
