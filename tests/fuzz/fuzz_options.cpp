// The estimator's options file (`iceload estimate --options`, estimator/pipeline.hpp).
#include "fuzz_support.hpp"
#include "iceload/estimator/pipeline.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace iceload;
  fuzz::refusal_is_fine(
      [&] { parse_pipeline_options_text(fuzz::as_text(data, size), "options.toml"); });
  return 0;
}
