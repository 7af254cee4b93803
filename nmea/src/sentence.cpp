// NMEA 0183 parsing: the framing (stamp, `$`, address, checksum), then one reader per sentence
// type over its comma-separated fields.
#include "iceload/nmea/sentence.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <vector>

namespace iceload::nmea {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
    s.remove_suffix(1);
  return s;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool is_upper(char c) {
  return c >= 'A' && c <= 'Z';
}

// A field that does not fit its place: the reader stops with this.
struct FieldError {
  std::string detail;
};

// The fields of one sentence after its address, read by position (1-based as in nmea.md); a
// field past the end is empty.
class Fields {
 public:
  Fields(std::string_view type, std::string_view body) : type_(type) {
    size_t start = 0;
    while (true) {
      const size_t comma = body.find(',', start);
      fields_.push_back(
          body.substr(start, comma == std::string_view::npos ? body.npos : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
  }
  std::string_view text(int i) const {
    return i >= 1 && static_cast<size_t>(i) <= fields_.size() ? fields_[static_cast<size_t>(i) - 1]
                                                              : std::string_view{};
  }
  [[noreturn]] void fail(int i, std::string_view what) const {
    throw FieldError{fmt::format("{} field {} '{}': {}", type_, i, text(i), what)};
  }
  // A decimal number; NaN for an empty field.
  double number(int i) const {
    const std::string_view s = text(i);
    if (s.empty()) return kNaN;
    double v = 0.0;
    const char* first = s.data();
    if (*first == '+') ++first;
    const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
      fail(i, "not a number");
    return v;
  }
  // A whole number ≥ 0; -1 for an empty field.
  int whole(int i) const {
    const std::string_view s = text(i);
    if (s.empty()) return -1;
    int v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || v < 0) fail(i, "not a whole number");
    return v;
  }
  // One character of `allowed`; 0 for an empty field.
  char letter(int i, std::string_view allowed) const {
    const std::string_view s = text(i);
    if (s.empty()) return 0;
    if (s.size() != 1 || allowed.find(s[0]) == std::string_view::npos)
      fail(i, fmt::format("expected one of {}", allowed));
    return s[0];
  }
  // hhmmss(.ss) as seconds of the day; NaN for an empty field.
  double utc(int i) const {
    const std::string_view s = text(i);
    if (s.empty()) return kNaN;
    if (s.size() < 6) fail(i, "not hhmmss.ss");
    for (size_t k = 0; k < 6; ++k)
      if (s[k] < '0' || s[k] > '9') fail(i, "not hhmmss.ss");
    const int h = (s[0] - '0') * 10 + (s[1] - '0'), m = (s[2] - '0') * 10 + (s[3] - '0');
    double sec = (s[4] - '0') * 10 + (s[5] - '0');
    if (s.size() > 6) {
      if (s[6] != '.' || s.size() == 7) fail(i, "not hhmmss.ss");
      double frac = 0.0;
      const auto [end, ec] = std::from_chars(s.data() + 6, s.data() + s.size(), frac);
      if (ec != std::errc() || end != s.data() + s.size()) fail(i, "not hhmmss.ss");
      sec += frac;
    }
    if (h > 23 || m > 59 || sec >= 61.0) fail(i, "not a time of day");
    return 3600.0 * h + 60.0 * m + sec;
  }
  // (d)ddmm.mmmm with its hemisphere letter in field i + 1; NaN when both are empty.
  double angle(int i, char positive, char negative, double max_deg) const {
    const double v = number(i);
    const char hemi = letter(i + 1, std::string{positive, negative});
    if (std::isnan(v) && hemi == 0) return kNaN;
    if (std::isnan(v) || hemi == 0) fail(std::isnan(v) ? i : i + 1, "half of a position");
    if (v < 0.0) fail(i, "negative; the hemisphere letter gives the sign");
    const double deg = std::floor(v / 100.0), min = v - 100.0 * deg;
    if (min >= 60.0 || deg + min / 60.0 > max_deg) fail(i, "not (d)ddmm.mmmm");
    return (hemi == negative ? -1.0 : 1.0) * (deg + min / 60.0);
  }
  // A status field: true for A, false for V (the sentence is then dropped by the caller).
  bool valid(int i) const { return letter(i, "AV") != 'V'; }

 private:
  std::string_view type_;
  std::vector<std::string_view> fields_;
};

// A sentence with a status V: dropped, by kind.
struct Invalid {};

// A speed with its unit letter in the next field: N knots, K km/h, M m/s.
double speed(const Fields& f, int i) {
  const double v = f.number(i);
  switch (f.letter(i + 1, "NKM")) {
    case 'N':
      return v * kKnot;
    case 'K':
      return v / 3.6;
    case 'M':
      return v;
    default:
      if (!std::isnan(v)) f.fail(i + 1, "a speed needs its unit (N, K or M)");
      return kNaN;
  }
}

Date ddmmyy(const Fields& f, int i) {
  const std::string_view s = f.text(i);
  if (s.size() != 6) f.fail(i, "not ddmmyy");
  for (char c : s)
    if (c < '0' || c > '9') f.fail(i, "not ddmmyy");
  Date d;
  d.day = (s[0] - '0') * 10 + (s[1] - '0');
  d.month = (s[2] - '0') * 10 + (s[3] - '0');
  const int yy = (s[4] - '0') * 10 + (s[5] - '0');
  d.year = yy >= 80 ? 1900 + yy : 2000 + yy;  // GPS began in 1980
  if (d.month < 1 || d.month > 12 || d.day < 1 || d.day > 31) f.fail(i, "not a date");
  return d;
}

Data read(std::string_view type, const Fields& f) {
  if (type == "GGA") {
    Gga g;
    g.utc = f.utc(1);
    g.lat_deg = f.angle(2, 'N', 'S', 90.0);
    g.lon_deg = f.angle(4, 'E', 'W', 180.0);
    g.quality = f.whole(6);
    if (g.quality > 9) f.fail(6, "not a fix quality (0–9)");
    g.satellites = f.whole(7);
    g.hdop = f.number(8);
    g.alt_msl = f.number(9);
    if (!std::isnan(g.alt_msl) && f.letter(10, "M") != 'M') f.fail(10, "the altitude needs M");
    g.geoid_separation = f.number(11);
    return g;
  }
  if (type == "RMC") {
    if (!f.valid(2)) throw Invalid{};
    Rmc r;
    r.utc = f.utc(1);
    r.lat_deg = f.angle(3, 'N', 'S', 90.0);
    r.lon_deg = f.angle(5, 'E', 'W', 180.0);
    r.sog = f.number(7) * kKnot;
    r.cog_deg = f.number(8);
    if (!f.text(9).empty()) r.date = ddmmyy(f, 9);
    return r;
  }
  if (type == "VTG") {
    Vtg v;
    v.cog_deg = f.number(1);
    v.sog = f.text(5).empty() ? f.number(7) / 3.6 : f.number(5) * kKnot;
    return v;
  }
  if (type == "HDT") {
    Heading h;
    h.heading_deg = f.number(1);
    if (std::isnan(h.heading_deg)) f.fail(1, "no heading");
    return h;
  }
  if (type == "THS") {
    Heading h;
    h.heading_deg = f.number(1);
    h.mode = f.letter(2, "AEMSV");
    if (h.mode == 'V') throw Invalid{};
    if (std::isnan(h.heading_deg)) f.fail(1, "no heading");
    return h;
  }
  if (type == "MWV") {
    if (!f.valid(5)) throw Invalid{};
    Mwv m;
    m.angle_deg = f.number(1);
    m.relative = f.letter(2, "RT") != 'T';
    m.speed = speed(f, 3);
    return m;
  }
  if (type == "RPM") {
    if (!f.valid(5)) throw Invalid{};
    Rpm r;
    r.source = f.letter(1, "SE");
    r.number = f.whole(2);
    r.rpm = f.number(3);
    r.pitch_pct = f.number(4);
    return r;
  }
  if (type == "RSA") {
    Rsa r;
    if (f.valid(2)) r.starboard = f.number(1);
    if (f.valid(4)) r.port = f.number(3);
    if (f.letter(2, "AV") == 'V' && f.letter(4, "AV") != 'A') throw Invalid{};
    return r;
  }
  if (type == "ZDA") {
    Zda z;
    z.utc = f.utc(1);
    z.date.day = f.whole(2), z.date.month = f.whole(3), z.date.year = f.whole(4);
    if (z.date.day < 1 || z.date.day > 31) f.fail(2, "not a day");
    if (z.date.month < 1 || z.date.month > 12) f.fail(3, "not a month");
    if (z.date.year < 1980 || z.date.year > 9999) f.fail(4, "not a year");
    // the local zone: hours 00 to ±13, minutes 00–59 (a number beyond an int is no zone, and
    // converting it would be undefined)
    const double zh = f.number(5), zm = f.number(6);
    if (!std::isnan(zh) && !(std::abs(zh) <= 13.0)) f.fail(5, "not a zone's hours (0 to ±13)");
    if (!std::isnan(zm) && !(zm >= 0.0 && zm < 60.0)) f.fail(6, "not a zone's minutes (0–59)");
    z.zone_hours = std::isnan(zh) ? 0 : static_cast<int>(zh);
    z.zone_minutes = std::isnan(zm) ? 0 : static_cast<int>(zm);
    return z;
  }
  if (type == "GST") {
    Gst g;
    g.utc = f.utc(1);
    g.rms = f.number(2);
    g.sigma_major = f.number(3), g.sigma_minor = f.number(4);
    g.orientation_deg = f.number(5);
    g.sigma_lat = f.number(6), g.sigma_lon = f.number(7), g.sigma_alt = f.number(8);
    return g;
  }
  if (type == "ROT") {
    if (!f.valid(2)) throw Invalid{};
    Rot r;
    r.rate_deg_per_min = f.number(1);
    return r;
  }
  if (type == "VBW") {
    Vbw v;
    const bool water = f.valid(3), ground = f.valid(6);
    if (!water && !ground) throw Invalid{};
    if (water) {
      v.water_longitudinal = f.number(1) * kKnot;
      v.water_transverse = f.number(2) * kKnot;
    }
    if (ground) {
      v.ground_longitudinal = f.number(4) * kKnot;
      v.ground_transverse = f.number(5) * kKnot;
    }
    return v;
  }
  if (type == "VHW") {
    Vhw v;
    v.heading_true_deg = f.number(1);
    v.heading_magnetic_deg = f.number(3);
    v.water_speed = f.text(5).empty() ? f.number(7) / 3.6 : f.number(5) * kKnot;
    return v;
  }
  throw Drop::unknown_sentence;
}

// Days from 1970-01-01 of a proleptic Gregorian date (H. Hinnant, "chrono-Compatible Low-Level
// Date Algorithms", days_from_civil).
long days_from_civil(int y, int m, int d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

}  // namespace

double Gga::alt_ellipsoid() const {
  return alt_msl + (std::isnan(geoid_separation) ? 0.0 : geoid_separation);
}

std::string_view to_string(Drop drop) {
  switch (drop) {
    case Drop::none:
      return "none";
    case Drop::empty:
      return "empty line";
    case Drop::no_start:
      return "no sentence ($)";
    case Drop::too_long:
      return "longer than 82 characters";
    case Drop::no_checksum:
      return "no checksum";
    case Drop::bad_checksum:
      return "bad checksum";
    case Drop::bad_address:
      return "bad address";
    case Drop::unknown_sentence:
      return "unknown sentence";
    case Drop::bad_field:
      return "bad field";
    case Drop::status_invalid:
      return "status V (invalid)";
    case Drop::bad_stamp:
      return "bad logger stamp";
  }
  return "?";
}

std::uint8_t checksum(std::string_view between) {
  std::uint8_t x = 0;
  for (char c : between)
    x ^= static_cast<std::uint8_t>(c);
  return x;
}

Parsed parse_sentence(std::string_view text) {
  Parsed out;
  auto drop = [&](Drop d, std::string detail = {}) {
    out.drop = d;
    out.detail = std::move(detail);
    return out;
  };
  const std::string_view s = trim(text);
  if (s.empty()) return drop(Drop::empty);
  if (s.front() != '$') return drop(Drop::no_start);
  if (s.size() > static_cast<size_t>(kMaxLength)) return drop(Drop::too_long);
  const size_t star = s.rfind('*');
  if (star == std::string_view::npos || star + 3 != s.size()) return drop(Drop::no_checksum);
  const int hi = hex_digit(s[star + 1]), lo = hex_digit(s[star + 2]);
  if (hi < 0 || lo < 0) return drop(Drop::no_checksum);
  const std::string_view between = s.substr(1, star - 1);
  const std::uint8_t sum = checksum(between);
  if (sum != static_cast<std::uint8_t>(hi * 16 + lo))
    return drop(Drop::bad_checksum,
                fmt::format("{:02X} computed, {} given", sum, s.substr(star + 1)));
  const size_t comma = between.find(',');
  const std::string_view address = between.substr(0, comma);
  if (address.size() != 5 || !std::all_of(address.begin(), address.end(), is_upper)) {
    if (!address.empty() && address.front() == 'P')
      return drop(Drop::unknown_sentence);  // proprietary
    return drop(Drop::bad_address, std::string(address));
  }
  if (address.front() == 'P') return drop(Drop::unknown_sentence);
  const std::string_view talker = address.substr(0, 2), type = address.substr(2);
  const std::string_view body =
      comma == std::string_view::npos ? std::string_view{} : between.substr(comma + 1);
  try {
    Sentence sentence{std::string(talker), std::string(type), read(type, Fields(type, body))};
    out.sentence = std::move(sentence);
    return out;
  } catch (const FieldError& e) {
    return drop(Drop::bad_field, e.detail);
  } catch (const Invalid&) {
    return drop(Drop::status_invalid, std::string(type));
  } catch (Drop d) {
    return drop(d, std::string(type));
  }
}

std::optional<double> parse_stamp(std::string_view text) {
  const std::string_view s = trim(text);
  if (s.empty()) return std::nullopt;
  auto digits = [&](size_t at, size_t n, int& v) {
    if (at + n > s.size()) return false;
    v = 0;
    for (size_t k = at; k < at + n; ++k) {
      if (s[k] < '0' || s[k] > '9') return false;
      v = v * 10 + (s[k] - '0');
    }
    return true;
  };
  // ISO 8601: YYYY-MM-DDThh:mm:ss[.fff][Z]
  if (s.size() >= 19 && s[4] == '-') {
    int y, mo, d, h, mi, sec;
    if (!digits(0, 4, y) || s[4] != '-' || !digits(5, 2, mo) || s[7] != '-' || !digits(8, 2, d) ||
        (s[10] != 'T' && s[10] != ' ') || !digits(11, 2, h) || s[13] != ':' || !digits(14, 2, mi) ||
        s[16] != ':' || !digits(17, 2, sec))
      return std::nullopt;
    // the years of satellite navigation: a stamp before 1980 is no logger's clock
    if (y < 1980 || y > 2200 || mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 ||
        sec > 60)
      return std::nullopt;
    std::string_view rest = s.substr(19);
    double frac = 0.0;
    if (!rest.empty() && rest.front() == '.') {
      size_t n = 1;
      while (n < rest.size() && rest[n] >= '0' && rest[n] <= '9')
        ++n;
      if (n == 1) return std::nullopt;
      std::from_chars(rest.data(), rest.data() + n, frac);
      rest.remove_prefix(n);
    }
    if (rest == "Z") rest = {};
    if (!rest.empty()) return std::nullopt;
    return unix_time(Date{y, mo, d}, 3600.0 * h + 60.0 * mi + sec + frac);
  }
  // Unix seconds
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v) || v < 0.0)
    return std::nullopt;
  return v;
}

Line parse_line(std::string_view line) {
  Line out;
  const std::string_view s = trim(line);
  const size_t dollar = s.find('$');
  if (dollar == std::string_view::npos) {
    out.parsed.drop = s.empty() ? Drop::empty : Drop::no_start;
    return out;
  }
  const std::string_view prefix = trim(s.substr(0, dollar));
  if (!prefix.empty()) {
    out.stamp_unix = parse_stamp(prefix);
    if (!out.stamp_unix) {
      out.parsed.drop = Drop::bad_stamp;
      out.parsed.detail = std::string(prefix.substr(0, 40));
      return out;
    }
  }
  out.parsed = parse_sentence(s.substr(dollar));
  return out;
}

double unix_time(const Date& date, double seconds_of_day) {
  return 86400.0 * static_cast<double>(days_from_civil(date.year, date.month, date.day)) +
         seconds_of_day;
}

}  // namespace iceload::nmea
