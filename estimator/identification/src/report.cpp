// The identification as text (what `iceload identify` prints).
#include <fmt/format.h>

#include "iceload/identification/identify.hpp"

namespace iceload::identification {

std::string format_identification(const Identification& id) {
  std::string s;
  auto out = std::back_inserter(s);
  fmt::format_to(out, "open water: {:.0f} s in {} window(s)\n", id.seconds, id.windows.size());
  for (const auto& [log, w] : id.windows)
    fmt::format_to(out, "  {}: {:.0f}–{:.0f} s\n", log, w.from, w.to);
  fmt::format_to(out, "\n{:<44} {:>12} {:>12} {:>11}\n", "parameter", "told", "identified", "σ");
  for (const FittedParameter& p : id.parameters) {
    if (p.fitted) {
      fmt::format_to(out, "{:<44} {:>12.5g} {:>12.5g} {:>11.3g}\n", p.key, p.told, p.value,
                     p.sigma);
    } else {
      fmt::format_to(out, "{:<44} {:>12.5g} {:>12} {:>11}\n", p.key, p.told, "(held)", "");
    }
  }
  const auto m = static_cast<Eigen::Index>(id.fitted_keys.size());
  if (m > 1) {
    fmt::format_to(out, "\ncorrelations of the identified parameters:\n");
    for (Eigen::Index i = 0; i < m; ++i) {
      fmt::format_to(out, "  {:<44}", id.fitted_keys[static_cast<size_t>(i)]);
      for (Eigen::Index j = 0; j <= i; ++j)
        fmt::format_to(out, " {:>6.2f}", id.correlation(i, j));
      fmt::format_to(out, "\n");
    }
  }
  fmt::format_to(out,
                 "\nwhat the data determine (σ in units of the prior σ; weights of each "
                 "combination):\n");
  for (const Identification::Combination& c : id.combinations) {
    fmt::format_to(out, "  σ {:9.3g}:", c.sigma_prior_units);
    for (const auto& [key, w] : c.weights)
      fmt::format_to(out, " {:+.2f} {}", w, key);
    fmt::format_to(out, "\n");
  }
  fmt::format_to(out, "\nnet open-water surge force (1 − t) T − R by speed:\n");
  fmt::format_to(out, "  {:>6} {:>6} {:>12} {:>12} {:>10} {:>14}\n", "m/s", "s", "told kN",
                 "fitted kN", "σ kN", "(1 − t) T kN");
  for (const SurgeBalance& b : id.surge)
    fmt::format_to(out, "  {:>6.1f} {:>6.0f} {:>12.1f} {:>12.1f} {:>10.2f} {:>14.1f}\n", b.speed,
                   b.seconds, b.told_net / 1e3, b.fitted_net / 1e3, b.sigma / 1e3, b.thrust / 1e3);
  fmt::format_to(out,
                 "\nresidual RMS (X, Y, N): told {:.1f} kN, {:.1f} kN, {:.0f} kN m; identified "
                 "{:.1f} kN, {:.1f} kN, {:.0f} kN m (variance ×{:.1f}, ×{:.1f}, ×{:.1f} for their "
                 "serial correlation)\n",
                 id.rms_told.x() / 1e3, id.rms_told.y() / 1e3, id.rms_told.z() / 1e3,
                 id.rms_fitted.x() / 1e3, id.rms_fitted.y() / 1e3, id.rms_fitted.z() / 1e3,
                 id.variance_inflation.x(), id.variance_inflation.y(), id.variance_inflation.z());
  for (const std::string& msg : id.messages)
    fmt::format_to(out, "note: {}\n", msg);
  return s;
}

}  // namespace iceload::identification
