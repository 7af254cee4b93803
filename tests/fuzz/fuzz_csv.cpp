// The run directory's CSV reader (rundir/csv.hpp) on one file's text, in memory: the header, then
// every row of every header column and of the last one alone, with and without the time and NaN
// checks. A row that reads must keep the reader's promises (finite values, increasing time).
#include <cmath>
#include <memory>
#include <sstream>

#include "fuzz_support.hpp"
#include "iceload/rundir/csv.hpp"

namespace {

using namespace iceload;

void read_all(std::string_view text, const std::vector<std::string>& columns, CsvOptions options) {
  CsvReader r(std::make_unique<std::istringstream>(std::string(text)), "fuzz.csv", columns,
              options);
  double last_t = -INFINITY;
  int last_line = 0;
  while (r.next()) {
    // the reader's promises
    if (r.values().size() != r.columns().size()) fuzz::finding("row of the wrong width");
    if (r.line() <= last_line) fuzz::finding("line numbers do not increase");
    last_line = r.line();
    for (double v : r.values()) {
      if (!options.allow_nan && !std::isfinite(v)) fuzz::finding("a non-finite value read");
    }
    if (options.check_time) {
      if (!(r.time() > last_t)) fuzz::finding("time does not increase");
      last_t = r.time();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text = fuzz::as_text(data, size);
  std::vector<std::string> header;
  fuzz::refusal_is_fine([&] {
    std::istringstream in{std::string(text)};
    header = csv_header(in, "fuzz.csv");
  });
  if (header.empty()) return 0;
  // every header column, then the last alone, under each set of checks
  for (const CsvOptions options :
       {CsvOptions{}, CsvOptions{false, false}, CsvOptions{true, true}}) {
    fuzz::refusal_is_fine([&] { read_all(text, header, options); });
    fuzz::refusal_is_fine([&] { read_all(text, {header.back()}, options); });
  }
  return 0;
}
