// The closed-loop scenario file (`iceload run`, scenarios/scenario.hpp), relative paths resolving
// in scenarios/library/ as for the library's files.
#include "fuzz_support.hpp"
#include "iceload/scenarios/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace iceload;
  fuzz::refusal_is_fine([&] {
    scenarios::parse_scenario_text(fuzz::as_text(data, size), "scenario.toml",
                                   ICELOAD_SOURCE_DIR "/scenarios/library");
  });
  return 0;
}
