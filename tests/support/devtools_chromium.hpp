// Headless Chromium for the tests that look at a page while it updates (the bridge page of
// iceload live): driven over the DevTools protocol, with the few decoders its replies need.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace iceload::test {

using namespace std::chrono_literals;

// Chromium on PATH, or empty.
inline std::string find_chromium() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    const std::string cmd = std::string("command -v ") + name + " > /dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return name;
  }
  return {};
}

// Headless Chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe: it
// reads commands on fd 3 and writes replies and events on fd 4, each message ending in '\0').
// Why not --dump-dom: it serializes the DOM as soon as the page has loaded, before the first
// events are shown, and --virtual-time-budget never expires while the event stream is open
// (virtual time stops while a fetch is pending); --timeout only cuts a load that is slow.
class DevtoolsChromium {
 public:
  DevtoolsChromium(const std::string& chromium, const std::vector<std::string>& flags) {
    // under `timeout`, so that a browser the test loses track of ends anyway
    std::vector<std::string> args{"timeout", "60", chromium};
    args.insert(args.end(), flags.begin(), flags.end());
    args.emplace_back("--remote-debugging-pipe");
    std::vector<char*> argv;
    for (std::string& a : args)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    int commands[2], replies[2];
    if (pipe(commands) != 0 || pipe(replies) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {  // the child: only async-signal-safe calls until exec
      dup2(commands[0], 3);
      dup2(replies[1], 4);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 1);
      dup2(null, 2);
      for (int fd : {commands[0], commands[1], replies[0], replies[1], null})
        if (fd > 4) close(fd);
      execvp(argv[0], argv.data());
      _exit(127);
    }
    close(commands[0]);
    close(replies[1]);
    out_ = commands[1];
    in_ = replies[0];
  }
  ~DevtoolsChromium() {
    if (pid_ <= 0) return;
    call("Browser.close", "{}", "", 3000ms);
    close(out_);
    close(in_);
    const auto end = std::chrono::steady_clock::now() + 5s;
    while (waitpid(pid_, nullptr, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        break;
      }
      std::this_thread::sleep_for(20ms);
    }
  }
  DevtoolsChromium(const DevtoolsChromium&) = delete;
  DevtoolsChromium& operator=(const DevtoolsChromium&) = delete;

  // One command; its reply (the events before it skipped), or empty after `timeout`.
  std::string call(const std::string& method, const std::string& params,
                   const std::string& session = "", std::chrono::milliseconds timeout = 20000ms) {
    if (pid_ <= 0) return {};
    const int id = ++last_id_;
    std::string message = "{\"id\":" + std::to_string(id) + ",\"method\":\"" + method +
                          "\",\"params\":" + params +
                          (session.empty() ? "" : ",\"sessionId\":\"" + session + "\"") + "}";
    message.push_back('\0');
    if (write(out_, message.data(), message.size()) != static_cast<ssize_t>(message.size()))
      return {};
    // replies are {"id":N,...} (Chromium writes keys sorted); events start {"method":...}
    const std::string reply_start = "{\"id\":" + std::to_string(id) + ",";
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      for (size_t stop; (stop = received_.find('\0')) != std::string::npos;) {
        std::string reply = received_.substr(0, stop);
        received_.erase(0, stop + 1);
        if (reply.rfind(reply_start, 0) == 0) return reply;
      }
      pollfd ready{in_, POLLIN, 0};
      if (poll(&ready, 1, 100) <= 0) continue;
      char buffer[65536];
      const ssize_t n = read(in_, buffer, sizeof(buffer));
      if (n <= 0) return {};
      received_.append(buffer, static_cast<size_t>(n));
    }
    return {};
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1, in_ = -1;
  int last_id_ = 0;
  std::string received_;
};

// The string field `key` of a DevTools reply (values without quotes or escapes only). No
// std::regex: it recurses per character and overflows the stack on a page's DOM.
inline std::string reply_field(const std::string& reply, const std::string& key) {
  const std::string start = "\"" + key + "\":\"";
  const size_t begin = reply.find(start);
  if (begin == std::string::npos) return {};
  const size_t value = begin + start.size(), end = reply.find('"', value);
  return end == std::string::npos ? std::string() : reply.substr(value, end - value);
}

// The flags of a headless Chromium (no sandbox, no GPU, no first run) on a screen of
// width × height, its profile in `profile`.
inline std::vector<std::string> headless_flags(const std::filesystem::path& profile,
                                               int width = 1400, int height = 900) {
  return {"--headless",
          "--no-sandbox",
          "--disable-gpu",
          "--disable-background-networking",
          "--no-first-run",
          "--hide-scrollbars",
          "--window-size=" + std::to_string(width) + "," + std::to_string(height),
          "--user-data-dir=" + profile.string()};
}

// Opens `url` in a new target, attaches to it (flattened) and sets its viewport to the screen
// (the window's is smaller by its frame): the session id, empty when Chromium did not open it.
inline std::string open_page(DevtoolsChromium& browser, const std::string& url, int width = 1400,
                             int height = 900) {
  const std::string target =
      reply_field(browser.call("Target.createTarget", "{\"url\":\"" + url + "\"}"), "targetId");
  if (target.empty()) return {};
  const std::string session = reply_field(
      browser.call("Target.attachToTarget", "{\"targetId\":\"" + target + "\",\"flatten\":true}"),
      "sessionId");
  if (session.empty()) return {};
  browser.call("Emulation.setDeviceMetricsOverride",
               "{\"width\":" + std::to_string(width) + ",\"height\":" + std::to_string(height) +
                   ",\"deviceScaleFactor\":1,\"mobile\":false}",
               session);
  return session;
}

inline std::string percent_decoded(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%' && i + 2 < text.size()) {
      out.push_back(static_cast<char>(std::stoi(text.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(text[i]);
    }
  }
  return out;
}

inline std::string base64_decoded(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  uint32_t bits = 0;
  int count = 0;
  for (const char c : text) {
    const size_t v = alphabet.find(c);
    if (v == std::string::npos) continue;  // '=' and anything else
    bits = bits << 6 | static_cast<uint32_t>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<char>((bits >> count) & 0xff));
    }
  }
  return out;
}

// The text of the element with this id in a serialized DOM, if there is one.
inline std::optional<std::string> element_text(const std::string& dom, const std::string& id) {
  const size_t attribute = dom.find("id=\"" + id + "\"");
  if (attribute == std::string::npos) return std::nullopt;
  const size_t begin = dom.find('>', attribute), end = dom.find('<', begin);
  if (begin == std::string::npos || end == std::string::npos) return std::nullopt;
  return dom.substr(begin + 1, end - begin - 1);
}

}  // namespace iceload::test
