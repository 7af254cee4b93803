// The sentences iceload writes (nmea/format.hpp) read back by its parser (sentence.hpp) to the
// stated resolution, within NMEA's 82 characters, with a checksum the parser accepts.
#include <gtest/gtest.h>

#include <cmath>

#include "iceload/nmea/format.hpp"
#include "iceload/nmea/sentence.hpp"

namespace iceload::nmea {
namespace {

template <typename T>
T read(const std::string& text) {
  const Parsed p = parse_sentence(text);
  EXPECT_EQ(p.drop, Drop::none) << text << ": " << to_string(p.drop) << " " << p.detail;
  EXPECT_LE(text.size(), size_t(kMaxLength)) << text;
  return std::get<T>(p.sentence.value().data);
}

TEST(NmeaFormat, GgaRoundTripsToTheStatedResolution) {
  for (const auto& [lat, lon] : {std::pair{80.50008955491214, 10.000154153352563},
                                 {-33.9, -151.25},
                                 {0.0, 0.0},
                                 {89.9999999999, -179.9999999999}}) {
    Gga g;
    g.utc = 45296.78, g.lat_deg = lat, g.lon_deg = lon, g.quality = 4, g.hdop = 0.9,
    g.alt_msl = 30.46946, g.geoid_separation = 0.0;
    const Gga r = read<Gga>(format_gga("GP", g));
    // 1e-6 minute of arc, half of it by rounding: 1.7e-8°
    EXPECT_NEAR(r.lat_deg, lat, 0.5e-6 / 60.0 + 1e-12);
    EXPECT_NEAR(r.lon_deg, lon, 0.5e-6 / 60.0 + 1e-12);
    EXPECT_NEAR(r.utc, 45296.78, 1e-9);
    EXPECT_EQ(r.quality, 4);
    EXPECT_NEAR(r.hdop, 0.9, 1e-12);
    EXPECT_NEAR(r.alt_ellipsoid(), 30.46946, 0.5e-3 + 1e-12);
  }
  // minutes that round to 60 carry into the degrees
  Gga g;
  g.utc = 0.0, g.lat_deg = 10.0 - 1e-10, g.lon_deg = 20.0, g.quality = 1, g.alt_msl = 0.0;
  const std::string text = format_gga("GN", g);
  EXPECT_NE(text.find("1000.000000,N"), std::string::npos) << text;
  EXPECT_NEAR(read<Gga>(text).lat_deg, 10.0, 1e-9);
  // unknown quality and HDOP: empty fields, read back as not given
  g.quality = -1, g.hdop = kNaN;
  const Gga empty = read<Gga>(format_gga("GP", g));
  EXPECT_EQ(empty.quality, -1);
  EXPECT_TRUE(std::isnan(empty.hdop));
}

TEST(NmeaFormat, TheOtherSentencesRoundTrip) {
  EXPECT_NEAR(read<Heading>(format_hdt("HE", 359.999994)).heading_deg, 359.99999, 1e-9);
  const Mwv w = read<Mwv>(format_mwv("WI", -45.0, 12.3456));
  EXPECT_NEAR(w.angle_deg, 315.0, 1e-9);  // wrapped into [0, 360)
  EXPECT_NEAR(w.speed, 12.346, 1e-9);
  EXPECT_TRUE(w.relative);
  const Rpm r = read<Rpm>(format_rpm("RC", 2, -123.4567, 87.6543));
  EXPECT_EQ(r.number, 2);
  EXPECT_NEAR(r.rpm, -123.457, 1e-9);
  EXPECT_NEAR(r.pitch_pct, 87.654, 1e-9);
  const Rsa a = read<Rsa>(format_rsa("RC", -12.34567, 3.0));
  EXPECT_NEAR(a.starboard, -12.3457, 1e-9);
  EXPECT_NEAR(a.port, 3.0, 1e-12);
  const Zda z = read<Zda>(format_zda("GP", Date{2015, 8, 20}, 86399.999));
  EXPECT_EQ(z.date.year, 2015);
  EXPECT_EQ(z.date.month, 8);
  EXPECT_EQ(z.date.day, 20);
  EXPECT_NEAR(z.utc, 86399.99, 1e-9);  // truncated: the day does not roll over
  const Vbw v = read<Vbw>(format_vbw("VD", 5.5, -0.25));
  EXPECT_NEAR(v.water_longitudinal, 5.5, 0.5e-5 * kKnot);
  EXPECT_NEAR(v.water_transverse, -0.25, 0.5e-5 * kKnot);
  EXPECT_TRUE(std::isnan(v.ground_longitudinal));
}

TEST(NmeaFormat, UtcIsTruncatedNotRounded) {
  EXPECT_EQ(format_utc(0.0), "000000.00");
  EXPECT_EQ(format_utc(0.29), "000000.29");  // 0.29 × 100 is 28.999… in binary
  EXPECT_EQ(format_utc(3723.456), "010203.45");
  EXPECT_EQ(format_utc(86399.999), "235959.99");
}

TEST(NmeaFormat, CivilDateInvertsUnixTime) {
  // every day from 1969 to 2101, and the time of day not moving the date
  for (long day = -365; day < 48000; day += 1) {
    const double t = 86400.0 * static_cast<double>(day);
    const Date d = civil_date(t + 86399.5);
    ASSERT_EQ(unix_time(d, 0.0), t) << d.year << "-" << d.month << "-" << d.day;
  }
  const Date leap = civil_date(unix_time(Date{2016, 2, 29}, 43200.0));
  EXPECT_EQ(leap.year, 2016);
  EXPECT_EQ(leap.month, 2);
  EXPECT_EQ(leap.day, 29);
}

TEST(NmeaFormat, ChecksumIsTheParsersXor) {
  // the GGA example of the NMEA references (gpsinformation.org, "GGA"): checksum 47
  const std::string s =
      with_checksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
  EXPECT_EQ(s, "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47");
  EXPECT_EQ(parse_sentence(s).drop, Drop::none);
}

}  // namespace
}  // namespace iceload::nmea
