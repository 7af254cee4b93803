// iceload live --listen URL... --vessel VESSEL.toml [--pipeline paper|aided] [-o FILE]
// [--http PORT] [--nmea-out URL] [--json-out URL]: the estimator on a ship's live streams
// (live/live_run.hpp, docs/live.md); prints the account when it ends (SIGINT, SIGTERM, or
// --idle-exit / --duration).
#include <fmt/format.h>

#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/live/live_run.hpp"
#include "iceload/live/replay.hpp"
#include "iceload/nmea/sentence.hpp"

namespace iceload::cli {

void add_live_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> listen, alarms;
    std::string vessel, pipeline = "paper", options, config, output, nmea_out, json_out;
    std::string bind = "0.0.0.0";
    int http = -1;
    double wait = 0.2, idle_exit = -1.0, duration = -1.0;
    bool rudder_absent = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "live", "Estimate live from NMEA 0183 and IMU streams over UDP or TCP (docs/live.md)");
  cmd->add_option("--listen", a->listen,
                  "udp://HOST:PORT (a multicast group joins it) or tcp://HOST:PORT; repeatable")
      ->required();
  cmd->add_option("--vessel", a->vessel, "Vessel description (vessel.toml)")->required();
  cmd->add_option("--pipeline", a->pipeline, "Estimation pipeline (paper, aided)")
      ->capture_default_str();
  cmd->add_option("--options", a->options, "Estimator options TOML");
  cmd->add_option("--config", a->config, "IMPORT.toml: talkers, shafts, pitch and rudder scales");
  cmd->add_option("-o,--output", a->output, "CSV of the estimates (estimate.csv's columns)");
  cmd->add_option("--http", a->http, "Serve the bridge page on this port");
  cmd->add_option("--http-bind", a->bind, "Address of the page's server")->capture_default_str();
  cmd->add_option("--alarm", a->alarms,
                  "DOF=LIMIT: the page's alarm on |ice load|, kN or kN m (e.g. X=2000); "
                  "repeatable");
  cmd->add_option("--nmea-out", a->nmea_out, "udp://HOST:PORT: $PICEL/$PICES per estimate");
  cmd->add_option("--json-out", a->json_out, "udp://HOST:PORT: one JSON line per estimate");
  cmd->add_option("--alignment-wait", a->wait,
                  "s: the longest an IMU epoch waits for the slower streams")
      ->capture_default_str();
  cmd->add_flag("--rudder-absent", a->rudder_absent,
                "The ship sends no RSA: the rudders are taken as 0°");
  cmd->add_option("--idle-exit", a->idle_exit, "s without input (once input came): stop");
  cmd->add_option("--duration", a->duration, "s of wall time: stop");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress lines");
  cmd->callback([a] {
    live::LiveRequest rq;
    for (const std::string& u : a->listen)
      rq.listen.push_back(live::parse_endpoint(u, "--listen"));
    rq.vessel = parse_vessel_toml(a->vessel);
    rq.vessel_name = rq.vessel.ship.name;
    rq.pipeline = pipeline_kind(a->pipeline, "--pipeline");
    if (!a->options.empty()) rq.options = parse_pipeline_options(a->options);
    if (!a->config.empty()) rq.live.config = ingest::parse_import_config(a->config);
    if (!(a->wait > 0.0 && a->wait <= 10.0))
      throw InputError(fmt::format("--alignment-wait {}: expected 0 < s ≤ 10", a->wait));
    rq.live.alignment_wait = a->wait;
    rq.live.rudder_absent = a->rudder_absent;
    rq.csv_out = a->output;
    if (!a->nmea_out.empty()) rq.nmea_out = live::parse_endpoint(a->nmea_out, "--nmea-out");
    if (!a->json_out.empty()) rq.json_out = live::parse_endpoint(a->json_out, "--json-out");
    if (a->http >= 0) {
      live::BridgeOptions b;
      b.port = a->http;
      b.bind = a->bind;
      for (const std::string& al : a->alarms) {
        const size_t eq = al.find('=');
        const std::string dof = al.substr(0, eq);
        static const std::string known = "XYZKMN";
        double limit = 0.0;
        if (eq == std::string::npos || dof.size() != 1 || known.find(dof) == std::string::npos ||
            !(std::sscanf(al.c_str() + eq + 1, "%lf", &limit) == 1 && limit > 0.0))
          throw InputError(
              fmt::format("--alarm {}: expected DOF=LIMIT with DOF one of X Y Z K M "
                          "N and LIMIT > 0 (kN or kN m)",
                          al));
        b.alarms[dof] = limit * 1e3;
      }
      rq.http = b;
    } else if (!a->alarms.empty()) {
      throw InputError("--alarm: only with --http (the alarms are shown on the page)");
    }
    rq.idle_exit = a->idle_exit;
    rq.duration = a->duration;
    rq.on_listening = [a](const std::vector<int>& ports, int http_port) {
      for (size_t i = 0; i < ports.size(); ++i)
        fmt::print(stderr, "listening: {} (port {})\n", a->listen[i], ports[i]);
      if (http_port >= 0) fmt::print(stderr, "bridge page: http://{}:{}/\n", a->bind, http_port);
    };
    if (!a->quiet) rq.on_progress = [](const std::string& l) { fmt::print(stderr, "{}\n", l); };
    const live::LiveSummary s = live::run_live(rq);
    for (const std::string& line : s.lines())
      fmt::print("{}\n", line);
    if (!a->output.empty()) fmt::print("estimates: {}\n", a->output);
  });
}

void add_replay_command(CLI::App& app) {
  struct Args {
    std::string run_dir, to, record, vessel, utc_start;
    double speed = 1.0, duration = -1.0, connect_timeout = 10.0;
    bool max = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Play a run directory as live NMEA 0183 and IMU streams (docs/live.md)");
  cmd->add_option("run_dir", a->run_dir, "Run directory")->required();
  cmd->add_option("--to", a->to, "udp://HOST:PORT or tcp://HOST:PORT")->required();
  auto* speed = cmd->add_option("--speed", a->speed, "× real time")->capture_default_str();
  cmd->add_flag("--max", a->max, "As fast as the receiver takes them (TCP)")->excludes(speed);
  cmd->add_option("--record", a->record, "Write what is sent: DIR/nav.nmea, DIR/imu<k>.csv");
  cmd->add_option("--vessel", a->vessel, "Vessel description (default RUN_DIR/vessel.toml)");
  cmd->add_option("--utc-start", a->utc_start,
                  "UTC of t = 0, ISO 8601 or Unix s (default: the run's, else 2000-01-01)");
  cmd->add_option("--duration", a->duration, "s of the log to play (default: all)");
  cmd->add_option("--connect-timeout", a->connect_timeout,
                  "s of retrying a TCP receiver that is not listening yet")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "No progress lines");
  cmd->callback([a] {
    const std::filesystem::path run(a->run_dir);
    if (!std::filesystem::is_directory(run))
      throw InputError(fmt::format("{}: not a run directory", run.string()));
    const VesselParams vessel = parse_vessel_toml(
        a->vessel.empty() ? run / "vessel.toml" : std::filesystem::path(a->vessel));
    live::ReplayOptions o;
    o.speed = a->speed;
    o.max = a->max;
    o.duration = a->duration;
    o.record_dir = a->record;
    o.connect_timeout = a->connect_timeout;
    if (!a->utc_start.empty()) {
      const auto t = nmea::parse_stamp(a->utc_start);
      if (!t)
        throw InputError(
            fmt::format("--utc-start {}: neither ISO 8601 UTC nor Unix seconds", a->utc_start));
      o.utc_start = *t;
    }
    const live::ReplaySummary s =
        live::replay_run(run, vessel, live::parse_endpoint(a->to, "--to"), o, [a](double t) {
          if (!a->quiet) fmt::print(stderr, "replay: t = {:.1f} s\n", t);
        });
    fmt::print(
        "sent {} NMEA lines and {} IMU lines in {} sends ({} dropped) to {}: {:.1f} s of log in "
        "{:.1f} s ({:.1f}x)\n",
        s.nmea_lines, s.imu_lines, s.sends, s.dropped, a->to, s.log_seconds, s.wall,
        s.wall > 0 ? s.log_seconds / s.wall : 0.0);
    if (!a->record.empty()) fmt::print("recorded: {}\n", a->record);
  });
}

}  // namespace iceload::cli
