#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "iceload/rundir/csv.hpp"

namespace iceload {

// Rows of one reader: their values (row-major), times and lines, and the bytes read at the
// block's end; `error` what the reader threw after the last row, `end` whether it ended.
struct CsvPrefetcher::Block {
  size_t width = 0, rows = 0;
  std::vector<double> values, times;
  std::vector<int> lines;
  double bytes = 0.0;
  std::exception_ptr error;
  bool end = false;
};

struct CsvPrefetcher::Shared {
  static constexpr size_t kRowsPerBlock = 2048, kBlocksHeld = 4;

  explicit Shared(CsvReader r) : reader(std::move(r)), thread([this] { run(); }) {}
  ~Shared() {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    changed.notify_all();
    thread.join();
  }
  // The reader's rows, block by block, until the end, an error or stop.
  void run() {
    while (true) {
      Block b = spare_block();
      try {
        while (b.rows < kRowsPerBlock) {
          if (!reader.next()) {
            b.end = true;
            break;
          }
          const auto v = reader.values();
          b.width = v.size();
          b.values.insert(b.values.end(), v.begin(), v.end());
          b.times.push_back(reader.time());
          b.lines.push_back(reader.line());
          ++b.rows;
        }
        b.bytes = reader.bytes_read();
      } catch (...) {
        b.error = std::current_exception();
        b.end = true;
      }
      const bool last = b.end;
      std::unique_lock lock(mutex);
      changed.wait(lock, [&] { return stop || blocks.size() < kBlocksHeld; });
      if (stop) return;
      blocks.push_back(std::move(b));
      changed.notify_all();
      if (last) return;
    }
  }
  // A block the caller is done with, emptied, its capacity kept for the next one.
  void give_back(Block b) {
    b.rows = 0;
    b.values.clear();
    b.times.clear();
    b.lines.clear();
    b.error = nullptr;
    b.end = false;
    std::lock_guard lock(mutex);
    spare.push_back(std::move(b));
  }
  Block spare_block() {
    std::lock_guard lock(mutex);
    if (spare.empty()) return Block{};
    Block b = std::move(spare.back());
    spare.pop_back();
    return b;
  }
  Block take() {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return !blocks.empty(); });
    Block b = std::move(blocks.front());
    blocks.pop_front();
    changed.notify_all();
    return b;
  }

  CsvReader reader;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Block> blocks;
  std::vector<Block> spare;  // blocks read by the caller, for run() to refill
  bool stop = false;
  std::thread thread;  // last: started once the rest is built
};

CsvPrefetcher::CsvPrefetcher(CsvReader reader)
    : path_(reader.path()),
      shared_(std::make_unique<Shared>(std::move(reader))),
      block_(std::make_unique<Block>()) {}

CsvPrefetcher::~CsvPrefetcher() = default;

bool CsvPrefetcher::next() {
  if (started_) ++row_;
  started_ = true;
  while (row_ >= block_->rows) {
    if (block_->error) std::rethrow_exception(block_->error);
    if (block_->end) return false;  // and stays so
    Block next = shared_->take();
    std::swap(*block_, next);
    shared_->give_back(std::move(next));
    row_ = 0;
  }
  return true;
}

std::span<const double> CsvPrefetcher::values() const {
  return {block_->values.data() + row_ * block_->width, block_->width};
}
double CsvPrefetcher::time() const {
  return block_->times[row_];
}
int CsvPrefetcher::line() const {
  return block_->lines[row_];
}
double CsvPrefetcher::bytes_read() const {
  return block_->bytes;
}

}  // namespace iceload
