// What the fuzz targets share: the input as a file's text, the documented refusal of user input
// (InputError) as a fine outcome and anything else as a finding, and a fresh directory for the
// readers that take paths. docs/fuzzing.md.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "iceload/rundir/error.hpp"

namespace iceload::fuzz {

inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A finding that is neither a crash nor a sanitizer's report: said, then abort() for libFuzzer.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

// Runs `parse`; InputError is the parser's answer to bad input (printed with ICELOAD_FUZZ_VERBOSE
// set, to see what a seed reaches), any other exception a finding.
template <typename F>
void refusal_is_fine(F&& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    if (std::getenv("ICELOAD_FUZZ_VERBOSE")) std::fprintf(stderr, "refused: %s\n", e.what());
  } catch (const std::exception& e) {
    finding(std::string("not an InputError: ") + typeid(e).name() + ": " + e.what());
  }
}

// A directory of its own for one input, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "iceload_fuzz_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) finding("mkdtemp failed");
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

  void write(const std::filesystem::path& name, std::string_view text) const {
    const std::filesystem::path p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary)
        .write(text.data(), static_cast<std::streamsize>(text.size()));
  }

 private:
  std::filesystem::path path_;
};

// The parts of an input of several files: separated by lines that are exactly "%%".
inline std::vector<std::string_view> split_parts(std::string_view text) {
  std::vector<std::string_view> parts;
  size_t start = 0, line = 0;
  while (line <= text.size()) {
    const size_t end = std::min(text.find('\n', line), text.size());
    if (text.substr(line, end - line) == "%%") {
      parts.push_back(text.substr(start, line - start));
      start = std::min(end + 1, text.size());
    }
    line = end + 1;
  }
  parts.push_back(text.substr(start));
  return parts;
}

}  // namespace iceload::fuzz
