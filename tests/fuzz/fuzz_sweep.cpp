// The sweep file (`iceload sweep`, scenarios/sweep.hpp): every case expanded and parsed, relative
// paths resolving in scenarios/sweeps/ as for the bundled sweeps.
#include "fuzz_support.hpp"
#include "iceload/scenarios/sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace iceload;
  fuzz::refusal_is_fine([&] {
    scenarios::parse_sweep_text(fuzz::as_text(data, size), "sweep.toml",
                                ICELOAD_SOURCE_DIR "/scenarios/sweeps");
  });
  return 0;
}
