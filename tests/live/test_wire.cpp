// The live streams' wire format (live/wire.hpp): URLs, the IMU line, the stamps.
#include <gtest/gtest.h>

#include <cmath>

#include "iceload/live/wire.hpp"
#include "iceload/rundir/error.hpp"

namespace iceload::live {
namespace {

TEST(Wire, Endpoints) {
  const Endpoint u = parse_endpoint("udp://0.0.0.0:10110", "--listen");
  EXPECT_EQ(u.kind, Endpoint::Kind::udp);
  EXPECT_EQ(u.host, "0.0.0.0");
  EXPECT_EQ(u.port, 10110);
  EXPECT_FALSE(u.multicast);
  EXPECT_TRUE(parse_endpoint("udp://239.192.0.1:6000", "--listen").multicast);
  EXPECT_EQ(parse_endpoint("tcp://localhost:5000", "--to").kind, Endpoint::Kind::tcp);
  for (const char* bad :
       {"http://a:1", "udp://a", "udp://a:x", "udp://a:70000", "udp://:5", "tcp://239.1.1.1:5"}) {
    try {
      parse_endpoint(bad, "--listen");
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--listen"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(Wire, ImuLineRoundTripsExactly) {
  ImuLine s;
  s.imu = 3;
  s.seq = 123456789012ull;
  s.t = round_stamp(1440072000.0 + 0.01 * 7);
  s.values = {0.06735719832842435, -1e-300, 9.782054147908056, 0.1, -0.2, 3.0e-17};
  const std::string text = format_imu_line(s);
  const auto r = parse_imu_line(text + "\r\n");
  ASSERT_TRUE(r) << text;
  EXPECT_EQ(r->imu, 3);
  EXPECT_EQ(r->seq, s.seq);
  EXPECT_EQ(r->t, s.t);            // the stamp as sent
  EXPECT_EQ(r->values, s.values);  // shortest round-trip: bit for bit
  EXPECT_TRUE(is_imu_line(text));
  EXPECT_FALSE(is_imu_line("$GPGGA,..."));
}

TEST(Wire, MalformedImuLinesSayWhy) {
  const std::pair<const char*, const char*> cases[] = {
      {"IMU,1,0,1.0,0,0,9.8,0,0", "10 fields"},     {"IMU,1,0,1.0,0,0,9.8,0,0,0,7", "10 fields"},
      {"IMU,0,0,1.0,0,0,9.8,0,0,0", "IMU number"},  {"IMU,1,-1,1.0,0,0,9.8,0,0,0", "sequence"},
      {"IMU,1,0,abc,0,0,9.8,0,0,0", "time"},        {"IMU,1,0,1.0,0,nan,9.8,0,0,0", "field 6"},
      {"IMU,1,0,1.0,0,1e999,9.8,0,0,0", "field 6"}, {"IMU,1,0,1.0,0, 1,9.8,0,0,0", "field 6"},
  };
  for (const auto& [line, why] : cases) {
    std::string reason;
    EXPECT_FALSE(parse_imu_line(line, &reason)) << line;
    EXPECT_NE(reason.find(why), std::string::npos) << line << ": " << reason;
  }
}

TEST(Wire, StampsAreMicroseconds) {
  EXPECT_EQ(format_stamp(1440072000.123456789), "1440072000.123457");
  // the replay's t on its UTC clock, as both ends read it
  const double t = round_stamp(946684800.0 + 0.07);
  EXPECT_EQ(format_stamp(t), "946684800.070000");
  EXPECT_EQ(round_stamp(t), t);
}

}  // namespace
}  // namespace iceload::live
