#include "iceload/live/wire.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "iceload/rundir/error.hpp"

namespace iceload::live {

namespace {
bool read_double(std::string_view text, double& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size() && std::isfinite(out);
}
template <typename Int>
bool read_int(std::string_view text, Int& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}
}  // namespace

Endpoint parse_endpoint(std::string_view url, std::string_view key) {
  Endpoint e;
  e.url = std::string(url);
  auto fail = [&](std::string_view why) {
    throw InputError(
        fmt::format("{} {}: {} (expected udp://HOST:PORT or tcp://HOST:PORT)", key, url, why));
  };
  std::string_view rest;
  if (url.starts_with("udp://")) {
    e.kind = Endpoint::Kind::udp, rest = url.substr(6);
  } else if (url.starts_with("tcp://")) {
    e.kind = Endpoint::Kind::tcp, rest = url.substr(6);
  } else {
    fail("unknown scheme");
  }
  const size_t colon = rest.rfind(':');
  if (colon == std::string_view::npos || colon == 0) fail("no HOST:PORT");
  e.host = std::string(rest.substr(0, colon));
  if (!read_int(rest.substr(colon + 1), e.port) || e.port < 0 || e.port > 65535)
    fail("the port is not a number 0–65535");
  // an IPv4 multicast group: 224.0.0.0–239.255.255.255
  int first = 0;
  const size_t dot = e.host.find('.');
  if (dot != std::string::npos && read_int(std::string_view(e.host).substr(0, dot), first))
    e.multicast = first >= 224 && first <= 239;
  if (e.multicast && e.kind == Endpoint::Kind::tcp) fail("a multicast group over TCP");
  return e;
}

bool is_imu_line(std::string_view line) {
  return line.starts_with("IMU,");
}

std::optional<ImuLine> parse_imu_line(std::string_view line, std::string* why) {
  auto fail = [&](std::string text) -> std::optional<ImuLine> {
    if (why) *why = std::move(text);
    return std::nullopt;
  };
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || line.back() == ' '))
    line.remove_suffix(1);
  if (!is_imu_line(line)) return fail("not an IMU line (IMU,...)");
  std::array<std::string_view, 10> f;
  size_t n = 0, from = 0;
  while (from <= line.size() && n < f.size()) {
    const size_t comma = std::min(line.find(',', from), line.size());
    f[n++] = line.substr(from, comma - from);
    from = comma + 1;
  }
  if (n != 10 || from <= line.size()) return fail("not 10 fields (IMU,k,seq,t,fx,fy,fz,wx,wy,wz)");
  ImuLine s;
  if (!read_int(f[1], s.imu) || s.imu < 1) return fail(fmt::format("IMU number '{}'", f[1]));
  if (!read_int(f[2], s.seq)) return fail(fmt::format("sequence number '{}'", f[2]));
  if (!read_double(f[3], s.t)) return fail(fmt::format("time '{}'", f[3]));
  for (size_t i = 0; i < 6; ++i)
    if (!read_double(f[4 + i], s.values[i]))
      return fail(fmt::format("field {} '{}' is not a finite number", 5 + i, f[4 + i]));
  return s;
}

std::string format_imu_line(const ImuLine& s) {
  return fmt::format("IMU,{},{},{},{}", s.imu, s.seq, format_stamp(s.t), fmt::join(s.values, ","));
}

std::string format_stamp(double t_unix) {
  return fmt::format("{:.6f}", t_unix);
}

double round_stamp(double t_unix) {
  const std::string text = format_stamp(t_unix);
  double out = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), out);
  return out;
}

}  // namespace iceload::live
