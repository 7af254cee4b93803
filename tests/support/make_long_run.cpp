// Writes a long synthetic run directory for the logs-of-days benchmark (tools/bench_long_log.sh,
// docs/performance.md): the analytic steady turn with roll, pitch and heave of the bundled
// example, continuous for any length (no concatenation, no jump), with the noise of
// long_log_options (synthetic_run.hpp), Oden's vessel.toml. Memory is flat: rows are written as
// they are made. Usage: make_long_run DIR SECONDS
#include <cstdio>
#include <cstdlib>
#include <string>

#include "support/synthetic_run.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_long_run DIR SECONDS\n");
    return 2;
  }
  using namespace iceload;
  char* end = nullptr;
  const double seconds = std::strtod(argv[2], &end);
  if (*end != '\0' || !(seconds > 0.0)) {
    std::fprintf(stderr, "make_long_run: SECONDS must be a positive number, not '%s'\n", argv[2]);
    return 2;
  }
  const test::AnalyticTrajectory traj;
  test::SyntheticRun(traj, oden_vessel(), test::long_log_options(seconds)).write_run_dir(argv[1]);
  return 0;
}
