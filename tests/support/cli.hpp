// Running the `iceload` command from tests: exit status and everything it printed.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace iceload::test {

struct CliResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

inline CliResult run_cli(const std::string& args) {
  const std::filesystem::path out = std::filesystem::path(::testing::TempDir()) /
                                    ("iceload_cli_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = std::string(ICELOAD_CLI) + " " + args + " > " + out.string() + " 2>&1";
  const int raw = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  std::filesystem::remove(out);
  return r;
}

// The command run directly (no shell), its output discarded: exit status and its own peak
// resident set size (wait4's rusage of that child alone), in bytes.
struct CliRusage {
  int status = -1;
  long max_rss_bytes = 0;
};
inline CliRusage run_cli_rusage(const std::vector<std::string>& args) {
  std::vector<std::string> argv_s{ICELOAD_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  CliRusage r;
  int raw = 0;
  struct rusage ru {};
  if (pid > 0 && ::wait4(pid, &raw, 0, &ru) == pid) {
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.max_rss_bytes = ru.ru_maxrss * 1024L;  // Linux reports kilobytes
  }
  return r;
}

// A fresh, empty directory under the test temp dir, named after the running test.
inline std::filesystem::path fresh_dir(const std::string& tag) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    (std::string("iceload_") + info->test_suite_name() + "_" +
                                     info->name() + "_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// Replaces the first occurrence of `from` in file `p` (ASSERTs that it is there).
inline void replace_in_file(const std::filesystem::path& p, const std::string& from,
                            const std::string& to) {
  std::string s = read_file(p);
  const size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << p;
  s.replace(at, from.size(), to);
  write_file(p, s);
}

}  // namespace iceload::test
