// vessel.toml (estimator/vessel.hpp) from its text; what parses is written back by vessel_to_toml
// (the writer of the run's vessel.toml and of `iceload identify`'s vessel.identified.toml), which
// must parse again to the same text.
#include "fuzz_support.hpp"
#include "iceload/estimator/vessel.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace iceload;
  fuzz::refusal_is_fine([&] {
    const VesselParams v = parse_vessel_toml_string(fuzz::as_text(data, size), "vessel.toml");
    // the round trip through the writer
    const std::string written = vessel_to_toml(v);
    try {
      if (vessel_to_toml(parse_vessel_toml_string(written, "written")) != written)
        fuzz::finding("vessel_to_toml does not round-trip:\n" + written);
    } catch (const InputError& e) {
      fuzz::finding(std::string("the written vessel.toml is refused: ") + e.what() + "\n" +
                    written);
    }
  });
  return 0;
}
