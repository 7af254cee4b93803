// Logs of days in flat memory (issue "logs of days", docs/performance.md): the scaled version of
// the 24 h benchmark (tools/bench_long_log.sh). A continuous 2 h synthetic log (make_long_run's
// steady turn, no concatenation) is estimated by the command, causal and smoothed, and its peak
// resident memory held to the bound scaled to 2 h: 1 GiB × 2/24 = 85 MiB for what the
// log adds, on top of what the command holds before it reads any log (its shared libraries,
// ≈ 65 MiB, measured here by `iceload --version`). The whole-log smoother this replaces kept
// ≈ 150 kB per second of log in memory: 976 MiB at 2 h, which this bound refuses.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/cli.hpp"
#include "support/synthetic_run.hpp"

namespace iceload {
namespace {

// Under AddressSanitizer the peak measures its shadow memory and quarantine (256 MiB of freed
// blocks held back), not the program's: the bound is checked in the plain builds only.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

TEST(LongLog, TwoHoursSmoothedInFlatMemory) {
  if (kSanitized) GTEST_SKIP() << "peak memory under AddressSanitizer is its own";
  const std::filesystem::path dir = test::fresh_dir("run");
  const test::AnalyticTrajectory traj;
  test::SyntheticRun(traj, oden_vessel(), test::long_log_options(7200.0)).write_run_dir(dir);

  const test::CliRusage startup = test::run_cli_rusage({"--version"});
  ASSERT_EQ(startup.status, 0);
  const long bound = startup.max_rss_bytes + (1L << 30) * 2 / 24;
  const std::string out = (dir / "estimate.csv").string();
  for (const std::vector<std::string>& mode :
       {std::vector<std::string>{"--pipeline", "aided"},
        std::vector<std::string>{"--pipeline", "aided", "--smooth"}}) {
    std::vector<std::string> args{"estimate", dir.string(), "-o", out, "-q"};
    args.insert(args.end(), mode.begin(), mode.end());
    const test::CliRusage r = test::run_cli_rusage(args);
    ASSERT_EQ(r.status, 0) << mode.back();
    EXPECT_LE(r.max_rss_bytes, bound)
        << mode.back() << ": peak " << r.max_rss_bytes / 1048576 << " MiB, startup "
        << startup.max_rss_bytes / 1048576 << " MiB";
    std::printf("%s: peak resident %ld MiB (startup %ld MiB, bound %ld MiB)\n", mode.back().c_str(),
                r.max_rss_bytes / 1048576, startup.max_rss_bytes / 1048576, bound / 1048576);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace iceload
