// The bridge page's server: cpp-httplib on its own threads, one bounded queue per event stream.
// The caller's thread only formats a frame and appends it under the mutex; the server's threads
// wait on the condition variable, take what is queued and write it to their socket.
#include "iceload/live/bridge.hpp"

#include <fmt/format.h>
#include <httplib.h>
#include <pthread.h>
#include <signal.h>
#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "iceload/rundir/error.hpp"

namespace iceload::live {
namespace {

// One event as written on the wire, shared by the history and every client's queue.
using Frame = std::shared_ptr<const std::string>;

constexpr auto kKeepalivePeriod = std::chrono::seconds(2);  // a comment when idle this long
constexpr int kSpareThreads = 4;      // server threads beyond the event streams: page, status, 503
constexpr time_t kWriteTimeoutS = 2;  // a client that takes nothing this long is closed
constexpr time_t kIdleTimeoutS = 1;   // an idle keep-alive connection is closed after this
constexpr std::string_view kRetry = "retry: 2000\n\n";  // EventSource's reconnect delay (ms)

// `event: <name>` (none for the default "message" event), then one `data:` line per line of the
// JSON (SSE joins them with newlines again), then the blank line that ends the event.
Frame make_frame(std::string_view event, std::string_view json) {
  std::string text;
  text.reserve(json.size() + event.size() + 16);
  if (!event.empty()) text.append("event: ").append(event).append("\n");
  size_t begin = 0;
  while (true) {
    const size_t end = json.find('\n', begin);
    std::string_view line = json.substr(begin, end == std::string_view::npos ? end : end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    text.append("data: ").append(line).append("\n");
    if (end == std::string_view::npos) break;
    begin = end + 1;
  }
  text.append("\n");
  return std::make_shared<const std::string>(std::move(text));
}

// A JSON string literal (DoF names are plain, but nothing is assumed).
std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out.push_back('\\');
      out.push_back(c);
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
    } else {
      out.push_back(c);
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  return std::isfinite(v) ? fmt::format("{}", v) : "null";
}

// What GET /config serves: the alarm thresholds (N, N·m) and the server's limits.
std::string config_json(const BridgeOptions& options) {
  std::string alarms;
  for (const auto& [dof, threshold] : options.alarms) {
    if (!alarms.empty()) alarms += ",";
    alarms += json_string(dof) + ":" + json_number(threshold);
  }
  return fmt::format(R"({{"alarms":{{{}}},"max_clients":{},"history":{},"client_queue":{}}})",
                     alarms, options.max_clients, options.history, options.client_queue);
}

// SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second server on a taken
// port would bind too and share the connections instead of failing.
void reuse_address_only(socket_t sock) {
  int yes = 1;
  setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
}

}  // namespace

struct Bridge::Impl {
  // One event stream: what its page has not been sent yet.
  struct Client {
    std::vector<Frame> backlog;  // the status and history at connection, sent first, unbounded
    std::deque<Frame> queue;     // published since, at most client_queue
  };

  explicit Impl(BridgeOptions opts) : options(std::move(opts)), config(config_json(options)) {}

  // Appends one frame to every client's queue, the oldest dropped when full. Mutex held.
  void enqueue(const Frame& frame) {
    for (const auto& client : clients) {
      if (client->queue.size() >= std::max<size_t>(options.client_queue, 1)) {
        client->queue.pop_front();
        ++dropped;
      }
      client->queue.push_back(frame);
    }
  }

  // GET /events: registers the client with a snapshot of the status and history taken under the
  // same lock as publishing, so that the stream has neither gap nor repetition.
  void open_stream(httplib::Response& res) {
    auto client = std::make_shared<Client>();
    {
      std::lock_guard lock(mutex);
      if (stopping || static_cast<int>(clients.size()) >= options.max_clients) {
        res.status = 503;
        res.set_header("Retry-After", "5");
        res.set_content(fmt::format("at most {} event streams at once\n", options.max_clients),
                        "text/plain");
        return;
      }
      if (status_frame) client->backlog.push_back(status_frame);
      client->backlog.insert(client->backlog.end(), history.begin(), history.end());
      clients.push_back(client);
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, client](size_t offset, httplib::DataSink& sink) {
          return stream(*client, sink, offset == 0);  // the first turn writes at offset 0
        },
        [this, client](bool) { close_stream(client); });
  }

  // One turn of a stream: waits for frames (or the keepalive period, or the end), then writes
  // them as one chunk, without the mutex.
  bool stream(Client& client, httplib::DataSink& sink, bool first) {
    std::vector<Frame> batch;
    {
      std::unique_lock lock(mutex);
      if (!first) {
        wake.wait_for(lock, kKeepalivePeriod, [&] { return stopping || !client.queue.empty(); });
      }
      if (stopping) {
        lock.unlock();
        sink.done();
        return true;
      }
      batch.swap(client.backlog);
      batch.insert(batch.end(), client.queue.begin(), client.queue.end());
      client.queue.clear();
    }
    std::string chunk(first ? kRetry : std::string_view());
    for (const Frame& frame : batch)
      chunk += *frame;
    if (chunk.empty()) chunk = ": keepalive\n\n";
    return sink.write(chunk.data(), chunk.size());
  }

  void close_stream(const std::shared_ptr<Client>& client) {
    std::lock_guard lock(mutex);
    clients.erase(std::remove(clients.begin(), clients.end(), client), clients.end());
  }

  const BridgeOptions options;
  const std::string config;  // GET /config
  httplib::Server server;
  std::thread listener;
  std::atomic<bool> listen_returned = false;
  int port = 0;

  mutable std::mutex mutex;  // guards everything below
  std::condition_variable wake;
  bool stopping = false;
  std::string status_json = "{}";
  Frame status_frame;
  std::deque<Frame> history;
  std::vector<std::shared_ptr<Client>> clients;
  long dropped = 0;
};

Bridge::Bridge(BridgeOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& impl = *impl_;
  httplib::Server& server = impl.server;
  const size_t threads = static_cast<size_t>(std::max(impl.options.max_clients, 1) + kSpareThreads);
  server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server.set_socket_options(reuse_address_only);
  server.set_keep_alive_timeout(kIdleTimeoutS);
  server.set_write_timeout(kWriteTimeoutS, 0);
  server.set_read_timeout(kWriteTimeoutS, 0);

  // The routes.
  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    const std::string_view html = bridge_html();
    res.set_header("Cache-Control", "no-cache");
    res.set_content(html.data(), html.size(), "text/html; charset=utf-8");
  });
  server.Get("/events",
             [&impl](const httplib::Request&, httplib::Response& res) { impl.open_stream(res); });
  server.Get("/status", [&impl](const httplib::Request&, httplib::Response& res) {
    std::string json;
    {
      std::lock_guard lock(impl.mutex);
      json = impl.status_json;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_content(json, "application/json");
  });
  server.Get("/config", [&impl](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    res.set_content(impl.config, "application/json");
  });

  // Bind here, so that a taken port is the caller's error, then serve on the listener thread.
  const std::string& host = impl.options.bind;
  if (impl.options.port == 0) {
    impl.port = server.bind_to_any_port(host);
  } else {
    impl.port = server.bind_to_port(host, impl.options.port) ? impl.options.port : -1;
  }
  if (impl.port <= 0) {
    throw InputError(fmt::format(
        "the bridge page cannot listen on {}:{} (the port is taken or the address is not this "
        "machine's)",
        host, impl.options.port));
  }
  impl.listener = std::thread([&impl] {
    // A page closed mid-write must not raise SIGPIPE (which ends the process): blocked here, on
    // the thread that starts the server's threads, it is blocked on them all, and writes to a
    // closed socket only fail.
    sigset_t pipe;
    sigemptyset(&pipe);
    sigaddset(&pipe, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe, nullptr);
    impl.server.listen_after_bind();
    impl.listen_returned = true;
  });
  // httplib's stop() does nothing before the accept loop runs: wait for it.
  while (!server.is_running() && !impl.listen_returned)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

Bridge::~Bridge() {
  // Close the listening socket first (no new connection, streams see the shutdown), then wake
  // every stream to end it, then wait for the server's threads.
  impl_->server.stop();
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  impl_->listener.join();
}

int Bridge::port() const {
  return impl_->port;
}

void Bridge::publish(std::string json) {
  const Frame frame = make_frame({}, json);
  {
    std::lock_guard lock(impl_->mutex);
    impl_->history.push_back(frame);
    while (impl_->history.size() > impl_->options.history)
      impl_->history.pop_front();
    impl_->enqueue(frame);
  }
  impl_->wake.notify_all();
}

void Bridge::set_status(std::string json) {
  const Frame frame = make_frame("status", json);
  {
    std::lock_guard lock(impl_->mutex);
    impl_->status_json = std::move(json);
    impl_->status_frame = frame;
    impl_->enqueue(frame);
  }
  impl_->wake.notify_all();
}

long Bridge::dropped() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->dropped;
}

int Bridge::clients() const {
  std::lock_guard lock(impl_->mutex);
  return static_cast<int>(impl_->clients.size());
}

}  // namespace iceload::live
