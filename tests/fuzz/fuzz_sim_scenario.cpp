// The simulator's scenario file (`iceload simulate`, simulator/scenario.hpp).
#include "fuzz_support.hpp"
#include "iceload/simulator/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace iceload;
  fuzz::refusal_is_fine(
      [&] { sim::parse_scenario_string(fuzz::as_text(data, size), "scenario.toml"); });
  return 0;
}
