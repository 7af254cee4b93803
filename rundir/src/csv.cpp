#include "iceload/rundir/csv.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <charconv>
#include <cmath>

#include "iceload/rundir/error.hpp"

namespace iceload {
namespace {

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

}  // namespace

CsvReader::CsvReader(const std::filesystem::path& file, std::vector<std::string> columns,
                     CsvOptions options)
    : path_(file), in_(file, std::ios::binary), options_(options), names_(std::move(columns)) {
  if (!in_) throw InputError(fmt::format("{}: cannot open file", path_.string()));
  if (options_.check_time) {
    auto it = std::find(names_.begin(), names_.end(), "t");
    if (it == names_.end()) {
      names_.insert(names_.begin(), "t");
      it = names_.begin();
    }
    time_index_ = static_cast<size_t>(it - names_.begin());
  }
  // Skip comments and blank lines up to the header.
  while (std::getline(in_, line_)) {
    ++line_no_;
    const std::string_view s = trim(line_);
    if (s.empty() || s.front() == '#') continue;
    break;
  }
  if (!in_ && line_.empty()) throw InputError(fmt::format("{}: no header line", path_.string()));
  std::vector<std::string> header;
  header_fields_ = split(line_, [&](int, std::string_view f) { header.emplace_back(f); });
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
}

bool CsvReader::next() {
  while (std::getline(in_, line_)) {
    ++line_no_;
    const std::string_view s = trim(line_);
    if (s.empty() || s.front() == '#') continue;
    std::vector<double>& v = values_;
    int found = 0;
    const int n = split(s, [&](int f, std::string_view text) {
      for (size_t c = 0; c < field_of_.size(); ++c) {
        if (field_of_[c] != f) continue;
        double x;
        if (!parse_double(text, x)) {
          throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", path_.string(),
                                       line_no_, names_[c], text));
        }
        if (!options_.allow_nan && !std::isfinite(x)) {
          throw InputError(fmt::format("{}:{}: column '{}': value is {}", path_.string(), line_no_,
                                       names_[c], text));
        }
        v[c] = x;
        ++found;
      }
    });
    if (n != header_fields_ || found != static_cast<int>(field_of_.size())) {
      // Name the first requested column the row does not reach (or the first one, for a long row).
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
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open file", file.string()));
  std::string line;
  while (std::getline(in, line)) {
    const std::string_view s = trim(line);
    if (s.empty() || s.front() == '#') continue;
    std::vector<std::string> names;
    split(s, [&](int, std::string_view f) { names.emplace_back(f); });
    return names;
  }
  throw InputError(fmt::format("{}: no header line", file.string()));
}

CsvWriter::CsvWriter(const std::filesystem::path& file, const std::vector<std::string>& columns,
                     const std::string& comment)
    : file_(file), n_columns_(columns.size()) {
  // each line of the comment a `#` line
  std::string head;
  for (size_t from = 0; from < comment.size();) {
    const size_t end = std::min(comment.find('\n', from), comment.size());
    head += "# " + comment.substr(from, end - from) + "\n";
    from = end + 1;
  }
  head += fmt::format("{}\n", fmt::join(columns, ","));
  std::fputs(head.c_str(), file_.stream());
}

void CsvWriter::row(std::span<const double> values) {
  buffer_.clear();
  for (size_t i = 0; i < values.size(); ++i) {
    // Shortest representation that round-trips: deterministic and lossless.
    if (i) buffer_.push_back(',');
    fmt::format_to(std::back_inserter(buffer_), "{}", values[i]);
  }
  buffer_.push_back('\n');
  std::fwrite(buffer_.data(), 1, buffer_.size(), file_.stream());
}

void CsvWriter::commit() {
  file_.commit();
}

}  // namespace iceload
