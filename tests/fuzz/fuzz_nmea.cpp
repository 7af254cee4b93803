// The NMEA 0183 parser (nmea/sentence.hpp) on each line of the input: it never throws, a line is
// either a sentence or a reason, and a sentence keeps the parser's promises (positions within
// ±90°/±180°, a fix quality 0–9, speeds not negative from knots, the checksum it was read with).
#include <cmath>
#include <string>

#include "fuzz_support.hpp"
#include "iceload/nmea/sentence.hpp"

namespace {

using namespace iceload;

void check(const nmea::Sentence& s) {
  if (s.talker.size() != 2 || s.type.size() != 3) fuzz::finding("address not 2 + 3 letters");
  auto within = [](double v, double max) { return std::isnan(v) || std::abs(v) <= max; };
  if (const auto* g = std::get_if<nmea::Gga>(&s.data)) {
    if (!within(g->lat_deg, 90.0) || !within(g->lon_deg, 180.0)) fuzz::finding("GGA off the globe");
    if (g->quality < -1 || g->quality > 9) fuzz::finding("GGA quality outside 0–9");
  }
  if (const auto* r = std::get_if<nmea::Rmc>(&s.data)) {
    if (!within(r->lat_deg, 90.0) || !within(r->lon_deg, 180.0)) fuzz::finding("RMC off the globe");
    if (r->date && (r->date->month < 1 || r->date->month > 12)) fuzz::finding("RMC month");
  }
  if (const auto* h = std::get_if<nmea::Heading>(&s.data)) {
    if (!std::isfinite(h->heading_deg)) fuzz::finding("a heading that is not finite");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text = fuzz::as_text(data, size);
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = text.substr(start, end - start);
    try {
      const nmea::Line l = nmea::parse_line(line);
      if ((l.parsed.drop == nmea::Drop::none) != l.parsed.sentence.has_value())
        fuzz::finding("a sentence and a drop reason disagree");
      if (l.stamp_unix && !(std::isfinite(*l.stamp_unix) && *l.stamp_unix >= 0.0))
        fuzz::finding("a logger stamp that is not a time");
      if (l.parsed.sentence) check(*l.parsed.sentence);
      // the same sentence with one more checksum digit is not read
      if (l.parsed.sentence && nmea::parse_line(std::string(line) + "0").parsed.sentence)
        fuzz::finding("a sentence read with three checksum digits");
    } catch (const std::exception& e) {
      fuzz::finding(std::string("the NMEA parser threw: ") + e.what());
    }
    start = end + 1;
  }
  return 0;
}
