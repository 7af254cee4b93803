// The bridge page's server: the event stream and its framing, the other routes, the history a
// new page receives, a slow page that cannot hold publishing up, a taken port, a prompt stop, and
// headless Chromium showing the page while events flow.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "iceload/live/bridge.hpp"
#include "iceload/rundir/error.hpp"
#include "support/devtools_chromium.hpp"

namespace iceload::live {
namespace {

namespace fs = std::filesystem;
using test::base64_decoded;
using test::DevtoolsChromium;
using test::element_text;
using test::find_chromium;
using test::percent_decoded;
using test::reply_field;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

BridgeOptions local_options() {
  BridgeOptions options;
  options.bind = "127.0.0.1";
  options.port = 0;
  return options;
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Polls `done` every 5 ms for up to `timeout`.
bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout = 5000ms) {
  const auto end = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

// A TCP connection to 127.0.0.1:port (-1 if it fails), optionally with a small receive buffer.
int connect_local(int port, int receive_buffer = 0) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (receive_buffer > 0)
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof(receive_buffer));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

// GET `path`; `compressible` asks for gzip or brotli, as browsers do.
bool send_get(int fd, const std::string& path, bool compressible = false) {
  const std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" +
                              (compressible ? "Accept-Encoding: gzip, br\r\n" : "") + "\r\n";
  return send(fd, request.data(), request.size(), MSG_NOSIGNAL) ==
         static_cast<ssize_t>(request.size());
}

// One HTTP/1.1 response parsed as its bytes arrive: status, headers (names in lower case), and
// the body, chunked or of a Content-Length. A raw socket rather than httplib's client: the layout
// of httplib's classes depends on the compile definitions of Debian's build, which only the
// library is compiled with.
class HttpResponse {
 public:
  void feed(std::string_view bytes) {
    raw_.append(bytes);
    if (status_ == 0) {
      const size_t end = raw_.find("\r\n\r\n");
      if (end == std::string::npos) return;
      std::istringstream head(raw_.substr(0, end));
      std::string line;
      std::getline(head, line);
      status_ = line.size() > 12 ? std::atoi(line.c_str() + 9) : -1;
      while (std::getline(head, line)) {
        const size_t colon = line.find(':');
        if (colon == std::string::npos) continue;
        std::string name = line.substr(0, colon), value = line.substr(colon + 1);
        for (char& c : name)
          c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        value.erase(0, value.find_first_not_of(' '));
        if (!value.empty() && value.back() == '\r') value.pop_back();
        headers_[name] = value;
      }
      raw_.erase(0, end + 4);
      chunked_ = header("transfer-encoding") == "chunked";
    }
    if (!chunked_) {
      body_ += raw_;
      raw_.clear();
      complete_ =
          !header("content-length").empty() && body_.size() >= std::stoul(header("content-length"));
      return;
    }
    while (!complete_) {  // size in hex, CRLF, the data, CRLF; size 0 ends the body
      const size_t line = raw_.find("\r\n");
      if (line == std::string::npos) return;
      const size_t size = std::stoul(raw_.substr(0, line), nullptr, 16);
      if (raw_.size() < line + 2 + size + 2) return;
      body_.append(raw_, line + 2, size);
      raw_.erase(0, line + 2 + size + 2);
      complete_ = size == 0;
    }
  }
  int status() const { return status_; }
  std::string header(const std::string& name) const {
    const auto it = headers_.find(name);
    return it == headers_.end() ? std::string() : it->second;
  }
  const std::string& body() const { return body_; }
  bool complete() const { return complete_; }

 private:
  std::string raw_, body_;
  std::map<std::string, std::string> headers_;
  int status_ = 0;
  bool chunked_ = false, complete_ = false;
};

// GET `path`, the whole response (waiting at most 5 s).
HttpResponse http_get(int port, const std::string& path) {
  HttpResponse response;
  const int fd = connect_local(port);
  if (fd < 0 || !send_get(fd, path)) return response;
  const auto end = Clock::now() + 5s;
  while (!response.complete() && Clock::now() < end) {
    pollfd ready{fd, POLLIN, 0};
    if (poll(&ready, 1, 100) <= 0) continue;
    char buffer[65536];
    const ssize_t n = read(fd, buffer, sizeof(buffer));
    if (n <= 0) break;
    response.feed({buffer, static_cast<size_t>(n)});
  }
  close(fd);
  return response;
}

// GET /events on its own thread: the decoded body as it arrives, until the stream ends or the
// reader is destroyed.
class EventReader {
 public:
  explicit EventReader(int port) : fd_(connect_local(port)) {
    if (fd_ < 0 || !send_get(fd_, "/events", true)) return;
    thread_ = std::thread([this] {
      char buffer[65536];
      ssize_t n;
      while ((n = read(fd_, buffer, sizeof(buffer))) > 0) {
        std::lock_guard lock(mutex_);
        response_.feed({buffer, static_cast<size_t>(n)});
        changed_.notify_all();
        if (response_.complete()) break;
      }
      std::lock_guard lock(mutex_);
      finished_ = true;
      changed_.notify_all();
    });
  }
  ~EventReader() {
    shutdown(fd_, SHUT_RDWR);  // ends the read
    if (thread_.joinable()) thread_.join();
    close(fd_);
  }
  EventReader(const EventReader&) = delete;
  EventReader& operator=(const EventReader&) = delete;

  // Waits until the text received so far contains `marker`.
  bool wait_for(const std::string& marker, std::chrono::milliseconds timeout = 5000ms) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout,
                             [&] { return response_.body().find(marker) != std::string::npos; });
  }
  // Waits until the server has ended the stream (its last chunk, or the connection closed).
  bool wait_finished(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return finished_; });
  }
  std::string text() const {
    std::lock_guard lock(mutex_);
    return response_.body();
  }
  std::string header(const std::string& name) const {
    std::lock_guard lock(mutex_);
    return response_.header(name);
  }

 private:
  int fd_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  HttpResponse response_;
  bool finished_ = false;
  std::thread thread_;
};

// The text without the keepalive comments (one may fall in anywhere if the machine is slow).
std::string without_keepalives(std::string text) {
  const std::string comment = ": keepalive\n\n";
  for (size_t at; (at = text.find(comment)) != std::string::npos;)
    text.erase(at, comment.size());
  return text;
}

std::string numbered_event(int i) {
  return "{\"type\":\"estimate\",\"i\":" + std::to_string(i) + "}";
}

TEST(Bridge, StreamsEventsInOrderWithSseFraming) {
  BridgeOptions options = local_options();
  options.alarms = {{"X", 2e6}, {"N", 1.5e6}};
  Bridge bridge(options);
  ASSERT_GT(bridge.port(), 0);
  bridge.set_status(R"({"type":"status","vessel":"Oden"})");
  for (int i = 0; i < 3; ++i)  // before the page connects: its history
    bridge.publish(numbered_event(i));

  EventReader reader(bridge.port());
  ASSERT_TRUE(eventually([&] { return bridge.clients() == 1; }));
  ASSERT_TRUE(reader.wait_for(numbered_event(2)));
  for (int i = 3; i < 8; ++i)
    bridge.publish(numbered_event(i));
  bridge.publish("{\"type\":\"estimate\",\n\"i\":8}");  // two lines: two data fields
  bridge.set_status(R"({"type":"status","vessel":"Oden","uptime_s":1})");
  ASSERT_TRUE(reader.wait_for("\"uptime_s\":1}\n\n")) << reader.text();

  // retry, the status then the history first, then each event as it came, in order
  std::string expected =
      "retry: 2000\n\nevent: status\ndata: {\"type\":\"status\",\"vessel\":\"Oden\"}\n\n";
  for (int i = 0; i < 8; ++i)
    expected += "data: " + numbered_event(i) + "\n\n";
  expected += "data: {\"type\":\"estimate\",\ndata: \"i\":8}\n\n";
  expected += "event: status\ndata: {\"type\":\"status\",\"vessel\":\"Oden\",\"uptime_s\":1}\n\n";
  EXPECT_EQ(without_keepalives(reader.text()), expected);
  EXPECT_EQ(reader.header("content-type"), "text/event-stream");
  EXPECT_EQ(reader.header("content-encoding"), "");  // never compressed: it would be held back
  EXPECT_EQ(bridge.dropped(), 0);

  // the other routes, with their content types
  const HttpResponse status = http_get(bridge.port(), "/status");
  EXPECT_EQ(status.status(), 200);
  EXPECT_EQ(status.header("content-type"), "application/json");
  EXPECT_EQ(status.body(), R"({"type":"status","vessel":"Oden","uptime_s":1})");
  const HttpResponse page = http_get(bridge.port(), "/");
  EXPECT_EQ(page.status(), 200);
  EXPECT_EQ(page.header("content-type").rfind("text/html", 0), 0u) << page.header("content-type");
  EXPECT_EQ(page.body(), bridge_html());
  EXPECT_NE(page.body().find("new EventSource("), std::string::npos);
  const HttpResponse config = http_get(bridge.port(), "/config");
  EXPECT_EQ(config.status(), 200);
  EXPECT_EQ(config.header("content-type"), "application/json");
  EXPECT_NE(config.body().find(R"("alarms":{"N":1500000,"X":2000000})"), std::string::npos)
      << config.body();
  EXPECT_EQ(http_get(bridge.port(), "/nothing").status(), 404);
}

TEST(Bridge, KeepsTheStreamAliveWhenIdle) {
  Bridge bridge(local_options());
  EventReader reader(bridge.port());
  // one comment within the ~2 s period (and some slack), and no event
  ASSERT_TRUE(reader.wait_for(": keepalive\n\n", 4000ms)) << reader.text();
  EXPECT_EQ(reader.text().find("data:"), std::string::npos);
}

TEST(Bridge, NewPageReceivesTheLastHistoryEvents) {
  BridgeOptions options = local_options();
  options.history = 600;
  Bridge bridge(options);
  for (int i = 0; i < 1000; ++i)
    bridge.publish(numbered_event(i));
  EventReader reader(bridge.port());
  ASSERT_TRUE(reader.wait_for(numbered_event(999) + "\n\n"));
  // no status yet: the 600 last estimates, oldest first, then nothing older
  const std::string text = without_keepalives(reader.text());
  std::string expected = "retry: 2000\n\n";
  for (int i = 400; i < 1000; ++i)
    expected += "data: " + numbered_event(i) + "\n\n";
  EXPECT_EQ(text, expected);
  // and /status before any status: an empty object
  EXPECT_EQ(http_get(bridge.port(), "/status").body(), "{}");
}

// A raw socket that asks for /events and never reads: its small receive buffer fills at once.
class SlowPage {
 public:
  explicit SlowPage(int port)
      : fd_(connect_local(port, 4096)), connected_(fd_ >= 0 && send_get(fd_, "/events")) {}
  ~SlowPage() { close(fd_); }
  SlowPage(const SlowPage&) = delete;
  SlowPage& operator=(const SlowPage&) = delete;
  bool connected() const { return connected_; }

 private:
  int fd_;
  bool connected_;
};

// An estimate event of the usual size (about 450 bytes).
std::string estimate_event(double t) {
  char text[1024];
  std::snprintf(text, sizeof(text),
                R"({"type":"estimate","t":%.2f,"utc":%.2f,"utc_iso":"2015-12-13T09:46:52.340Z",)"
                R"("dofs":["X","Y","K","N"],"ice":{"X":%.1f,"Y":3500.0,"K":2.0e6,"N":-1.1e6},)"
                R"("ice_sigma":{"X":15000.0,"Y":9000.0,"K":3.0e5,"N":4.0e5},)"
                R"("euler_deg":[0.3,-0.1,87.2],"v_b":[5.9,0.02,0.0],"omega_b_deg":[0.0,0.0,0.2],)"
                R"("p_n":[1203.4,-55.2,0.1],"imus_used":4,"quality":0,"quality_names":[],)"
                R"("nis":{"gnss":2.1,"heading":0.8,"load":1.1}})",
                t, 1450000000.0 + t, -120000.0 - 500.0 * t);
  return text;
}

TEST(Bridge, SlowPageDoesNotBlockPublishing) {
  BridgeOptions options = local_options();
  options.client_queue = 256;
  auto bridge = std::make_unique<Bridge>(options);
  const SlowPage slow(bridge->port());
  ASSERT_TRUE(slow.connected());
  ASSERT_TRUE(eventually([&] { return bridge->clients() == 1; }));
  // 100 000 events (45 MB) against a page that takes none: the socket's buffers fill within the
  // first few thousand. Publishing only appends to queues (microseconds each, ~0.1 s in all); a
  // publish that waited for the socket would wait for the server's write timeout (2 s) once the
  // buffers are full, hence the bound of 2 s, which also leaves room for a loaded machine.
  double publishing = 0;
  for (int i = 0; i < 100000; ++i) {
    std::string json = estimate_event(0.01 * i);
    const auto start = Clock::now();
    bridge->publish(std::move(json));
    publishing += seconds_since(start);
  }
  EXPECT_LT(publishing, 2.0);
  const long dropped = bridge->dropped();
  EXPECT_GT(dropped, 0);
  // The stop, the page still connected: its server thread gives up within the write timeout.
  const auto start = Clock::now();
  bridge.reset();
  const double stopping = seconds_since(start);
  EXPECT_LT(stopping, 3.0);
  std::printf("100000 publishes with a stalled page: %.3f s, %ld dropped; stop %.2f s\n",
              publishing, dropped, stopping);
}

TEST(Bridge, TakenPortIsAnInputErrorNamingIt) {
  Bridge first(local_options());
  BridgeOptions options = local_options();
  options.port = first.port();
  try {
    Bridge second(options);
    FAIL() << "a second bridge bound port " << options.port;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(options.port)),
              std::string::npos)
        << e.what();
  }
  // and a port some other program listens on
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)), 0);
  ASSERT_EQ(listen(fd, 1), 0);
  socklen_t length = sizeof(address);
  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  options.port = ntohs(address.sin_port);
  EXPECT_THROW(Bridge{options}, InputError);
  close(fd);
}

TEST(Bridge, RefusesStreamsBeyondMaxClientsAndStillServesThePage) {
  BridgeOptions options = local_options();
  options.max_clients = 2;
  Bridge bridge(options);
  EventReader a(bridge.port()), b(bridge.port());
  ASSERT_TRUE(eventually([&] { return bridge.clients() == 2; }));
  EXPECT_EQ(http_get(bridge.port(), "/events").status(), 503);
  EXPECT_EQ(http_get(bridge.port(), "/").status(), 200);
  EXPECT_EQ(bridge.clients(), 2);
}

TEST(Bridge, DestructorEndsStreamsPromptly) {
  auto bridge = std::make_unique<Bridge>(local_options());
  EventReader idle(bridge->port()), reading(bridge->port());
  ASSERT_TRUE(eventually([&] { return bridge->clients() == 2; }));
  bridge->publish(numbered_event(1));
  ASSERT_TRUE(reading.wait_for(numbered_event(1)));
  // both streams wait on the condition variable (up to the 2 s keepalive period) when it stops
  const auto start = Clock::now();
  bridge.reset();
  const double stopping = seconds_since(start);
  EXPECT_LT(stopping, 3.0);
  EXPECT_TRUE(idle.wait_finished(1000ms));
  EXPECT_TRUE(reading.wait_finished(1000ms));
  std::printf("destructor with two pages connected: %.3f s\n", stopping);
}

// A ship on its own thread: 4 DoFs with σ at 50 Hz, t = k / 50 s, ice X = −120 kN − 0.5 kN/s · t
// (estimate_event), and a status each second, until destroyed.
class SyntheticShip {
 public:
  explicit SyntheticShip(Bridge& bridge)
      : thread_([this, &bridge] {
          const auto start = Clock::now();
          for (int k = 1; running_; ++k) {
            bridge.publish(estimate_event(k / 50.0));
            if (k % 50 == 1) bridge.set_status(status_);
            std::this_thread::sleep_until(start + k * 20ms);
          }
        }) {}
  ~SyntheticShip() {
    running_ = false;
    thread_.join();
  }
  SyntheticShip(const SyntheticShip&) = delete;
  SyntheticShip& operator=(const SyntheticShip&) = delete;

 private:
  const std::string status_ =
      R"({"type":"status","vessel":"Oden","pipeline":"aided","uptime_s":1.0,)"
      R"("streams":{"imu":{"received":3500,"lost":0,"rate_hz":100.0,"age_s":0.01},)"
      R"("gnss":{"received":35,"lost":2,"rate_hz":1.0,"age_s":0.4}},)"
      R"("epochs":{"processed":3500,"skipped_incomplete":1,"late_samples":0},)"
      R"("latency_ms":{"p50":0.3,"p99":1.2},"output_dropped":0,"alarms":{"X":2.0e6}})";
  std::atomic<bool> running_ = true;
  std::thread thread_;
};

// What the page shows of the latest estimate, read from its DOM.
struct Shown {
  long estimates = 0;
  double t = 0, ice_x = 0;
  int ice_x_decimals = 0;
};

TEST(Bridge, HeadlessChromiumShowsTheLiveEstimates) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "no chromium or chromium-browser on PATH";
  // kept after the test: the DOMs and the screenshot, to look at
  const fs::path dir = fs::path(::testing::TempDir()) / "iceload_bridge_chromium";
  fs::remove_all(dir);
  fs::create_directories(dir);
  BridgeOptions options = local_options();
  options.alarms = {{"X", 2e6}, {"N", 1e6}};
  Bridge bridge(options);
  const SyntheticShip ship(bridge);
  const std::string url = "http://127.0.0.1:" + std::to_string(bridge.port()) + "/";
  // The page, its DOM twice a second apart while the events flow, then a screenshot.
  const auto start = Clock::now();
  DevtoolsChromium browser(chromium, test::headless_flags(dir / "profile"));
  const std::string session = test::open_page(browser, url);
  ASSERT_FALSE(session.empty()) << "Chromium did not open the page";
  std::this_thread::sleep_for(2s);
  std::vector<Shown> shown;
  for (const char* name : {"first", "second"}) {
    if (!shown.empty()) std::this_thread::sleep_for(1s);
    // URI-encoded, so that the reply's JSON string needs no unescaping
    const std::string reply = browser.call(
        "Runtime.evaluate",
        R"json({"expression":"encodeURIComponent(document.documentElement.outerHTML)",)json"
        R"json("returnByValue":true})json",
        session);
    const std::string dom = percent_decoded(reply_field(reply, "value"));
    std::ofstream(dir / (std::string(name) + ".html")) << dom;
    const auto estimates = element_text(dom, "estimates"), t = element_text(dom, "last-t"),
               ice = element_text(dom, "ice-X"), state = element_text(dom, "status-state");
    ASSERT_TRUE(estimates && t && ice && state) << reply.substr(0, 2000);
    EXPECT_EQ(*state, "connected");
    Shown s;
    s.estimates = std::atol(estimates->c_str());
    s.t = std::atof(t->c_str());
    s.ice_x = std::atof(ice->c_str());
    const size_t point = ice->find('.');
    s.ice_x_decimals = point == std::string::npos ? 0 : static_cast<int>(ice->size() - point - 1);
    shown.push_back(s);
    std::printf("%s DOM: %ld estimates, t %.2f s, X %s kN\n", name, s.estimates, s.t, ice->c_str());
  }
  // Over DevTools too: with --screenshot Chromium shoots as soon as the page has loaded, before
  // it has drawn an event.
  const std::string png = base64_decoded(
      reply_field(browser.call("Page.captureScreenshot", R"({"format":"png"})", session), "data"));
  std::printf("Chromium, both DOMs and the screenshot: %.1f s\n", seconds_since(start));

  for (const Shown& s : shown) {
    EXPECT_GT(s.estimates, 0);
    EXPECT_GT(s.t, 0.0);
    // the value of the event shown (its t is shown too), in kN to the shown precision
    const double expected_kn = (-120000.0 - 500.0 * s.t) / 1000.0;
    EXPECT_NEAR(s.ice_x, expected_kn, 0.5 * std::pow(10.0, -s.ice_x_decimals) + 1e-9)
        << "t " << s.t;
  }
  EXPECT_TRUE(shown[1].estimates > shown[0].estimates && shown[1].t > shown[0].t)
      << shown[0].estimates << " then " << shown[1].estimates << " estimates, t " << shown[0].t
      << " then " << shown[1].t;

  // The screenshot as the bridge would see it: a PNG of the window, 1400×900, with the plots.
  const fs::path shot = dir / "bridge.png";
  std::ofstream(shot, std::ios::binary) << png;
  ASSERT_TRUE(fs::exists(shot));
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  auto big_endian = [&](size_t at) {
    uint32_t v = 0;
    for (size_t i = at; i < at + 4; ++i)
      v = v << 8 | static_cast<unsigned char>(png[i]);
    return v;
  };
  EXPECT_EQ(big_endian(16), 1400u);  // IHDR: width, height
  EXPECT_EQ(big_endian(20), 900u);
  EXPECT_GT(png.size(), 40000u) << shot;  // the page without data compresses to under 30 kB
  std::printf("screenshot: %s (%zu bytes)\n", shot.c_str(), png.size());
}

}  // namespace
}  // namespace iceload::live
