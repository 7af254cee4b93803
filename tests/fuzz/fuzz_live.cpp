// The receiver of iceload live (live/live_estimator.hpp): the input is what the network brings,
// line by line — NMEA 0183 (stamped or not), IMU lines, anything — from two sources in turn, one
// millisecond apart; a line "@S" moves the wall clock S seconds on (the alignment wait runs out),
// "#" closes the current source. The lines go to a pipeline that checks the alignment's
// promises: epochs in increasing time, every other sample after the previous epoch and not after
// the next, finite readings for the IMUs marked valid, at least one valid IMU.
#include <array>
#include <charconv>
#include <cmath>

#include "checking_pipeline.hpp"
#include "fuzz_support.hpp"
#include "iceload/live/live_estimator.hpp"

using namespace iceload;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text = fuzz::as_text(data, size);
  VesselParams vessel;
  vessel.imus.resize(2);
  vessel.speed_log.present = true;
  fuzz::refusal_is_fine([&] {
    live::LiveEstimator est(vessel, std::make_unique<fuzz::CheckingPipeline>(true, true),
                            live::LiveOptions{}, [](const Estimate&, double) {});
    double wall = 0.0;
    int line_no = 0;
    for (size_t from = 0; from <= text.size();) {
      const size_t end = std::min(text.find('\n', from), text.size());
      const std::string_view line = text.substr(from, end - from);
      from = end + 1;
      const int source = 1 + (line_no++ % 2);
      wall += 0.001;
      if (line.starts_with("@")) {
        double jump = 0.0;
        std::from_chars(line.data() + 1, line.data() + line.size(), jump);
        if (std::isfinite(jump) && jump > 0.0 && jump < 1e6) wall += jump;
        est.on_time(wall);
      } else if (line == "#") {
        est.on_line({"", wall, source, true});
      } else {
        est.on_line({std::string(line), wall, source, false});
      }
    }
    est.finish();
  });
  return 0;
}
