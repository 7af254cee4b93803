#include "iceload/live/outputs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/quality.hpp"
#include "iceload/nmea/format.hpp"
#include "iceload/rundir/utc.hpp"

namespace iceload::live {

namespace {
// A JSON number; NaN and infinities as null.
std::string num(double v) {
  return std::isfinite(v) ? fmt::format("{}", v) : "null";
}
std::string vec3(const Vec3& v, double scale = 1.0) {
  return fmt::format("[{},{},{}]", num(v.x() * scale), num(v.y() * scale), num(v.z() * scale));
}
std::string per_dof(const Vec6& v, const std::array<bool, 6>& dofs) {
  std::string out = "{";
  for (int i = 0; i < 6; ++i) {
    if (!dofs[static_cast<size_t>(i)]) continue;
    if (out.size() > 1) out += ',';
    out += fmt::format("\"{}\":{}", kDofNames[static_cast<size_t>(i)], num(v(i)));
  }
  return out + "}";
}
double seconds_of_day(double unix_s) {
  const double d = std::fmod(unix_s, 86400.0);
  return d < 0.0 ? d + 86400.0 : d;
}
// The four DoFs of the sentences: X, Y, K, N.
constexpr std::array<int, 4> kSentenceDofs = {0, 1, 3, 5};
}  // namespace

std::string estimate_json(const Estimate& e, const std::array<bool, 6>& dofs, bool uncertainty,
                          double utc_start) {
  const double utc = utc_start + e.t;
  std::string dof_list, names;
  for (int i = 0; i < 6; ++i) {
    if (!dofs[static_cast<size_t>(i)]) continue;
    dof_list += fmt::format("{}\"{}\"", dof_list.empty() ? "" : ",", kDofNames[size_t(i)]);
  }
  for (int bit = 0; bit < 32; ++bit) {
    if (!(e.quality & (1u << bit))) continue;
    names += fmt::format("{}\"{}\"", names.empty() ? "" : ",", quality_name(bit));
  }
  std::string out = fmt::format(
      "{{\"type\":\"estimate\",\"t\":{},\"utc\":{},\"utc_iso\":\"{}\",\"dofs\":[{}],\"ice\":{}",
      num(e.t), num(utc), rundir::iso8601_utc(utc), dof_list, per_dof(e.ice, dofs));
  if (uncertainty) out += fmt::format(",\"ice_sigma\":{}", per_dof(e.ice_sigma, dofs));
  out += fmt::format(
      ",\"euler_deg\":{},\"v_b\":{},\"omega_b_deg\":{},\"p_n\":{},\"imus_used\":{},\"quality\":{},"
      "\"quality_names\":[{}]",
      vec3(e.euler, kRadToDeg), vec3(e.v_b), vec3(e.omega_b, kRadToDeg), vec3(e.p_n), e.imus_used,
      e.quality, names);
  if (uncertainty)
    out += fmt::format(",\"nis\":{{\"gnss\":{},\"heading\":{},\"load\":{}}}", num(e.nis_gnss),
                       num(e.nis_heading), num(e.nis_load));
  return out + "}";
}

std::string estimate_nmea(const Estimate& e, const std::array<bool, 6>& dofs, bool uncertainty,
                          double utc_start) {
  const std::string utc = nmea::format_utc(seconds_of_day(utc_start + e.t));
  auto fields = [&](const Vec6& v) {
    std::string out;
    for (int i : kSentenceDofs) {
      out += ',';
      if (dofs[static_cast<size_t>(i)] && std::isfinite(v(i)))
        out += fmt::format("{:.1f}", v(i) / 1e3);
    }
    return out;
  };
  std::string out =
      nmea::with_checksum(fmt::format("PICEL,{}{},{:X}", utc, fields(e.ice), e.quality)) + "\n";
  if (uncertainty)
    out += nmea::with_checksum(fmt::format("PICES,{}{}", utc, fields(e.ice_sigma))) + "\n";
  return out;
}

void LatencyHistogram::add(double seconds) {
  ++count_;
  max_ = std::max(max_, seconds);
  const double bin = std::max(0.0, seconds) / kBin;
  if (bin >= static_cast<double>(bins_.size())) {
    ++over_;
  } else {
    ++bins_[static_cast<size_t>(bin)];
  }
}

double LatencyHistogram::percentile(double p) const {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const double target = p / 100.0 * static_cast<double>(count_);
  long seen = 0;
  for (size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (static_cast<double>(seen) >= target) return (static_cast<double>(i) + 0.5) * kBin;
  }
  return max_;
}

}  // namespace iceload::live
