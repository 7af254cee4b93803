// The bridge page (docs/live.md, "The bridge page"): iceload live's own web server. GET / serves
// one self-contained page (web/bridge.html, embedded at build time); GET /events is a stream of
// server-sent events, each `data:` one JSON object (the estimate JSON of docs/live.md, or a
// status object); GET /status the last status JSON ({} before the first); GET /config the alarm
// thresholds. Publishing never blocks the estimator: each client has a bounded queue, and what
// does not fit is dropped and counted. A new page receives the status and the last `history`
// estimates first, and a comment every 2 s when nothing comes.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>

namespace iceload::live {

struct BridgeOptions {
  std::string bind = "0.0.0.0";
  int port = 8080;            // 0: any free port (port() tells which)
  size_t client_queue = 256;  // events held per client before the oldest are dropped
  // Event streams served at once: each holds one server thread while open, so the server runs
  // max_clients + 4 threads (the rest serve the page, /status and /config); one more is refused
  // with 503 and its page retries.
  int max_clients = 8;
  size_t history = 600;  // the last estimate events a new client receives first (its plots)
  // Alarm thresholds on |ice load| per DoF name ("X", "Y", "Z", "K", "M", "N"), N or N·m, shown
  // on the page (the page turns the DoF red above it).
  std::map<std::string, double> alarms;
};

// The page's text (generated from web/bridge.html).
std::string_view bridge_html();

class Bridge {
 public:
  // Starts serving on its own threads; InputError when the address cannot be bound.
  explicit Bridge(BridgeOptions options);
  // Stops the server and ends every event stream: at once, or within the 2 s write timeout when
  // a page has stopped reading.
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  int port() const;
  // One estimate event (a JSON object, one line) to every client; never blocks.
  void publish(std::string json);
  // The latest status (a JSON object): sent to every client as an event named "status", and
  // served at /status.
  void set_status(std::string json);
  long dropped() const;  // events dropped from full client queues, all clients
  int clients() const;   // event streams open now

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace iceload::live
