// NMEA 0183 sentences as iceload reads them (../shared/spec/nmea.md, docs/nmea.md): one line in,
// one typed sentence or the reason it was dropped out. Parsing only — no clock, no state, no
// units beyond SI (knots → m/s, km/h → m/s, ddmm.mmmm → degrees). A line is
//   [logger stamp] $TTSSS,field,...*HH
// with any two-letter talker TT, the checksum HH the XOR of the bytes between `$` and `*` (either
// case), at most 82 characters from `$` to the checksum. An empty field is "no value" (NaN, or
// -1 for whole numbers). A sentence whose status field says V (invalid) is dropped, by kind.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace iceload::nmea {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kKnot = 1852.0 / 3600.0;  // m/s
inline constexpr int kMaxLength = 82;             // characters from `$` to the checksum's end

// GGA: a GNSS fix.
struct Gga {
  double utc = kNaN;  // s of the day
  double lat_deg = kNaN, lon_deg = kNaN;
  int quality = -1;  // 0 no fix, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, 6 estimated, ...
  int satellites = -1;
  double hdop = kNaN;
  double alt_msl = kNaN;           // m, antenna above mean sea level
  double geoid_separation = kNaN;  // m, geoid above the ellipsoid
  // The antenna's height above the WGS84 ellipsoid (field 9 + field 11; the separation taken as 0
  // when the receiver leaves it empty).
  double alt_ellipsoid() const;
};

struct Date {
  int year = 0, month = 0, day = 0;  // full year (RMC's two digits: 1980–2079)
};

// RMC: recommended minimum navigation data (status A; V is dropped).
struct Rmc {
  double utc = kNaN;
  double lat_deg = kNaN, lon_deg = kNaN;
  double sog = kNaN;      // m/s, speed over ground
  double cog_deg = kNaN;  // course over ground, true
  std::optional<Date> date;
};

// VTG: course and speed over ground.
struct Vtg {
  double cog_deg = kNaN;  // true
  double sog = kNaN;      // m/s (from knots, else from km/h)
};

// HDT (gyrocompass) and THS (with its mode; V is dropped): true heading.
struct Heading {
  double heading_deg = kNaN;
  char mode = 0;  // THS: A autonomous, E estimated, M manual, S simulator; HDT: 0
};

// MWV: wind speed and angle (status A).
struct Mwv {
  double angle_deg = kNaN;
  bool relative = true;  // reference R; T is theoretical (true)
  double speed = kNaN;   // m/s (from K km/h, M m/s, N knots)
};

// RPM: shaft or engine revolutions (status A).
struct Rpm {
  char source = 'S';        // S shaft, E engine
  int number = -1;          // 0 single or centre line; odd starboard, even port (by convention)
  double rpm = kNaN;        // rev/min; negative: counter-clockwise
  double pitch_pct = kNaN;  // % of maximum pitch; negative: astern
};

// RSA: rudder sensor angles (each side with its own status; an invalid side is NaN).
struct Rsa {
  double starboard = kNaN;  // or single; the sensor's relative units (docs/nmea.md)
  double port = kNaN;
};

// ZDA: time and date.
struct Zda {
  double utc = kNaN;
  Date date;
  int zone_hours = 0, zone_minutes = 0;
};

// GST: GNSS pseudorange error statistics.
struct Gst {
  double utc = kNaN;
  double rms = kNaN;                                            // of the range residuals, m
  double sigma_major = kNaN, sigma_minor = kNaN;                // m, error ellipse
  double orientation_deg = kNaN;                                // of the semi-major axis, true
  double sigma_lat = kNaN, sigma_lon = kNaN, sigma_alt = kNaN;  // m
};

// ROT: rate of turn (status A).
struct Rot {
  double rate_deg_per_min = kNaN;  // negative: bow to port
};

// VBW: dual ground/water speed. The water speeds NaN when their status is V, the ground speeds
// likewise; a sentence with both V is dropped.
struct Vbw {
  double water_longitudinal = kNaN, water_transverse = kNaN;    // m/s; transverse < 0: port
  double ground_longitudinal = kNaN, ground_transverse = kNaN;  // m/s
};

// VHW: water speed and heading.
struct Vhw {
  double heading_true_deg = kNaN, heading_magnetic_deg = kNaN;
  double water_speed = kNaN;  // m/s (from knots, else from km/h)
};

using Data = std::variant<Gga, Rmc, Vtg, Heading, Mwv, Rpm, Rsa, Zda, Gst, Rot, Vbw, Vhw>;

// A sentence read: its talker ("GP"), type ("GGA") and fields.
struct Sentence {
  std::string talker, type;
  Data data;
};

// Why a line gave no sentence; each kind is counted by the readers.
enum class Drop {
  none,
  empty,             // a blank line
  no_start,          // no `$` (or only a `!` encapsulated sentence)
  too_long,          // more than 82 characters
  no_checksum,       // no `*HH` at the end
  bad_checksum,      // HH is not the XOR
  bad_address,       // not two talker letters and three type letters (or `P` proprietary)
  unknown_sentence,  // a well-formed sentence iceload does not read (counted, skipped)
  bad_field,         // a field that is not what its place needs, or fields missing
  status_invalid,    // a status field V (or THS mode V)
  bad_stamp,         // a logger stamp before `$` that is neither Unix seconds nor ISO 8601
};
std::string_view to_string(Drop drop);  // "bad checksum", ...

struct Parsed {
  std::optional<Sentence> sentence;  // when drop == none
  Drop drop = Drop::none;
  std::string detail;  // for bad_field and bad_stamp: which field, what it holds
};

// One sentence, from `$` to the checksum (trailing CR, LF and blanks ignored).
Parsed parse_sentence(std::string_view text);

// The checksum of the bytes between `$` and `*`, as the two hexadecimal digits are read.
std::uint8_t checksum(std::string_view between);

// A logged line: an optional logger stamp before the sentence, as Unix seconds ("1440072000.123")
// or ISO 8601 UTC ("2015-08-20T12:00:00.123Z", a space for the T, the Z optional), then blanks.
struct Line {
  std::optional<double> stamp_unix;  // s since 1970-01-01 UTC
  Parsed parsed;
};
Line parse_line(std::string_view line);

// The Unix time of an ISO 8601 UTC stamp or of Unix seconds; nullopt when it is neither.
std::optional<double> parse_stamp(std::string_view text);

// The Unix time of a UTC date and second of the day (proleptic Gregorian).
double unix_time(const Date& date, double seconds_of_day);

}  // namespace iceload::nmea
