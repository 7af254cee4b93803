#include "iceload/live/net.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>

#include "iceload/rundir/error.hpp"

namespace iceload::live {

namespace {
constexpr size_t kMaxLine = 4096;
constexpr int kPollMs = 100;  // how often a blocked reader looks at its stop flag

sockaddr_in resolve(const Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(e.port));
  const std::string host = e.host == "*" ? "0.0.0.0" : e.host;
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) == 1) return a;
  addrinfo hints{}, *res = nullptr;
  hints.ai_family = AF_INET;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || !res)
    throw InputError(fmt::format("{}: cannot resolve host '{}'", e.url, e.host));
  a.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
  freeaddrinfo(res);
  return a;
}

// Splits a byte stream into lines; a line longer than kMaxLine is cut and counted.
class LineSplitter {
 public:
  template <typename Emit>
  void feed(const char* data, size_t n, Emit&& emit, std::atomic<long>& oversized) {
    for (size_t i = 0; i < n; ++i) {
      const char c = data[i];
      if (c == '\n') {
        if (!skipping_ && !buf_.empty()) emit(std::move(buf_));
        buf_.clear();
        skipping_ = false;
      } else if (!skipping_) {
        if (buf_.size() >= kMaxLine) {
          ++oversized;
          skipping_ = true;
          buf_.clear();
        } else {
          buf_.push_back(c);
        }
      }
    }
  }
  template <typename Emit>
  void finish(Emit&& emit) {
    if (!skipping_ && !buf_.empty()) emit(std::move(buf_));
    buf_.clear();
  }

 private:
  std::string buf_;
  bool skipping_ = false;
};
}  // namespace

double now_seconds() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

void LineQueue::push_wait(InLine line) {
  std::unique_lock lock(mutex_);
  not_full_.wait(lock, [&] { return closed_ || lines_.size() < capacity_; });
  if (closed_) return;
  lines_.push_back(std::move(line));
  high_water_ = std::max(high_water_, lines_.size());
  not_empty_.notify_one();
}

bool LineQueue::try_push(InLine line) {
  std::lock_guard lock(mutex_);
  if (closed_ || lines_.size() >= capacity_) {
    ++dropped_;
    return false;
  }
  lines_.push_back(std::move(line));
  high_water_ = std::max(high_water_, lines_.size());
  not_empty_.notify_one();
  return true;
}

bool LineQueue::pop(std::vector<InLine>& out, size_t max, Clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  not_empty_.wait_until(lock, deadline, [&] { return closed_ || !lines_.empty(); });
  while (!lines_.empty() && out.size() < max) {
    out.push_back(std::move(lines_.front()));
    lines_.pop_front();
  }
  not_full_.notify_all();
  return !(closed_ && lines_.empty() && out.empty());
}

void LineQueue::close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  not_empty_.notify_all();
  not_full_.notify_all();
}

size_t LineQueue::high_water() const {
  std::lock_guard lock(mutex_);
  return high_water_;
}

Listener::Listener(const Endpoint& endpoint, LineQueue& queue, std::atomic<int>& next_source)
    : endpoint_(endpoint), queue_(queue), next_source_(next_source) {
  const bool udp = endpoint.kind == Endpoint::Kind::udp;
  fd_ = ::socket(AF_INET, udp ? SOCK_DGRAM : SOCK_STREAM, 0);
  if (fd_ < 0) throw InputError(fmt::format("{}: socket: {}", endpoint.url, std::strerror(errno)));
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr = resolve(endpoint);
  if (endpoint.multicast) {
    const sockaddr_in group = addr;
    addr.sin_addr.s_addr = htonl(INADDR_ANY);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      const int err = errno;
      ::close(fd_);
      throw InputError(fmt::format("{}: cannot bind port {}: {}", endpoint.url, endpoint.port,
                                   std::strerror(err)));
    }
    ip_mreq mreq{};
    mreq.imr_multiaddr = group.sin_addr;
    mreq.imr_interface.s_addr = htonl(INADDR_ANY);
    if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
      const int err = errno;
      ::close(fd_);
      throw InputError(
          fmt::format("{}: cannot join the multicast group: {}", endpoint.url, std::strerror(err)));
    }
  } else if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd_);
    throw InputError(fmt::format("{}: cannot bind {}:{}: {}", endpoint.url, endpoint.host,
                                 endpoint.port, std::strerror(err)));
  }
  if (udp) {
    const int buffer = 8 << 20;  // bursts of a ×10 replay
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
  } else if (::listen(fd_, 8) != 0) {
    const int err = errno;
    ::close(fd_);
    throw InputError(fmt::format("{}: listen: {}", endpoint.url, std::strerror(err)));
  }
  socklen_t len = sizeof addr;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  thread_ = std::thread([this, udp] { udp ? run_udp() : run_tcp(); });
}

Listener::~Listener() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard lock(connections_mutex_);
    for (std::thread& t : connections_)
      if (t.joinable()) t.join();
  }
  if (fd_ >= 0) ::close(fd_);
}

void Listener::run_udp() {
  // one source per sender address
  std::map<std::uint64_t, int> sources;
  std::vector<char> buf(65536);
  std::map<int, LineSplitter> splitters;
  pollfd p{fd_, POLLIN, 0};
  while (!stop_) {
    if (::poll(&p, 1, kPollMs) <= 0) continue;
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n <= 0) continue;
    const double arrival = now_seconds();
    const std::uint64_t key = (std::uint64_t(from.sin_addr.s_addr) << 16) | from.sin_port;
    auto [it, fresh] = sources.try_emplace(key, 0);
    if (fresh) it->second = next_source_++;
    const int source = it->second;
    LineSplitter& split = splitters[source];
    auto emit = [&](std::string text) {
      ++lines_;
      queue_.try_push({std::move(text), arrival, source, false});
    };
    split.feed(buf.data(), static_cast<size_t>(n), emit, oversized_);
    split.finish(emit);  // a datagram holds whole lines
  }
}

void Listener::run_tcp() {
  pollfd p{fd_, POLLIN, 0};
  while (!stop_) {
    if (::poll(&p, 1, kPollMs) <= 0) continue;
    const int conn = ::accept(fd_, nullptr, nullptr);
    if (conn < 0) continue;
    const int source = next_source_++;
    std::lock_guard lock(connections_mutex_);
    connections_.emplace_back([this, conn, source] { read_connection(conn, source); });
  }
}

void Listener::read_connection(int fd, int source) {
  LineSplitter split;
  std::vector<char> buf(65536);
  pollfd p{fd, POLLIN, 0};
  auto emit = [&](std::string text) {
    ++lines_;
    queue_.push_wait({std::move(text), now_seconds(), source, false});
  };
  while (!stop_) {
    if (::poll(&p, 1, kPollMs) <= 0) continue;
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), 0);
    if (n <= 0) break;
    split.feed(buf.data(), static_cast<size_t>(n), emit, oversized_);
  }
  split.finish(emit);
  ::close(fd);
  queue_.push_wait({"", now_seconds(), source, true});
}

Sender::Sender(const Endpoint& endpoint, bool blocking, double connect_timeout)
    : endpoint_(endpoint), blocking_(blocking) {
  const bool udp = endpoint.kind == Endpoint::Kind::udp;
  const sockaddr_in addr = resolve(endpoint);
  const auto give_up = Clock::now() + std::chrono::duration<double>(connect_timeout);
  while (true) {
    fd_ = ::socket(AF_INET, udp ? SOCK_DGRAM : SOCK_STREAM, 0);
    if (fd_ < 0)
      throw InputError(fmt::format("{}: socket: {}", endpoint.url, std::strerror(errno)));
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) break;
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (udp || Clock::now() > give_up)
      throw InputError(fmt::format("{}: cannot connect: {}", endpoint.url, std::strerror(err)));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!udp) {
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  if (!blocking_) ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
}

Sender::~Sender() {
  if (fd_ >= 0) ::close(fd_);
}

bool Sender::send(std::string_view lines) {
  if (endpoint_.kind == Endpoint::Kind::udp) {
    // a refused datagram (no receiver yet: ECONNREFUSED) or a full buffer is a loss, counted
    if (::send(fd_, lines.data(), lines.size(), blocking_ ? 0 : MSG_DONTWAIT) !=
        static_cast<ssize_t>(lines.size())) {
      ++dropped_;
      return false;
    }
    ++sent_;
    return true;
  }
  size_t done = 0;
  while (done < lines.size()) {
    const ssize_t n = ::send(fd_, lines.data() + done, lines.size() - done, MSG_NOSIGNAL);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) && !blocking_ && done == 0) {
      ++dropped_;
      return false;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, kPollMs);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw InputError(fmt::format("{}: the receiver closed the connection ({})", endpoint_.url,
                                   std::strerror(errno)));
    done += static_cast<size_t>(n);
  }
  ++sent_;
  return true;
}

}  // namespace iceload::live
