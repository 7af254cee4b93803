// The bridge page end to end: `iceload replay` of a run into `iceload live --http`, the page in
// headless Chromium read twice while the replay runs. It must update (more estimates, a later t)
// and show the ice load that live wrote for the shown t (to the shown precision).
// ICELOAD_PAGE_RUN=DIR plays another run directory (at ×ICELOAD_PAGE_SPEED) and
// ICELOAD_PAGE_SHOT=FILE keeps the screenshot: docs/figures/bridge_page.png is oden_miz's.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <future>
#include <thread>

#include "iceload/live/live_run.hpp"
#include "iceload/live/replay.hpp"
#include "iceload/rundir/table.hpp"
#include "support/cli.hpp"
#include "support/devtools_chromium.hpp"

namespace iceload::live {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
const fs::path kExample = fs::path(ICELOAD_SOURCE_DIR) / "scenarios/examples/analytic_transit";

TEST(LivePage, UpdatesWhileAReplayRuns) {
  const std::string chromium = test::find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "no chromium or chromium-browser on PATH";
  const fs::path dir = test::fresh_dir("page");
  const char* other = std::getenv("ICELOAD_PAGE_RUN");
  const fs::path run = other ? fs::path(other) : kExample;
  const VesselParams vessel = parse_vessel_toml(run / "vessel.toml");
  LiveRequest rq;
  rq.listen = {parse_endpoint("tcp://127.0.0.1:0", "--listen")};
  rq.vessel = vessel;
  rq.vessel_name = vessel.ship.name;
  rq.pipeline = PipelineKind::aided;
  rq.csv_out = dir / "live.csv";
  rq.http = BridgeOptions{};
  rq.http->bind = "127.0.0.1";
  rq.http->port = 0;
  rq.http->alarms = {{"X", 2e6}};
  rq.idle_exit = 0.5;
  rq.stop_on_signal = false;
  std::promise<std::pair<int, int>> ports;
  rq.on_listening = [&](const std::vector<int>& p, int http) { ports.set_value({p.at(0), http}); };
  LiveSummary summary;
  std::thread live([&] { summary = run_live(rq); });
  const auto [port, http] = ports.get_future().get();
  // 8 s of wall time: 40 s of the log at ×5
  ReplayOptions o;
  o.speed = 5.0;
  o.duration = 40.0;
  if (const char* speed = std::getenv("ICELOAD_PAGE_SPEED")) {
    o.speed = std::atof(speed);
    o.duration = 8.0 * o.speed;
  }
  std::thread replay([&, p = port] {
    replay_run(run, vessel, parse_endpoint(fmt::format("tcp://127.0.0.1:{}", p), "--to"), o);
  });

  struct Shown {
    long estimates = 0;
    double t = 0.0;
    std::string ice_x;
  };
  std::vector<Shown> shown;
  std::string png;
  {
    test::DevtoolsChromium browser(chromium, test::headless_flags(dir / "profile"));
    const std::string session = test::open_page(browser, fmt::format("http://127.0.0.1:{}/", http));
    ASSERT_FALSE(session.empty()) << "Chromium did not open the page";
    for (int i = 0; i < 2; ++i) {
      std::this_thread::sleep_for(i == 0 ? 3s : 1500ms);
      const std::string dom = test::percent_decoded(test::reply_field(
          browser.call(
              "Runtime.evaluate",
              R"json({"expression":"encodeURIComponent(document.documentElement.outerHTML)",)json"
              R"json("returnByValue":true})json",
              session),
          "value"));
      const auto n = test::element_text(dom, "estimates"), t = test::element_text(dom, "last-t"),
                 x = test::element_text(dom, "ice-X");
      ASSERT_TRUE(n && t && x) << dom.substr(0, 2000);
      shown.push_back({std::atol(n->c_str()), std::atof(t->c_str()), *x});
      fmt::print("page: {} estimates, t {} s, ice X {} kN\n", *n, *t, *x);
    }
    png = test::base64_decoded(test::reply_field(
        browser.call("Page.captureScreenshot", R"({"format":"png"})", session), "data"));
  }
  replay.join();
  live.join();
  std::ofstream(dir / "bridge.png", std::ios::binary) << png;
  if (const char* keep = std::getenv("ICELOAD_PAGE_SHOT"))
    std::ofstream(keep, std::ios::binary) << png;
  fmt::print("screenshot: {} ({} bytes)\n", (dir / "bridge.png").string(), png.size());

  // it updated while the replay ran
  ASSERT_EQ(shown.size(), 2u);
  EXPECT_GT(shown[0].estimates, 0);
  EXPECT_GT(shown[1].estimates, shown[0].estimates);
  EXPECT_GT(shown[1].t, shown[0].t);
  // and shows what live estimated at that t (kN to the shown decimals)
  const rundir::Table csv = rundir::read_table(dir / "live.csv", {"t", "ice_X"});
  for (const Shown& s : shown) {
    const size_t point = s.ice_x.find('.');
    const int decimals = point == std::string::npos ? 0 : int(s.ice_x.size() - point - 1);
    bool found = false;
    for (size_t i = 0; i < csv.rows() && !found; ++i)
      found = std::abs(csv.at("t")[i] - s.t) < 0.005 &&
              std::abs(csv.at("ice_X")[i] / 1e3 - std::atof(s.ice_x.c_str())) <=
                  0.5 * std::pow(10.0, -decimals) + 1e-9;
    EXPECT_TRUE(found) << "t " << s.t << " X " << s.ice_x << " kN is no row of live.csv";
  }
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

}  // namespace
}  // namespace iceload::live
