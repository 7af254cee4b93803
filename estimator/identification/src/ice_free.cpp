// Ice-free seconds from the told-model residual (docs/identification.md, "Finding open water").
#include <algorithm>
#include <cmath>

#include "iceload/identification/identify.hpp"

namespace iceload::identification {

double IceFreeDetection::ice_free_seconds() const {
  return static_cast<double>(std::count(ice_free.begin(), ice_free.end(), true));
}

namespace {

// Running median of x over ±half samples (shrinking at the ends).
std::vector<double> running_median(const std::vector<double>& x, long half) {
  const long n = static_cast<long>(x.size());
  std::vector<double> out(x.size()), buf;
  for (long i = 0; i < n; ++i) {
    const long a = std::max(0L, i - half), b = std::min(n, i + half + 1);
    buf.assign(x.begin() + a, x.begin() + b);
    auto mid = buf.begin() + static_cast<long>(buf.size() / 2);
    std::nth_element(buf.begin(), mid, buf.end());
    out[static_cast<size_t>(i)] = *mid;
  }
  return out;
}

}  // namespace

IceFreeDetection detect_ice_free(const OpenWaterLog& log, const IceFreeOptions& o) {
  IceFreeDetection d;
  const size_t n = log.size();
  if (n == 0) return d;
  const double t0 = std::floor(log.t.front()), t1 = std::floor(log.t.back());
  const size_t seconds = static_cast<size_t>(t1 - t0) + 1;
  d.second_t.resize(seconds);
  for (size_t s = 0; s < seconds; ++s)
    d.second_t[s] = t0 + static_cast<double>(s);
  // Per second, the largest detrended residual over its σ, in any of X, Y, N.
  std::vector<double> score(seconds, 0.0);
  const long half = std::max(1L, std::lround(0.5 * o.trend_window * log.rate));
  for (int k = 0; k < 3; ++k) {
    std::vector<double> r(n);
    for (size_t i = 0; i < n; ++i)
      r[i] = log.residual[i](k);
    const std::vector<double> trend = running_median(r, half);
    for (size_t i = 0; i < n; ++i) {
      const double sigma = std::max(log.sigma[i](k), 1e-9);
      const double z = std::abs(r[i] - trend[i]) / sigma;
      const auto s = static_cast<size_t>(std::floor(log.t[i]) - t0);
      score[s] = std::max(score[s], std::isfinite(z) ? z : 1e300);
    }
  }
  // Quiet over the window around each second, and over the guard either side.
  const long reach = std::lround(std::max(0.0, 0.5 * (o.window - 1.0)) + o.guard);
  std::vector<bool> quiet(seconds);
  for (size_t s = 0; s < seconds; ++s)
    quiet[s] = score[s] < o.threshold && d.second_t[s] >= log.t.front() + o.settle;
  d.ice_free.assign(seconds, false);
  for (long s = 0; s < static_cast<long>(seconds); ++s) {
    bool ok = true;
    for (long j = std::max(0L, s - reach); ok && j <= std::min<long>(seconds - 1, s + reach); ++j)
      ok = quiet[static_cast<size_t>(j)];
    d.ice_free[static_cast<size_t>(s)] = ok;
  }
  // Runs of at least min_length.
  for (size_t s = 0; s < seconds;) {
    if (!d.ice_free[s]) {
      ++s;
      continue;
    }
    size_t e = s;
    while (e < seconds && d.ice_free[e])
      ++e;
    const double len = static_cast<double>(e - s);
    if (len >= o.min_length) {
      d.windows.push_back({d.second_t[s], d.second_t[e - 1] + 1.0});
    } else {
      std::fill(d.ice_free.begin() + static_cast<long>(s),
                d.ice_free.begin() + static_cast<long>(e), false);
    }
    s = e;
  }
  return d;
}

}  // namespace iceload::identification
