// A sweep directory's plan.json read back (`iceload sweep --merge`, collect_sweep in
// scenarios/sweep_results.hpp), then summary.csv written from it.
#include "fuzz_support.hpp"
#include "iceload/scenarios/sweep_results.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace iceload;
  const fuzz::ScratchDir dir;
  dir.write("plan.json", fuzz::as_text(data, size));
  fuzz::refusal_is_fine([&] {
    const scenarios::SweepResults r = scenarios::collect_sweep(dir.path());
    scenarios::write_summary_csv(r, dir.path() / "summary.csv");
  });
  return 0;
}
