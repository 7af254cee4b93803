// metrics.json (rundir/metrics.hpp), read leniently; what reads is written back and must read
// again to the same text.
#include "fuzz_support.hpp"
#include "iceload/rundir/metrics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace iceload;
  fuzz::refusal_is_fine([&] {
    const rundir::Metrics m = rundir::parse_metrics_text(fuzz::as_text(data, size), "metrics.json");
    // the round trip through the writer
    const std::string written = rundir::metrics_json(m);
    try {
      if (rundir::metrics_json(rundir::parse_metrics_text(written, "written")) != written)
        fuzz::finding("metrics_json does not round-trip:\n" + written);
    } catch (const InputError& e) {
      fuzz::finding(std::string("the written metrics.json is refused: ") + e.what());
    }
  });
  return 0;
}
