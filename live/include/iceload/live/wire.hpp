// The wire format of iceload's live streams (docs/live.md, "The streams"): where they come from
// (URLs) and the lines they carry. One definition, used by `iceload live` to read, by `iceload
// replay` to write, and by a lab writing its own IMU logger.
//
// Every stream is text, one line per sample, '\n'-terminated (a UDP datagram holds one or more
// whole lines; a trailing '\r' is ignored):
//   NMEA 0183   [STAMP ]$TTSSS,...*HH        STAMP: the logger's time (Unix s or ISO 8601 UTC)
//   IMU sample  IMU,k,seq,t,fx,fy,fz,wx,wy,wz
//       k    the IMU's number, 1-based, in vessel.toml's [[imu]] order
//       seq  the IMU's sample counter (0, 1, 2, ... per IMU; a gap is a lost sample)
//       t    the IMU clock's time of the sample, Unix s (the time base of iceload live)
//       f    specific force, m/s², and w angular rate, rad/s, in the IMU's own axes
//     numbers as C's strtod reads them, '.' decimal separator, no blanks.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace iceload::live {

// udp://HOST:PORT (HOST a multicast group 224.0.0.0/4 joins it), tcp://HOST:PORT.
struct Endpoint {
  enum class Kind { udp, tcp } kind = Kind::udp;
  std::string host;
  int port = 0;
  bool multicast = false;
  std::string url;  // as given
};
// InputError naming `key` (e.g. "--listen") and what is wrong.
Endpoint parse_endpoint(std::string_view url, std::string_view key);

struct ImuLine {
  int imu = 0;  // 1-based
  std::uint64_t seq = 0;
  double t = 0.0;                  // Unix s, the IMU clock
  std::array<double, 6> values{};  // fx, fy, fz, wx, wy, wz
};

bool is_imu_line(std::string_view line);  // starts with "IMU,"
// The line, or nullopt with the reason in `why`.
std::optional<ImuLine> parse_imu_line(std::string_view line, std::string* why = nullptr);
// Readings in their shortest round-trip form; t as format_stamp.
std::string format_imu_line(const ImuLine& sample);

// A time as the streams carry it: Unix seconds with 6 decimals (1 µs). The replay sends the
// times it formats, so both ends hold the same numbers: round_stamp(t) = parse(format(t)).
std::string format_stamp(double t_unix);
double round_stamp(double t_unix);

}  // namespace iceload::live
