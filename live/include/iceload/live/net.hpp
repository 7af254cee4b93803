// Sockets for the live streams (POSIX): listeners that turn UDP datagrams and TCP byte streams
// into lines on one bounded queue, and senders that write lines. Each line is stamped with its
// arrival (steady clock) and its source (one per TCP connection or UDP sender).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "iceload/live/wire.hpp"

namespace iceload::live {

using Clock = std::chrono::steady_clock;

// Seconds on the steady clock (arrival stamps, latencies).
double now_seconds();

struct InLine {
  std::string text;
  double arrival = 0.0;  // now_seconds() when read
  int source = 0;        // 1, 2, ...; 0 for queue events
  bool closed = false;   // the source ended (TCP connection closed); text empty
};

// Lines from every listener to the estimator. TCP readers wait when it is full (the sender is
// held back: nothing is lost); UDP readers drop and count.
class LineQueue {
 public:
  explicit LineQueue(size_t capacity) : capacity_(capacity) {}
  void push_wait(InLine line);  // blocks while full (until close())
  bool try_push(InLine line);   // false (and counted) when full
  // Pops up to `max` lines into `out`, waiting until `deadline` when empty; false once closed
  // and drained.
  bool pop(std::vector<InLine>& out, size_t max, Clock::time_point deadline);
  void close();
  long dropped() const { return dropped_.load(); }
  size_t high_water() const;

 private:
  size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<InLine> lines_;
  bool closed_ = false;
  size_t high_water_ = 0;
  std::atomic<long> dropped_{0};
};

// One --listen URL: a thread reading lines into the queue. UDP binds HOST:PORT (a multicast
// group is joined on any interface); TCP listens on HOST:PORT and reads every connection.
class Listener {
 public:
  // InputError when the address cannot be bound. Source numbers come from `next_source`.
  Listener(const Endpoint& endpoint, LineQueue& queue, std::atomic<int>& next_source);
  ~Listener();
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  int port() const { return port_; }  // the bound port (when 0 was asked)
  const Endpoint& endpoint() const { return endpoint_; }
  long lines() const { return lines_.load(); }
  long malformed() const { return oversized_.load(); }  // lines over 4 KiB, cut and dropped

 private:
  void run_udp();
  void run_tcp();
  void read_connection(int fd, int source);
  Endpoint endpoint_;
  LineQueue& queue_;
  std::atomic<int>& next_source_;
  int fd_ = -1, port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<long> lines_{0}, oversized_{0};
  std::thread thread_;
  std::mutex connections_mutex_;
  std::vector<std::thread> connections_;
};

// Writes lines to a URL. UDP: one datagram per send() (lines joined by '\n'). TCP: connects
// (retrying for `connect_timeout`) and writes whole lines; with `blocking` false a line that
// does not fit the socket's buffer is dropped and counted instead of waiting.
class Sender {
 public:
  Sender(const Endpoint& endpoint, bool blocking, double connect_timeout = 10.0);
  ~Sender();
  Sender(const Sender&) = delete;
  Sender& operator=(const Sender&) = delete;
  // `lines`: one or more '\n'-terminated lines. False when dropped (non-blocking) .
  bool send(std::string_view lines);
  long dropped() const { return dropped_; }
  long sent() const { return sent_; }

 private:
  Endpoint endpoint_;
  bool blocking_;
  int fd_ = -1;
  long dropped_ = 0, sent_ = 0;
};

}  // namespace iceload::live
