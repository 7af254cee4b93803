// vessel.toml (estimator/vessel.hpp) from its text; what parses is written back by vessel_to_toml
// (the writer of the run's vessel.toml and of `iceload identify`'s vessel.identified.toml), which
// must parse again to the same text. A negative zero is the one known difference, and harmless:
// written "-0", it reads back as the TOML integer 0 (docs/fuzzing.md).
#include "fuzz_support.hpp"
#include "iceload/estimator/vessel.hpp"

namespace {

// `text` with every number "-0" (after a space or '[', before ',', ']' or a line end) made "0".
std::string without_negative_zeros(std::string text) {
  for (size_t at = text.find("-0"); at != std::string::npos; at = text.find("-0", at + 1)) {
    const bool before = at > 0 && (text[at - 1] == ' ' || text[at - 1] == '[');
    const bool after = at + 2 < text.size() &&
                       (text[at + 2] == ',' || text[at + 2] == ']' || text[at + 2] == '\n');
    if (before && after) text.erase(at, 1);
  }
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace iceload;
  fuzz::refusal_is_fine([&] {
    const VesselParams v = parse_vessel_toml_string(fuzz::as_text(data, size), "vessel.toml");
    // the round trip through the writer
    const std::string written = vessel_to_toml(v);
    try {
      const std::string again = vessel_to_toml(parse_vessel_toml_string(written, "written"));
      if (again != without_negative_zeros(written))
        fuzz::finding("vessel_to_toml does not round-trip:\n" + written + "\nread back:\n" + again);
    } catch (const InputError& e) {
      fuzz::finding(std::string("the written vessel.toml is refused: ") + e.what() + "\n" +
                    written);
    }
  });
  return 0;
}
