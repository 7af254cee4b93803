// NMEA 0183 sentences as iceload writes them (`iceload replay`, the live outputs): the inverse of
// sentence.hpp for the sentences a run directory holds, each within 82 characters, with the
// resolution stated per field. format(x) read back by parse_sentence gives x to that resolution.
#pragma once

#include <string>
#include <string_view>

#include "iceload/nmea/sentence.hpp"

namespace iceload::nmea {

// "$" + body + "*HH" (the checksum of body).
std::string with_checksum(std::string_view body);

// The UTC date of a Unix time (proleptic Gregorian; the inverse of unix_time's day).
Date civil_date(double unix_seconds);

// hhmmss.ss of a second of the day, truncated to 0.01 s.
std::string format_utc(double seconds_of_day);

// talker + "GGA": lat/lon to 1e-6 minute (2 mm), HDOP 0.01, altitudes 1 mm; a quality < 0 or a
// NaN HDOP is written empty.
std::string format_gga(std::string_view talker, const Gga& g);
std::string format_hdt(std::string_view talker, double heading_deg);  // 1e-5°
// Relative wind (reference R), the angle wrapped into [0, 360) to 1e-3°, speed in m/s to 1 mm/s.
std::string format_mwv(std::string_view talker, double angle_deg, double speed);
// Shaft RPM: rpm to 0.001 rev/min, pitch to 0.001 % (status A).
std::string format_rpm(std::string_view talker, int shaft, double rpm, double pitch_pct);
std::string format_rsa(std::string_view talker, double starboard, double port);  // 1e-4
std::string format_zda(std::string_view talker, const Date& date, double seconds_of_day);
// Water speeds only (ground speeds status V), knots to 1e-5 kn.
std::string format_vbw(std::string_view talker, double longitudinal, double transverse);

}  // namespace iceload::nmea
