#include "iceload/rundir/utc.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string_view>
#include <utility>

#include "iceload/rundir/error.hpp"

namespace iceload::rundir {

namespace {
// The civil date of a day count from 1970-01-01 (H. Hinnant, "chrono-Compatible Low-Level Date
// Algorithms", civil_from_days).
void civil_from_days(long z, int& y, int& m, int& d) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const long doe = z - era * 146097;
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long mp = (5 * doy + 2) / 153;
  d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  y = static_cast<int>(yoe + era * 400 + (m <= 2));
}
}  // namespace

std::string iso8601_utc(double unix_seconds) {
  const long long ms = std::llround(unix_seconds * 1000.0);
  long long days = ms / 86400000;
  long long rest = ms % 86400000;
  if (rest < 0) rest += 86400000, --days;
  int y, m, d;
  civil_from_days(static_cast<long>(days), y, m, d);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", y, m, d, rest / 3600000,
                     rest / 60000 % 60, rest / 1000 % 60, rest % 1000);
}

void write_utc_start(const std::filesystem::path& file, double unix_seconds) {
  std::ofstream out(file);
  out << fmt::format("unix {:.6f}\niso {}\n", unix_seconds, iso8601_utc(unix_seconds));
  if (!out) throw InputError(fmt::format("{}: write failed", file.string()));
}

namespace {
// The value's text (after "unix ") and its number; nullopt when the file does not exist.
std::optional<std::pair<std::string, double>> read_utc_text(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) return std::nullopt;
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line) || line.rfind("unix ", 0) != 0)
    throw InputError(fmt::format("{}:1: expected 'unix SECONDS'", file.string()));
  double v = 0.0;
  const char* first = line.data() + 5;
  const auto [end, ec] = std::from_chars(first, line.data() + line.size(), v);
  if (ec != std::errc() || end != line.data() + line.size() || !std::isfinite(v))
    throw InputError(fmt::format("{}:1: '{}' is not a Unix time", file.string(), line.substr(5)));
  return std::pair(line.substr(5), v);
}

// Whole seconds and nanoseconds of a decimal [-]D…D[.D…D] (at most 18 and 9 digits), else nullopt.
std::optional<std::pair<long long, long long>> decimal_ns(std::string_view s) {
  const bool negative = s.starts_with('-');
  if (negative) s.remove_prefix(1);
  const size_t dot = s.find('.');
  const std::string_view whole = s.substr(0, dot);
  const std::string_view frac = dot == std::string_view::npos ? "" : s.substr(dot + 1);
  if (whole.empty() || whole.size() > 18 || frac.size() > 9) return std::nullopt;
  long long sec = 0, ns = 0, scale = 100000000;
  for (const char c : whole) {
    if (c < '0' || c > '9') return std::nullopt;
    sec = sec * 10 + (c - '0');
  }
  for (const char c : frac) {
    if (c < '0' || c > '9') return std::nullopt;
    ns += (c - '0') * scale;
    scale /= 10;
  }
  return negative ? std::pair(-sec, -ns) : std::pair(sec, ns);
}
}  // namespace

std::optional<double> read_utc_start(const std::filesystem::path& file) {
  const auto text = read_utc_text(file);
  if (!text) return std::nullopt;
  return text->second;
}

double utc_start_offset(const std::filesystem::path& from, const std::filesystem::path& to) {
  const auto a = read_utc_text(from), b = read_utc_text(to);
  if (!a || !b) throw InputError(fmt::format("{}: file not found", (a ? to : from).string()));
  const auto da = decimal_ns(a->first), db = decimal_ns(b->first);
  if (!da || !db || std::abs(db->first - da->first) > 9'000'000'000LL) return b->second - a->second;
  // Nanoseconds as an integer: exact, then one rounding.
  const long long ns = (db->first - da->first) * 1'000'000'000LL + (db->second - da->second);
  return static_cast<double>(ns) / 1e9;
}

}  // namespace iceload::rundir
