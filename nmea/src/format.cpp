#include "iceload/nmea/format.hpp"

#include <fmt/format.h>

#include <cmath>

namespace iceload::nmea {

namespace {
// ddmm.mmmmmm (or dddmm.mmmmmm) and the hemisphere letter.
std::string angle(double deg, int degree_digits, char positive, char negative) {
  const char hemisphere = deg < 0.0 ? negative : positive;
  const double a = std::abs(deg);
  double whole = std::floor(a);
  double minutes = (a - whole) * 60.0;
  // minutes that round up to 60.000000 carry into the degrees
  if (std::round(minutes * 1e6) >= 60.0e6) whole += 1.0, minutes = 0.0;
  return fmt::format("{:0{}d}{:09.6f},{}", static_cast<int>(whole), degree_digits, minutes,
                     hemisphere);
}
std::string number_or_empty(double v, int decimals) {
  return std::isnan(v) ? std::string() : fmt::format("{:.{}f}", v, decimals);
}
}  // namespace

Date civil_date(double unix_seconds) {
  // days to civil (H. Hinnant, "chrono-Compatible Low-Level Date Algorithms")
  const long z = static_cast<long>(std::floor(unix_seconds / 86400.0)) + 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const long doe = z - era * 146097;
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long mp = (5 * doy + 2) / 153;
  const long d = doy - (153 * mp + 2) / 5 + 1;
  const long m = mp < 10 ? mp + 3 : mp - 9;
  return Date{static_cast<int>(yoe + era * 400 + (m <= 2 ? 1 : 0)), static_cast<int>(m),
              static_cast<int>(d)};
}

std::string with_checksum(std::string_view body) {
  return fmt::format("${}*{:02X}", body, checksum(body));
}

std::string format_utc(double s) {
  // truncated to the hundredth (as receivers do: 23:59:59.999 stays in its day); the 1e-6
  // keeps a binary 0.29999… at 0.29
  long cs = static_cast<long>(std::floor(s * 100.0 + 1e-6));
  cs = ((cs % 8640000) + 8640000) % 8640000;
  const long h = cs / 360000, m = cs / 6000 % 60, sec = cs / 100 % 60, frac = cs % 100;
  return fmt::format("{:02d}{:02d}{:02d}.{:02d}", h, m, sec, frac);
}

std::string format_gga(std::string_view talker, const Gga& g) {
  return with_checksum(
      fmt::format("{}GGA,{},{},{},{},{},{},{},M,{},M,,", talker, format_utc(g.utc),
                  angle(g.lat_deg, 2, 'N', 'S'), angle(g.lon_deg, 3, 'E', 'W'),
                  g.quality < 0 ? std::string() : fmt::format("{}", g.quality),
                  g.satellites < 0 ? std::string() : fmt::format("{:02d}", g.satellites),
                  number_or_empty(g.hdop, 2), number_or_empty(g.alt_msl, 3),
                  number_or_empty(g.geoid_separation, 3)));
}

std::string format_hdt(std::string_view talker, double heading_deg) {
  return with_checksum(fmt::format("{}HDT,{:.5f},T", talker, heading_deg));
}

std::string format_mwv(std::string_view talker, double angle_deg, double speed) {
  double a = std::fmod(angle_deg, 360.0);
  if (a < 0.0) a += 360.0;
  if (std::round(a * 1e3) >= 360.0e3) a = 0.0;
  return with_checksum(fmt::format("{}MWV,{:.3f},R,{:.3f},M,A", talker, a, speed));
}

std::string format_rpm(std::string_view talker, int shaft, double rpm, double pitch_pct) {
  return with_checksum(fmt::format("{}RPM,S,{},{:.3f},{:.3f},A", talker, shaft, rpm, pitch_pct));
}

std::string format_rsa(std::string_view talker, double starboard, double port) {
  return with_checksum(fmt::format("{}RSA,{:.4f},A,{:.4f},A", talker, starboard, port));
}

std::string format_zda(std::string_view talker, const Date& date, double seconds_of_day) {
  return with_checksum(fmt::format("{}ZDA,{},{:02d},{:02d},{:04d},00,00", talker,
                                   format_utc(seconds_of_day), date.day, date.month, date.year));
}

std::string format_vbw(std::string_view talker, double longitudinal, double transverse) {
  return with_checksum(
      fmt::format("{}VBW,{:.5f},{:.5f},A,,,V", talker, longitudinal / kKnot, transverse / kKnot));
}

}  // namespace iceload::nmea
