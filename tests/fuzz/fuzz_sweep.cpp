// The sweep file (`iceload sweep`, scenarios/sweep.hpp): every case expanded and parsed, relative
// paths resolving in scenarios/sweeps/ as for the bundled sweeps. A sweep parses every case (75 ms
// each under the sanitizers), so one of a thousand cases is slow by design, not a hang: inputs
// asking for more than kMaxCases are skipped.
#include <toml++/toml.h>

#include <algorithm>

#include "fuzz_support.hpp"
#include "iceload/scenarios/sweep.hpp"

namespace {

constexpr double kMaxCases = 32;

// The values of the axes under `t`, multiplied (an empty axis counts as one: it is refused).
double axis_product(const toml::table& t) {
  double n = 1.0;
  for (auto&& [key, node] : t) {
    if (const toml::array* a = node.as_array()) n *= std::max<double>(1.0, double(a->size()));
    if (const toml::table* sub = node.as_table()) n *= axis_product(*sub);
  }
  return n;
}

// The cases a sweep file asks for, from its TOML alone (0 when it is not TOML).
double cases_asked(std::string_view text) {
  try {
    const toml::table doc = toml::parse(text);
    const double repeat = std::max<double>(1.0, double(doc["sweep"]["repeat"].value_or(1)));
    const toml::table* axes = doc["axes"].as_table();
    return repeat * (axes ? axis_product(*axes) : 1.0);
  } catch (const toml::parse_error&) {
    return 0.0;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace iceload;
  const std::string_view text = fuzz::as_text(data, size);
  if (cases_asked(text) > kMaxCases) return 0;
  fuzz::refusal_is_fine([&] {
    scenarios::parse_sweep_text(text, "sweep.toml", ICELOAD_SOURCE_DIR "/scenarios/sweeps");
  });
  return 0;
}
