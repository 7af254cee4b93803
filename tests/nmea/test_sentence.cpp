// NMEA 0183 sentences: the published examples read to their documented values, every sentence
// type iceload reads, the framing (checksum either case, any talker, 82 characters, logger
// stamps) and every reason a line is dropped. The checksums of the examples are the sources'
// own; those of the sentences written here were computed independently (Python's XOR of the
// bytes between `$` and `*`).
#include <gtest/gtest.h>

#include <cmath>

#include "iceload/nmea/format.hpp"
#include "iceload/nmea/sentence.hpp"

namespace iceload::nmea {
namespace {

template <class T>
T read(const std::string& text) {
  const Parsed p = parse_sentence(text);
  EXPECT_EQ(p.drop, Drop::none) << text << ": " << to_string(p.drop) << " " << p.detail;
  if (!p.sentence || !std::holds_alternative<T>(p.sentence->data)) {
    ADD_FAILURE() << text << ": not the expected type";
    return T{};
  }
  return std::get<T>(p.sentence->data);
}

Drop dropped(const std::string& text) {
  return parse_sentence(text).drop;
}

// The GGA and RMC examples of the NMEA literature (D. DePriest, "NMEA data"; gpsd's "NMEA
// Revealed"): 12:35:19 UTC, 48°07.038' N 11°31.000' E, 545.4 m above the geoid, 46.9 m geoid.
TEST(Nmea, GgaExample) {
  const Parsed p =
      parse_sentence("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47");
  ASSERT_TRUE(p.sentence) << p.detail;
  EXPECT_EQ(p.sentence->talker, "GP");
  EXPECT_EQ(p.sentence->type, "GGA");
  const Gga g = std::get<Gga>(p.sentence->data);
  EXPECT_DOUBLE_EQ(g.utc, 12 * 3600 + 35 * 60 + 19);
  EXPECT_NEAR(g.lat_deg, 48.0 + 7.038 / 60.0, 1e-12);
  EXPECT_NEAR(g.lon_deg, 11.0 + 31.0 / 60.0, 1e-12);
  EXPECT_EQ(g.quality, 1);
  EXPECT_EQ(g.satellites, 8);
  EXPECT_DOUBLE_EQ(g.hdop, 0.9);
  EXPECT_DOUBLE_EQ(g.alt_msl, 545.4);
  EXPECT_DOUBLE_EQ(g.geoid_separation, 46.9);
  EXPECT_NEAR(g.alt_ellipsoid(), 592.3, 1e-9);  // field 9 + field 11
}

TEST(Nmea, GgaSouthWestNoFixAndFractionalSeconds) {
  const Gga s = read<Gga>("$GNGGA,235959.95,8118.0001,S,01500.0000,W,4,20,0.7,30.1,M,-1.5,M,,*5E");
  EXPECT_NEAR(s.utc, 86399.95, 1e-9);
  EXPECT_NEAR(s.lat_deg, -(81.0 + 18.0001 / 60.0), 1e-12);
  EXPECT_NEAR(s.lon_deg, -15.0, 1e-12);
  EXPECT_EQ(s.quality, 4);  // RTK fixed
  EXPECT_NEAR(s.alt_ellipsoid(), 28.6, 1e-9);
  // no fix: quality 0, the altitude empty — read (the ingestion drops quality 0)
  const Gga n = read<Gga>("$GPGGA,000001.50,8118.000,N,01500.000,E,0,00,99.9,,,,,,*64");
  EXPECT_EQ(n.quality, 0);
  EXPECT_DOUBLE_EQ(n.hdop, 99.9);
  EXPECT_TRUE(std::isnan(n.alt_msl));
}

TEST(Nmea, RmcVtgExamples) {
  const Rmc r = read<Rmc>("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A");
  EXPECT_NEAR(r.sog, 22.4 * 1852.0 / 3600.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.cog_deg, 84.4);
  ASSERT_TRUE(r.date);
  EXPECT_EQ(r.date->year, 1994);
  EXPECT_EQ(r.date->month, 3);
  EXPECT_EQ(r.date->day, 23);
  EXPECT_EQ(dropped("$GPRMC,123519,V,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*7D"),
            Drop::status_invalid);
  // VTG: 54.7° true, 5.5 kn (10.2 km/h); knots preferred, km/h when knots are empty
  const Vtg v = read<Vtg>("$GPVTG,054.7,T,034.4,M,005.5,N,010.2,K*48");
  EXPECT_DOUBLE_EQ(v.cog_deg, 54.7);
  EXPECT_NEAR(v.sog, 5.5 * 1852.0 / 3600.0, 1e-12);
  EXPECT_NEAR(read<Vtg>("$GPVTG,054.7,T,,M,,N,010.2,K*4B").sog, 10.2 / 3.6, 1e-12);
}

// GST and ZDA: the examples of NovAtel's OEM7 commands and logs reference manual.
TEST(Nmea, GstZdaExamples) {
  const Gst g = read<Gst>("$GPGST,172814.0,0.006,0.023,0.020,273.6,0.023,0.020,0.031*6A");
  EXPECT_DOUBLE_EQ(g.utc, 17 * 3600 + 28 * 60 + 14);
  EXPECT_DOUBLE_EQ(g.rms, 0.006);
  EXPECT_DOUBLE_EQ(g.sigma_major, 0.023);
  EXPECT_DOUBLE_EQ(g.sigma_minor, 0.020);
  EXPECT_DOUBLE_EQ(g.orientation_deg, 273.6);
  EXPECT_DOUBLE_EQ(g.sigma_lat, 0.023);
  EXPECT_DOUBLE_EQ(g.sigma_lon, 0.020);
  EXPECT_DOUBLE_EQ(g.sigma_alt, 0.031);
  const Zda z = read<Zda>("$GPZDA,201530.00,04,07,2002,00,00*60");
  EXPECT_DOUBLE_EQ(z.utc, 20 * 3600 + 15 * 60 + 30);
  EXPECT_EQ(z.date.day, 4);
  EXPECT_EQ(z.date.month, 7);
  EXPECT_EQ(z.date.year, 2002);
  // 2002-07-04 20:15:30 UTC = 1025813730 s (date -u -d '2002-07-04 20:15:30' +%s)
  EXPECT_DOUBLE_EQ(unix_time(z.date, z.utc), 1025813730.0);
  // the local zone within ±13 h and 0–59 min (the live fuzz target found a zone of 1e20 minutes
  // converted to int: undefined behaviour)
  const Zda local = read<Zda>(with_checksum("GPZDA,201530.00,04,07,2002,-05,30"));
  EXPECT_EQ(local.zone_hours, -5);
  EXPECT_EQ(local.zone_minutes, 30);
  for (const char* zone : {"00,1e20", "14,00", "-1e300,00", "00,60", "00,-1"})
    EXPECT_EQ(dropped(with_checksum(std::string("GPZDA,201530.00,04,07,2002,") + zone)),
              Drop::bad_field)
        << zone;
}

TEST(Nmea, HeadingWindPropulsionRudderRateOfTurnSpeedLog) {
  EXPECT_DOUBLE_EQ(read<Heading>("$HEHDT,274.07,T*19").heading_deg, 274.07);
  const Heading ths = read<Heading>("$HETHS,123.45,A*1C");
  EXPECT_DOUBLE_EQ(ths.heading_deg, 123.45);
  EXPECT_EQ(ths.mode, 'A');
  const Mwv w = read<Mwv>("$WIMWV,045.0,R,12.5,N,A*14");
  EXPECT_DOUBLE_EQ(w.angle_deg, 45.0);
  EXPECT_TRUE(w.relative);
  EXPECT_NEAR(w.speed, 12.5 * 1852.0 / 3600.0, 1e-12);
  EXPECT_EQ(dropped("$WIMWV,270.0,T,5.0,M,V*31"), Drop::status_invalid);
  const Rpm r = read<Rpm>("$RCRPM,S,1,-95.5,42.0,A*73");
  EXPECT_EQ(r.source, 'S');
  EXPECT_EQ(r.number, 1);
  EXPECT_DOUBLE_EQ(r.rpm, -95.5);
  EXPECT_DOUBLE_EQ(r.pitch_pct, 42.0);
  EXPECT_EQ(dropped("$RCRPM,E,2,600,,V*65"), Drop::status_invalid);
  const Rsa both = read<Rsa>("$IIRSA,-3.5,A,4.0,A*6F");
  EXPECT_DOUBLE_EQ(both.starboard, -3.5);
  EXPECT_DOUBLE_EQ(both.port, 4.0);
  const Rsa single = read<Rsa>("$IIRSA,2.0,A,,V*7B");  // port invalid: NaN, starboard kept
  EXPECT_DOUBLE_EQ(single.starboard, 2.0);
  EXPECT_TRUE(std::isnan(single.port));
  EXPECT_EQ(dropped("$IIRSA,1.0,V,,*39"), Drop::status_invalid);
  EXPECT_DOUBLE_EQ(read<Rot>("$TIROT,-12.5,A*20").rate_deg_per_min, -12.5);
  const Vbw v = read<Vbw>("$VDVBW,10.2,-0.5,A,10.4,-0.3,A*51");
  EXPECT_NEAR(v.water_longitudinal, 10.2 * kKnot, 1e-12);
  EXPECT_NEAR(v.water_transverse, -0.5 * kKnot, 1e-12);
  EXPECT_NEAR(v.ground_longitudinal, 10.4 * kKnot, 1e-12);
  const Vbw ground_only = read<Vbw>("$VDVBW,10.2,-0.5,V,10.4,-0.3,A*46");
  EXPECT_TRUE(std::isnan(ground_only.water_longitudinal));
  EXPECT_NEAR(ground_only.ground_transverse, -0.3 * kKnot, 1e-12);
  EXPECT_EQ(dropped("$VDVBW,,,V,,,V*51"), Drop::status_invalid);
  const Vhw h = read<Vhw>("$VDVHW,230.5,T,215.0,M,11.3,N,20.9,K*4D");
  EXPECT_DOUBLE_EQ(h.heading_true_deg, 230.5);
  EXPECT_DOUBLE_EQ(h.heading_magnetic_deg, 215.0);
  EXPECT_NEAR(h.water_speed, 11.3 * kKnot, 1e-12);
}

TEST(Nmea, FramingAndEveryDrop) {
  // the checksum in lower case, trailing CR LF and blanks
  EXPECT_EQ(dropped("$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6a\r\n"),
            Drop::none);
  // a widely copied HDT example with a wrong checksum: 19 computed
  const Parsed bad = parse_sentence("$HEHDT,274.07,T*03");
  EXPECT_EQ(bad.drop, Drop::bad_checksum);
  EXPECT_EQ(bad.detail, "19 computed, 03 given");
  EXPECT_EQ(dropped(""), Drop::empty);
  EXPECT_EQ(dropped("GPGGA,1*00"), Drop::no_start);
  EXPECT_EQ(dropped("!AIVDM,1,1,,A,13aEOK?P00PD2wVMdLDRhgvL289?,0*26"), Drop::no_start);
  EXPECT_EQ(dropped("$HEHDT,274.07,T"), Drop::no_checksum);
  EXPECT_EQ(dropped("$HEHDT,274.07,T*1"), Drop::no_checksum);
  EXPECT_EQ(dropped("$HEHDT,274.07,T*G9"), Drop::no_checksum);
  EXPECT_EQ(dropped("$" + std::string(80, 'A') + "*00"), Drop::too_long);
  EXPECT_EQ(dropped("$PSXN,20,1,0,0,1*3B"), Drop::unknown_sentence);  // proprietary
  EXPECT_EQ(dropped("$GPXXX,1,2*4C"), Drop::unknown_sentence);
  EXPECT_EQ(dropped("$ERXDR,C,20.5,C,ENG1*3D"), Drop::unknown_sentence);
  // fields: a 5-digit time, 67 minutes, a number with a letter in it
  const Parsed t =
      parse_sentence("$GPGGA,12351,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*7E");
  EXPECT_EQ(t.drop, Drop::bad_field);
  EXPECT_EQ(t.detail, "GGA field 1 '12351': not hhmmss.ss");
  EXPECT_EQ(dropped("$GPGGA,123519,4867.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*41"),
            Drop::bad_field);
  const Parsed x =
      parse_sentence("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9x,545.4,M,46.9,M,,*3F");
  EXPECT_EQ(x.drop, Drop::bad_field);
  EXPECT_EQ(x.detail, "GGA field 8 '0.9x': not a number");
}

TEST(Nmea, LoggerStamps) {
  const std::string gga = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";
  const Line none = parse_line(gga);
  EXPECT_FALSE(none.stamp_unix);
  EXPECT_EQ(none.parsed.drop, Drop::none);
  // 2015-08-20T12:00:00.123Z = 1440072000.123 s (date -u -d '2015-08-20 12:00:00' +%s)
  const Line iso = parse_line("2015-08-20T12:00:00.123Z " + gga);
  ASSERT_TRUE(iso.stamp_unix);
  EXPECT_NEAR(*iso.stamp_unix, 1440072000.123, 1e-6);
  EXPECT_EQ(iso.parsed.drop, Drop::none);
  const Line space = parse_line("2015-08-20 12:00:00 " + gga);  // a space for the T, no Z
  ASSERT_TRUE(space.stamp_unix);
  EXPECT_DOUBLE_EQ(*space.stamp_unix, 1440072000.0);
  const Line unix = parse_line("1440072000.5\t" + gga);
  ASSERT_TRUE(unix.stamp_unix);
  EXPECT_DOUBLE_EQ(*unix.stamp_unix, 1440072000.5);
  EXPECT_EQ(parse_line("yesterday " + gga).parsed.drop, Drop::bad_stamp);
  EXPECT_EQ(parse_line("2015-13-20T12:00:00Z " + gga).parsed.drop, Drop::bad_stamp);
  // a year before satellite navigation (found by fuzzing: it gave a negative Unix time)
  EXPECT_EQ(parse_line("0015-08-20T12:00:00.123Z " + gga).parsed.drop, Drop::bad_stamp);
  // the midnight and leap-year arithmetic: 2016-02-29 and 2000-03-01 (date -u +%s)
  EXPECT_DOUBLE_EQ(unix_time({2016, 2, 29}, 0.0), 1456704000.0);
  EXPECT_DOUBLE_EQ(unix_time({2000, 3, 1}, 86399.0), 951955199.0);
}

}  // namespace
}  // namespace iceload::nmea
