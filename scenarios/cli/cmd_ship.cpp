// iceload ship SCENARIO [-o FIGURE.png]: the scenario's ship straight ahead in calm open water,
// the independent truth beside what the estimator is told (docs/simulator.md, "The truth's
// ship"): resistance, wake, thrust deduction, the pitch that self-propels the truth, its shaft
// power, and the surge force the told model makes of that pitch — the false ice load it would
// report in open water at each speed.
#include <fmt/format.h>

#include "commands.hpp"
#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/load_models.hpp"
#include "iceload/render/plot.hpp"
#include "iceload/scenarios/scenario.hpp"
#include "iceload/simulator/truth.hpp"

namespace iceload::cli {

namespace {

struct ShipArgs {
  std::string scenario;
  std::string figure;
  double from = 1.0, to = 8.0, step = 1.0;
};

void ship(const ShipArgs& a) {
  const scenarios::Scenario s = scenarios::parse_scenario(a.scenario);
  if (!(a.step > 0.0) || !(a.from > 0.0) || a.to < a.from) {
    throw InputError("--from, --to, --step: need 0 < from ≤ to and step > 0");
  }
  std::vector<double> speeds;
  for (double u = a.from; u <= a.to + 1e-9; u += a.step)
    speeds.push_back(u);
  const std::vector<sim::SelfPropulsionPoint> truth = sim::truth_self_propulsion(s.sim, speeds);
  const VesselParams& told = s.told;
  fmt::print(
      "{}: straight ahead in calm open water, the truth self-propelled at {} rpm\n"
      "{:>5} | {:>9} {:>9} | {:>6} {:>6} | {:>6} {:>6} | {:>6} {:>9} | {:>10} {:>11}\n",
      s.name, s.sim.autopilot.shaft_rpm, "u m/s", "R true kN", "told kN", "w", "told", "t", "told",
      "P/D", "power MW", "told T kN", "false X kN");
  std::vector<double> u_axis, r_true, r_told, t_told_net, false_x;
  for (const sim::SelfPropulsionPoint& q : truth) {
    const double R_told = -hydrodynamic_load(told, q.speed, 0.0, 0.0).x();
    PropulsionState act;
    act.rpm = {s.sim.autopilot.shaft_rpm, s.sim.autopilot.shaft_rpm};
    act.pd = {q.pitch_ratio, q.pitch_ratio};
    const double X_told = propulsion_load(told, BSeries::standard(), act, q.speed).tau.x();
    // The told model's ice load in steady open water: ice = −hydro − prop = R_told − X_told.
    const double ice = R_told - X_told;
    fmt::print(
        "{:>5.1f} | {:>9.1f} {:>9.1f} | {:>6.3f} {:>6.3f} | {:>6.3f} {:>6.3f} | {:>6.3f} {:>9.2f} "
        "| "
        "{:>10.1f} {:>11.1f}\n",
        q.speed, q.resistance / 1e3, R_told / 1e3, q.wake_fraction, told.propulsion.wake_fraction,
        q.thrust_deduction, told.propulsion.thrust_deduction, q.pitch_ratio,
        2.0 * q.shaft_power / 1e6, X_told / 1e3, ice / 1e3);
    u_axis.push_back(q.speed);
    r_true.push_back(q.resistance / 1e3);
    r_told.push_back(R_told / 1e3);
    t_told_net.push_back(X_told / 1e3);
    false_x.push_back(ice / 1e3);
  }
  fmt::print(
      "(told T: the told propulsion model's surge force at the truth's pitch; false X: the ice "
      "load the told models report there, R told − told T)\n");
  if (a.figure.empty()) return;
  render::Figure f;
  f.title = s.name + ": the truth's ship and the told model, straight ahead in calm water";
  f.width = 1400;
  f.height = 600;
  f.columns = 2;
  // One curve over the speeds: the truth solid blue, the told model dashed orange.
  const render::Rgb truth_color{0.0, 0.3, 0.7}, told_color{0.85, 0.33, 0.1};
  auto curve = [&](std::string label, const std::vector<double>& y, render::Rgb color,
                   bool dashed) {
    render::Series c;
    c.label = std::move(label);
    c.x = u_axis;
    c.y = y;
    c.color = color;
    c.width = 2.0;
    c.dashed = dashed;
    return c;
  };
  render::Panel r{"Resistance", "u (m/s)", "R (kN)", {}, {}, {}};
  r.series = {curve("truth: Holtrop-Mennen 1982", r_true, truth_color, false),
              curve("told: eq. (36)", r_told, told_color, true)};
  render::Panel p{
      "At the truth's self-propulsion pitch", "u (m/s)", "surge force (kN)", {}, {}, {}};
  render::Series zero;
  zero.y = {0.0};
  zero.color = {0.4, 0.4, 0.4};
  zero.width = 0.8;
  zero.style = render::SeriesStyle::hline;
  p.series = {curve("truth: R = (1 - t) 2T", r_true, truth_color, false),
              curve("told thrust at that pitch, eq. (35)", t_told_net, told_color, true),
              curve("told false ice load X", false_x, {0.5, 0.0, 0.5}, false), zero};
  f.panels = {r, p};
  render::write_png(f, a.figure);
  fmt::print("figure: {}\n", a.figure);
}

}  // namespace

void add_ship_command(CLI::App& app) {
  auto a = std::make_shared<ShipArgs>();
  CLI::App* cmd = app.add_subcommand(
      "ship",
      "The scenario's ship straight ahead: the independent truth (resistance, wake, thrust "
      "deduction, pitch, power) beside the told model, and the false ice load that makes");
  cmd->add_option("scenario", a->scenario, "Scenario file")->required();
  cmd->add_option("-o,--figure", a->figure, "Write the curves as a PNG figure");
  cmd->add_option("--from", a->from, "Lowest speed, m/s (default 1)");
  cmd->add_option("--to", a->to, "Highest speed, m/s (default 8)");
  cmd->add_option("--step", a->step, "Speed step, m/s (default 1)");
  cmd->callback([a] { ship(*a); });
}

}  // namespace iceload::cli
