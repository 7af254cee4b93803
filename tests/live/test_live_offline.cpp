// Live equals offline (docs/live.md): `iceload replay` of a run into `iceload live` gives, row
// for row and bit for bit, the estimate of `iceload import nmea` of what the replay recorded
// followed by `iceload estimate` — the same rounded data both ways. Over TCP nothing is lost;
// over UDP the losses are counted.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <future>
#include <thread>

#include "iceload/estimator/run_log.hpp"
#include "iceload/ingest/nmea_import.hpp"
#include "iceload/live/live_run.hpp"
#include "iceload/live/replay.hpp"
#include "iceload/nmea/sentence.hpp"
#include "iceload/rundir/error.hpp"
#include "iceload/rundir/table.hpp"
#include "support/cli.hpp"

namespace iceload::live {
namespace {

namespace fs = std::filesystem;
const fs::path kExample = fs::path(ICELOAD_SOURCE_DIR) / "scenarios/examples/analytic_transit";

// The data rows of a CSV (its # comment lines apart).
std::vector<std::string> data_lines(const fs::path& file) {
  std::vector<std::string> out;
  std::istringstream in(test::read_file(file));
  for (std::string l; std::getline(in, l);)
    if (!l.starts_with("#")) out.push_back(l);
  return out;
}

struct Played {
  LiveSummary live;
  ReplaySummary replay;
};

// `iceload live` on a free port, `iceload replay` into it; the replay recorded in `record`.
Played play(const std::string& scheme, PipelineKind pipeline, const fs::path& csv,
            const fs::path& record, ReplayOptions options, const std::string& host = "127.0.0.1") {
  const VesselParams vessel = parse_vessel_toml(kExample / "vessel.toml");
  LiveRequest rq;
  rq.listen = {parse_endpoint(scheme + "://" + host + ":0", "--listen")};
  rq.vessel = vessel;
  rq.pipeline = pipeline;
  rq.csv_out = csv;
  rq.idle_exit = 0.5;
  rq.duration = 60.0;  // the bound should the replay fail before a line is sent
  rq.stop_on_signal = false;
  std::promise<int> port;
  rq.on_listening = [&](const std::vector<int>& ports, int) { port.set_value(ports.at(0)); };
  Played out;
  std::thread live([&] {
    try {
      out.live = run_live(rq);
    } catch (...) {
      port.set_exception(std::current_exception());  // before listening: the caller rethrows
    }
  });
  std::future<int> listening = port.get_future();
  int p = 0;
  try {
    p = listening.get();
  } catch (...) {
    live.join();
    throw;
  }
  options.record_dir = record;
  out.replay =
      replay_run(kExample, vessel,
                 parse_endpoint(fmt::format("{}://127.0.0.1:{}", scheme, p), "--to"), options);
  live.join();
  return out;
}

// The offline path: import what the replay recorded, estimate it.
fs::path offline(const fs::path& dir, const fs::path& record, PipelineKind pipeline) {
  const VesselParams vessel = parse_vessel_toml(kExample / "vessel.toml");
  ingest::ImportRequest rq;
  rq.nmea_logs = {record / "nav.nmea"};
  for (size_t k = 0; k < vessel.imus.size(); ++k)
    rq.imu_files.push_back(record / fmt::format("imu{}.csv", k + 1));
  rq.vessel_file = kExample / "vessel.toml";
  rq.run_dir = dir / "imported";
  ingest::import_nmea(rq);
  const fs::path out = dir / "offline.csv";
  EstimateRequest e;
  e.pipeline = pipeline;
  estimate_run_directory(rq.run_dir, vessel, e, out);
  return out;
}

class LiveEqualsOffline : public ::testing::TestWithParam<PipelineKind> {};

TEST_P(LiveEqualsOffline, OverTcpAtFullSpeed) {
  const fs::path dir = test::fresh_dir(std::string(to_string(GetParam())));
  ReplayOptions o;
  o.max = true;
  const Played p = play("tcp", GetParam(), dir / "live.csv", dir / "record", o);
  for (const std::string& l : p.live.lines())
    fmt::print("{}\n", l);
  // nothing lost: every line sent was read
  EXPECT_EQ(p.live.stats.lines, p.replay.nmea_lines + p.replay.imu_lines);
  EXPECT_EQ(p.live.stats.imu.received, p.replay.imu_lines);
  EXPECT_EQ(p.live.stats.imu_lost, 0);
  EXPECT_EQ(p.live.stats.epochs, 6000);
  EXPECT_EQ(p.live.stats.epochs_incomplete, 0);
  EXPECT_TRUE(p.live.stats.nmea_skipped.empty());
  const std::vector<std::string> live = data_lines(dir / "live.csv");
  const std::vector<std::string> off = data_lines(offline(dir, dir / "record", GetParam()));
  ASSERT_GT(live.size(), 5000u);
  ASSERT_EQ(live.size(), off.size());
  for (size_t i = 0; i < live.size(); ++i)
    ASSERT_EQ(live[i], off[i]) << "row " << i;
}

TEST_P(LiveEqualsOffline, OverUdpInTimeAtTwentyTimesRealTime) {
  const fs::path dir = test::fresh_dir(std::string(to_string(GetParam())));
  ReplayOptions o;
  o.speed = 20.0;
  o.duration = 10.0;
  const Played p = play("udp", GetParam(), dir / "live.csv", dir / "record", o);
  for (const std::string& l : p.live.lines())
    fmt::print("{}\n", l);
  // every datagram is either read or missing from the IMU sequence numbers at its end
  EXPECT_EQ(p.replay.dropped, 0);
  EXPECT_EQ(p.live.stats.imu.received + p.live.stats.imu_lost, p.replay.imu_lines);
  if (p.live.stats.imu_lost > 0 || p.live.stats.lines != p.replay.nmea_lines + p.replay.imu_lines)
    GTEST_SKIP() << "UDP lost datagrams on this machine: counted, nothing to compare";
  const std::vector<std::string> live = data_lines(dir / "live.csv");
  const std::vector<std::string> off = data_lines(offline(dir, dir / "record", GetParam()));
  ASSERT_GT(live.size(), 900u);
  ASSERT_EQ(live.size(), off.size());
  for (size_t i = 0; i < live.size(); ++i)
    ASSERT_EQ(live[i], off[i]) << "row " << i;
}

// The UDP outputs: a $PICEL (and $PICES) pair and a JSON line per estimate, the same numbers as
// the CSV (JSON: shortest round trip, exact; NMEA: kN to 0.1).
TEST(LiveOutputs, NmeaAndJsonLinesCarryTheEstimates) {
  const fs::path dir = test::fresh_dir("outputs");
  const VesselParams vessel = parse_vessel_toml(kExample / "vessel.toml");
  LineQueue received(1 << 20);
  std::atomic<int> sources{1};
  Listener nmea_in(parse_endpoint("udp://127.0.0.1:0", "test"), received, sources);
  Listener json_in(parse_endpoint("udp://127.0.0.1:0", "test"), received, sources);
  LiveRequest rq;
  rq.listen = {parse_endpoint("tcp://127.0.0.1:0", "--listen")};
  rq.vessel = vessel;
  rq.pipeline = PipelineKind::aided;
  rq.csv_out = dir / "live.csv";
  rq.nmea_out = parse_endpoint(fmt::format("udp://127.0.0.1:{}", nmea_in.port()), "--nmea-out");
  rq.json_out = parse_endpoint(fmt::format("udp://127.0.0.1:{}", json_in.port()), "--json-out");
  rq.idle_exit = 0.5;
  rq.duration = 60.0;
  rq.stop_on_signal = false;
  std::promise<int> port;
  rq.on_listening = [&](const std::vector<int>& ports, int) { port.set_value(ports.at(0)); };
  LiveSummary summary;
  std::thread live([&] { summary = run_live(rq); });
  ReplayOptions o;
  o.speed = 20.0;  // in time: the receivers keep up
  o.duration = 10.0;
  replay_run(kExample, vessel,
             parse_endpoint(fmt::format("tcp://127.0.0.1:{}", port.get_future().get()), "--to"), o);
  live.join();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::vector<InLine> lines;
  received.pop(lines, 1 << 20, Clock::now());
  std::vector<std::string> picel, pices, json;
  for (const InLine& l : lines) {
    const nmea::Parsed p = nmea::parse_sentence(l.text);
    if (l.text.starts_with("$PICEL")) picel.push_back(l.text);
    if (l.text.starts_with("$PICES")) pices.push_back(l.text);
    if (l.text.starts_with("$")) {
      // a proprietary sentence is well formed (checksum, length) but not one iceload reads
      EXPECT_EQ(p.drop, nmea::Drop::unknown_sentence) << l.text;
    }
    if (l.text.starts_with("{")) json.push_back(l.text);
    EXPECT_LE(l.text.size(), l.text.starts_with("$") ? size_t(nmea::kMaxLength) : 4096u);
  }
  EXPECT_EQ(summary.nmea_out_dropped + summary.json_out_dropped, 0);
  const rundir::Table csv = rundir::read_table(dir / "live.csv", {"t", "ice_X", "ice_sigma_N"});
  ASSERT_EQ(csv.rows(), size_t(summary.stats.estimates));
  ASSERT_EQ(picel.size(), csv.rows());
  ASSERT_EQ(pices.size(), csv.rows());
  ASSERT_EQ(json.size(), csv.rows());
  for (size_t i = 0; i < csv.rows(); i += 37) {
    // $PICEL,hhmmss.ss,X,Y,K,N,Q*HH
    std::vector<std::string> f;
    std::istringstream fields(picel[i].substr(0, picel[i].find('*')));
    for (std::string x; std::getline(fields, x, ',');)
      f.push_back(x);
    ASSERT_EQ(f.size(), 7u) << picel[i];
    EXPECT_EQ(f[2], fmt::format("{:.1f}", csv.at("ice_X")[i] / 1e3)) << picel[i];
    EXPECT_NE(pices[i].find(fmt::format(",{:.1f}*", csv.at("ice_sigma_N")[i] / 1e3)),
              std::string::npos)
        << pices[i];
    // the JSON's numbers are the CSV's, bit for bit
    EXPECT_NE(json[i].find(fmt::format("\"t\":{},", csv.at("t")[i])), std::string::npos);
    EXPECT_NE(json[i].find(fmt::format("\"ice\":{{\"X\":{},", csv.at("ice_X")[i])),
              std::string::npos)
        << json[i];
  }
}

TEST(LiveMulticast, AGroupIsJoinedAndHeard) {
  const fs::path dir = test::fresh_dir("multicast");
  ReplayOptions o;
  o.speed = 20.0;
  o.duration = 3.0;
  Played p;
  try {
    p = play("udp", PipelineKind::paper, dir / "live.csv", dir / "record", o, "239.255.42.99");
  } catch (const InputError& e) {
    GTEST_SKIP() << "no multicast on this machine: " << e.what();
  }
  EXPECT_EQ(p.replay.dropped, 0);
  EXPECT_EQ(p.live.stats.imu.received + p.live.stats.imu_lost, p.replay.imu_lines);
  EXPECT_GT(p.live.stats.estimates, 100);
}

INSTANTIATE_TEST_SUITE_P(Pipelines, LiveEqualsOffline,
                         ::testing::Values(PipelineKind::paper, PipelineKind::aided),
                         [](const auto& param_info) {
                           return std::string(to_string(param_info.param));
                         });

TEST(LiveCli, RefusesBadArgumentsNamingThem) {
  const test::CliResult url = test::run_cli(
      fmt::format("live --listen http://x:1 --vessel {}", (kExample / "vessel.toml").string()));
  EXPECT_EQ(url.status, 1);
  EXPECT_NE(url.output.find("--listen http://x:1"), std::string::npos) << url.output;
  const test::CliResult max =
      test::run_cli(fmt::format("replay {} --to udp://127.0.0.1:9 --max", kExample.string()));
  EXPECT_EQ(max.status, 1);
  EXPECT_NE(max.output.find("--max needs a TCP receiver"), std::string::npos) << max.output;
  const test::CliResult alarm =
      test::run_cli(fmt::format("live --listen udp://127.0.0.1:0 --vessel {} --http 0 --alarm Q=5",
                                (kExample / "vessel.toml").string()));
  EXPECT_EQ(alarm.status, 1);
  EXPECT_NE(alarm.output.find("--alarm Q=5"), std::string::npos) << alarm.output;
  const test::CliResult nobody = test::run_cli(
      fmt::format("replay {} --to tcp://127.0.0.1:1 -q --connect-timeout 0.3", kExample.string()));
  EXPECT_EQ(nobody.status, 1);
  EXPECT_NE(nobody.output.find("cannot connect"), std::string::npos) << nobody.output;
}

}  // namespace
}  // namespace iceload::live
