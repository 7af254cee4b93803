#include "iceload/estimator/spool.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "iceload/rundir/error.hpp"

namespace iceload {

SpoolFile::SpoolFile() {
  std::error_code ec;
  dir_ = std::filesystem::temp_directory_path(ec);
  if (ec) {
    const char* tmpdir = std::getenv("TMPDIR");
    throw InputError(fmt::format(
        "{}: not a directory; the smoother's history needs a temporary directory (set TMPDIR)",
        tmpdir ? tmpdir : "/tmp"));
  }
  // An unnamed file where the kernel supports it, else a named one unlinked at once.
  fd_ = ::open(dir_.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd_ < 0) {
    std::string name = (dir_ / "iceload-spool-XXXXXX").string();
    fd_ = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd_ >= 0) ::unlink(name.c_str());
  }
  if (fd_ < 0)
    throw InputError(fmt::format("{}: cannot create the smoother's temporary file: {}",
                                 dir_.string(), std::strerror(errno)));
}

SpoolFile::~SpoolFile() {
  if (fd_ >= 0) ::close(fd_);
}

SpoolFile::SpoolFile(SpoolFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), dir_(std::move(other.dir_)) {}

SpoolFile& SpoolFile::operator=(SpoolFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    dir_ = std::move(other.dir_);
  }
  return *this;
}

void SpoolFile::write(const void* data, size_t bytes, std::uint64_t offset) {
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::pwrite(fd_, p, bytes, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw InputError(fmt::format(
          "{}: writing the smoother's temporary file failed (disk full? set TMPDIR): {}",
          dir_.string(), std::strerror(errno)));
    p += n, bytes -= static_cast<size_t>(n), offset += static_cast<std::uint64_t>(n);
  }
}

void SpoolFile::read(void* data, size_t bytes, std::uint64_t offset) const {
  char* p = static_cast<char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::pread(fd_, p, bytes, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw std::runtime_error(fmt::format("{}: reading the smoother's temporary file failed: {}",
                                           dir_.string(),
                                           n == 0 ? "short file" : std::strerror(errno)));
    p += n, bytes -= static_cast<size_t>(n), offset += static_cast<std::uint64_t>(n);
  }
}

}  // namespace iceload
