// The smoothers' history on disk (issue "logs of days"): a Rauch–Tung–Striebel pass needs every
// epoch of the causal pass, ≈ 150 kB per second of log for the aided pipeline — 12 GiB for one
// day. A Spool keeps fixed-size records in an anonymous temporary file and only two blocks of
// them in memory (the one being written, the one last read), so the smoothed result is exactly
// the whole-log smoother's with memory flat in log length.
//
// The file is created in std::filesystem::temp_directory_path() ($TMPDIR, else /tmp) at the first
// full block and unlinked at once (O_TMPFILE): nothing is left behind, whatever happens; a short
// history never touches the disk.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

namespace iceload {

// Bytes at offsets of an unlinked temporary file. No usable temporary directory or no space is
// an InputError naming the directory (the user's to fix: TMPDIR); a failed read, runtime_error.
class SpoolFile {
 public:
  SpoolFile();
  ~SpoolFile();
  SpoolFile(SpoolFile&& other) noexcept;
  SpoolFile& operator=(SpoolFile&& other) noexcept;
  SpoolFile(const SpoolFile&) = delete;
  SpoolFile& operator=(const SpoolFile&) = delete;

  void write(const void* data, size_t bytes, std::uint64_t offset);
  void read(void* data, size_t bytes, std::uint64_t offset) const;

 private:
  int fd_ = -1;
  std::filesystem::path dir_;
};

// A sequence of records, appended in order and read back by index in any order (forward and
// backward are both one disk read per block). `back()` is the last record, still in memory and
// writable (a filter corrects its newest node). A reference from operator[] stays valid until
// the next access to the same spool.
//
// T is plain data whose bytes are its value (fixed-size Eigen matrices included: their storage is
// their coefficients; their copy constructors are merely not declared trivial).
template <class T>
class Spool {
  static_assert(std::is_trivially_destructible_v<T> && std::is_standard_layout_v<T>,
                "a spooled record must be plain data");

 public:
  static constexpr size_t kBlockBytes = size_t{1} << 20;
  explicit Spool(size_t block_records = std::max<size_t>(1, kBlockBytes / sizeof(T)))
      : block_(block_records) {}

  void push_back(const T& record) {
    if (tail_.size() == block_) flush();
    if (tail_.capacity() < block_) tail_.reserve(block_);
    tail_.push_back(record);
    ++size_;
  }
  T& back() { return tail_.back(); }
  const T& back() const { return tail_.back(); }
  const T& operator[](size_t i) const {
    if (i >= flushed_) return tail_[i - flushed_];
    const size_t block = i / block_;
    if (block != cached_block_) {
      cache_.resize(block_);
      file_->read(cache_.data(), block_ * sizeof(T), std::uint64_t{block} * block_ * sizeof(T));
      cached_block_ = block;
    }
    return cache_[i - block * block_];
  }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // Empties the spool (the file is overwritten from its start).
  void clear() {
    tail_.clear();
    size_ = flushed_ = 0;
    cached_block_ = kNone;
  }

 private:
  static constexpr size_t kNone = std::numeric_limits<size_t>::max();
  // Writes the full tail block after the flushed ones.
  void flush() {
    if (!file_) file_.emplace();
    file_->write(tail_.data(), tail_.size() * sizeof(T), std::uint64_t{flushed_} * sizeof(T));
    flushed_ += tail_.size();
    tail_.clear();
  }

  size_t block_;
  size_t size_ = 0, flushed_ = 0;  // records in all; of them, on disk (whole blocks)
  std::vector<T> tail_;            // records after the flushed ones
  mutable std::vector<T> cache_;   // the block last read
  mutable size_t cached_block_ = kNone;
  std::optional<SpoolFile> file_;
};

// Records produced last first (by a backward pass), indexed in time order.
template <class T>
class ReversedSpool {
 public:
  void push_front(const T& record) { s_.push_back(record); }
  const T& operator[](size_t k) const { return s_[s_.size() - 1 - k]; }
  size_t size() const { return s_.size(); }
  bool empty() const { return s_.empty(); }

 private:
  Spool<T> s_;
};

}  // namespace iceload
