#include "iceload/ingest/nav_decoder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace iceload::ingest {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double wrap360(double deg) {
  const double w = std::fmod(deg, 360.0);
  return w < 0.0 ? w + 360.0 : w;
}
}  // namespace

const char* to_string(NavStream stream) {
  switch (stream) {
    case NavStream::gnss:
      return "gnss";
    case NavStream::heading:
      return "heading";
    case NavStream::wind:
      return "wind";
    case NavStream::propulsion:
      return "propulsion";
    case NavStream::speed_log:
      return "speed_log";
  }
  return "?";
}

NavDecoder::NavDecoder(const ImportConfig& config, bool speed_log, bool rudder_absent)
    : config_(config),
      speed_log_(speed_log),
      rpm_stbd_(kNaN),
      rpm_port_(kNaN),
      pd_stbd_(kNaN),
      pd_port_(kNaN),
      rudder_stbd_(rudder_absent ? 0.0 : kNaN),
      rudder_port_(rudder_absent ? 0.0 : kNaN) {}

bool talker_accepted(const ImportConfig& config, const nmea::Sentence& s) {
  const auto allowed = config.talkers.find(s.type);
  return allowed == config.talkers.end() ||
         std::find(allowed->second.begin(), allowed->second.end(), s.talker) !=
             allowed->second.end();
}

std::string talker_refused(const nmea::Sentence& s) {
  return fmt::format("{} from talker {} (not in [talkers])", s.type, s.talker);
}

void NavDecoder::add(double t, const nmea::Sentence& s, NavSink& sink) {
  const std::string& type = s.type;
  bool ok = true;
  if (const auto* g = std::get_if<nmea::Gga>(&s.data)) {
    ok = sink.add(NavStream::gnss,
                  {t, g->lat_deg, g->lon_deg, g->alt_ellipsoid(), double(g->quality), g->hdop});
  } else if (const auto* h = std::get_if<nmea::Heading>(&s.data)) {
    ok = sink.add(NavStream::heading, {t, wrap360(h->heading_deg)});
  } else if (const auto* w = std::get_if<nmea::Mwv>(&s.data)) {
    if (!w->relative) {
      ++skipped["MWV theoretical (T), not relative"];
      return;
    }
    ok = sink.add(NavStream::wind, {t, w->speed, w->angle_deg});
  } else if (const auto* p = std::get_if<nmea::Rpm>(&s.data)) {
    if (p->source != 'S' && p->source != 0) {
      ++skipped["RPM of an engine (E), not a shaft"];
      return;
    }
    const bool stbd = p->number == config_.shaft_starboard, port = p->number == config_.shaft_port;
    if (!stbd && !port) {
      ++skipped[fmt::format("RPM of shaft {} (not in [shafts])", p->number)];
      return;
    }
    // NMEA: negative rpm turns counter-clockwise; ahead is clockwise for a right-handed screw
    const double sign =
        (stbd ? config_.starboard_right_handed : config_.port_right_handed) ? 1.0 : -1.0;
    (stbd ? rpm_stbd_ : rpm_port_) = sign * p->rpm;
    (stbd ? pd_stbd_ : pd_port_) = p->pitch_pct / 100.0 * config_.max_pitch_ratio;
    if (std::isnan(rpm_stbd_) || std::isnan(rpm_port_) || std::isnan(rudder_stbd_)) {
      ++used[type];
      return;  // a row once both shafts and the rudder are known
    }
    ok = sink.set(NavStream::propulsion,
                  {t, rpm_port_, rpm_stbd_, pd_port_, pd_stbd_, rudder_port_, rudder_stbd_});
  } else if (const auto* a = std::get_if<nmea::Rsa>(&s.data)) {
    // a single rudder (port empty) is both
    rudder_stbd_ = a->starboard * config_.rudder_scale;
    rudder_port_ = std::isnan(a->port) ? rudder_stbd_ : a->port * config_.rudder_scale;
  } else if (const auto* v = std::get_if<nmea::Vbw>(&s.data)) {
    if (!speed_log_) {
      ++skipped["VBW (vessel.toml has no [speed_log])"];
      return;
    }
    if (std::isnan(v->water_longitudinal)) {
      ++skipped["VBW without water speeds"];
      return;
    }
    ok = sink.add(
        NavStream::speed_log,
        {t, v->water_longitudinal, std::isnan(v->water_transverse) ? 0.0 : v->water_transverse});
  } else if (std::holds_alternative<nmea::Rmc>(s.data) ||
             std::holds_alternative<nmea::Zda>(s.data)) {
    // the time base's; positions come from GGA
  } else {
    ++skipped[fmt::format("{} (read, not used by a run directory yet)", type)];
    return;
  }
  if (ok) ++used[type];
}

}  // namespace iceload::ingest
