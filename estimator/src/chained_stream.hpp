// One stream of a log read across run directories, a file each, as one file (RunLog's): each
// file's times shifted onto the first directory's clock (t the first column), and a file's first
// time after the last before it. Only the file being read is open. Private to the estimator.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "iceload/rundir/csv.hpp"

namespace iceload {

// Reader: CsvReader, or CsvPrefetcher (each file parsed on a thread of its own).
template <typename Reader>
class ChainedStream {
 public:
  // Every file checked up front (InputError on a missing file or column), the first opened.
  ChainedStream(std::vector<std::filesystem::path> files, std::vector<double> shifts,
                std::vector<std::string> columns, CsvOptions csv);
  ChainedStream(ChainedStream&&) noexcept;
  ~ChainedStream();

  bool next() {
    if (reader_->next()) [[likely]] {
      take();
      return true;
    }
    return next_file();
  }
  double time() const { return t_; }
  std::span<const double> values() const { return values_; }
  int line() const { return reader_->line(); }
  const std::filesystem::path& path() const { return files_[part_]; }
  // Bytes of the files consumed so far, and of all of them (at least 1).
  double bytes_read() const { return static_cast<double>(done_bytes_) + reader_->bytes_read(); }
  double bytes() const { return static_cast<double>(bytes_ > 0 ? bytes_ : 1); }

 private:
  static constexpr size_t kNone = static_cast<size_t>(-1);

  CsvReader open(size_t i) const;
  void take() {
    if (shift_ == 0.0) {
      t_ = reader_->time();
      values_ = reader_->values();
    } else {
      const std::span<const double> v = reader_->values();
      shifted_.assign(v.begin(), v.end());
      shifted_[0] += shift_;
      t_ = shifted_[0];
      values_ = shifted_;
    }
    taken_part_ = part_;
  }
  // The first row of the next file that has one, after the last row taken.
  bool next_file();

  std::vector<std::filesystem::path> files_;
  std::vector<double> shifts_;  // s, added to each file's times
  std::vector<std::string> columns_;
  CsvOptions csv_;
  std::unique_ptr<Reader> reader_;
  size_t part_ = 0, taken_part_ = kNone;  // the file being read, and that of the last row taken
  double shift_ = 0.0;                    // that file's
  double t_ = 0.0;
  std::span<const double> values_;
  std::vector<double> shifted_;
  std::uintmax_t bytes_ = 0, done_bytes_ = 0;
};

extern template class ChainedStream<CsvReader>;
extern template class ChainedStream<CsvPrefetcher>;

}  // namespace iceload
