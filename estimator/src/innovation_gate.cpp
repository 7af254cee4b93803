#include "iceload/estimator/innovation_gate.hpp"

#include <fmt/format.h>

namespace iceload {

std::optional<std::string> InnovationGate::message(std::string_view what, Verdict verdict) const {
  const long n = rejected_;
  if (verdict == Verdict::reset) {
    return fmt::format(
        "{}: {} rejected in a row (NIS above {:.1f}), {} in all: restarted at the "
        "sensor",
        what, reset_after_, threshold_, n);
  }
  if (verdict != Verdict::rejected) return std::nullopt;
  if (n == 1 || n == 10 || n == 100 || n == 1000 || n % 10000 == 0) {
    return fmt::format("{} rejected by the innovation gate (NIS above {:.1f}): {} so far", what,
                       threshold_, n);
  }
  return std::nullopt;
}

}  // namespace iceload
