#include "chained_stream.hpp"

#include <fmt/format.h>

#include "iceload/rundir/error.hpp"

namespace iceload {

template <typename Reader>
ChainedStream<Reader>::ChainedStream(std::vector<std::filesystem::path> files,
                                     std::vector<double> shifts, std::vector<std::string> columns,
                                     CsvOptions csv)
    : files_(std::move(files)),
      shifts_(std::move(shifts)),
      columns_(std::move(columns)),
      csv_(csv) {
  reader_ = std::make_unique<Reader>(open(0));
  shift_ = shifts_[0];
  for (size_t i = 1; i < files_.size(); ++i)
    open(i);
  for (const std::filesystem::path& f : files_)
    bytes_ += std::filesystem::file_size(f);
}

template <typename Reader>
ChainedStream<Reader>::ChainedStream(ChainedStream&&) noexcept = default;
template <typename Reader>
ChainedStream<Reader>::~ChainedStream() = default;

template <typename Reader>
CsvReader ChainedStream<Reader>::open(size_t i) const {
  if (!std::filesystem::exists(files_[i]))
    throw InputError(fmt::format("{}: file not found", files_[i].string()));
  return CsvReader(files_[i], columns_, csv_);
}

template <typename Reader>
bool ChainedStream<Reader>::next_file() {
  while (part_ + 1 < files_.size()) {
    done_bytes_ += std::filesystem::file_size(files_[part_]);
    reader_.reset();
    reader_ = std::make_unique<Reader>(open(++part_));
    shift_ = shifts_[part_];
    if (!reader_->next()) continue;
    const size_t previous = taken_part_;
    const double last = t_;
    take();
    if (previous != kNone && !(t_ > last)) {
      throw InputError(fmt::format(
          "{}:{}: t = {} (on the first run directory's clock) is not after t = {}, the last of "
          "{}: the run directories must be consecutive logs, in order",
          files_[part_].string(), reader_->line(), t_, last, files_[previous].string()));
    }
    return true;
  }
  return false;
}

template class ChainedStream<CsvReader>;
template class ChainedStream<CsvPrefetcher>;

}  // namespace iceload
