#include "iceload/scenarios/budget.hpp"

#include <fmt/format.h>

#include <cmath>

#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/load_models.hpp"
#include "iceload/estimator/lowpass.hpp"
#include "iceload/rundir/interpolate.hpp"
#include "iceload/rundir/layout.hpp"
#include "iceload/rundir/table.hpp"

namespace iceload::scenarios {

namespace fs = std::filesystem;

namespace {

constexpr std::array<int, 3> kDofs = {0, 1, 5};  // X, Y, N of the 6-DoF columns

// A contribution series per DoF, over the estimate's time base.
struct Series {
  std::string name;
  std::array<std::vector<double>, 3> x;
};

BudgetTerm summarise(const Series& s, size_t from, double fs_hz, double cutoff_hz) {
  BudgetTerm b;
  b.name = s.name;
  for (size_t d = 0; d < 3; ++d) {
    const std::vector<double>& x = s.x[d];
    const std::vector<double> slow = lowpass_zero_phase(x, cutoff_hz, fs_hz);
    double sum = 0.0, sq = 0.0;
    for (size_t i = from; i < x.size(); ++i) {
      sum += x[i];
      sq += slow[i] * slow[i];
    }
    const double n = static_cast<double>(x.size() - from);
    b.mean[d] = sum / n;
    b.rms[d] = std::sqrt(sq / n);
  }
  return b;
}

}  // namespace

const BudgetTerm& ErrorBudget::term(const std::string& name) const {
  for (const BudgetTerm& t : terms) {
    if (t.name == name) return t;
  }
  throw std::out_of_range("no budget term " + name);
}

ErrorBudget error_budget(const fs::path& run_dir, const VesselParams& told,
                         const fs::path& estimate_csv, double skip, double cutoff_hz) {
  using rundir::load_column;
  // The estimate: its time base and ice loads.
  const rundir::Table est = rundir::read_table(estimate_csv, {"t", "ice_X", "ice_Y", "ice_N"});
  const std::vector<double>& t = est.at("t");
  const size_t n = t.size();
  if (n < 10) throw InputError(fmt::format("{}: too few rows for a budget", estimate_csv.string()));
  // The truth: motion and loads, on the estimate's time base.
  const std::vector<std::string> motion_cols = {"t",  "roll", "pitch",  "u",      "v",
                                                "w",  "p",    "q",      "r",      "ax",
                                                "ay", "az",   "alphax", "alphay", "alphaz"};
  const rundir::Table motion = rundir::read_table(run_dir / rundir::kTruthMotionFile, motion_cols);
  std::vector<std::string> load_cols = {"t"};
  for (const char* c : {"ice", "hydro", "prop", "wind", "restoring"}) {
    for (int d : kDofs)
      load_cols.push_back(load_column(c, d));
  }
  const rundir::Table loads = rundir::read_table(run_dir / rundir::kTruthLoadsFile, load_cols,
                                                 rundir::truth_rudder_columns());
  const rundir::Table prop =
      rundir::read_table(run_dir / rundir::kPropulsionFile, rundir::propulsion_columns());
  const rundir::Table wind =
      rundir::read_table(run_dir / rundir::kWindFile, rundir::wind_columns());
  auto on_t = [&](const rundir::Table& tab, const std::string& c) {
    return rundir::interpolate(tab.at("t"), tab.at(c), t);
  };
  std::array<std::vector<double>, 14> m;
  for (size_t c = 1; c < motion_cols.size(); ++c)
    m[c - 1] = on_t(motion, motion_cols[c]);
  enum { roll, pitch, u, v, w, p, q, r, ax, ay, az, alx, aly, alz };
  std::vector<std::vector<double>> act;
  for (size_t c = 1; c < rundir::propulsion_columns().size(); ++c)
    act.push_back(on_t(prop, rundir::propulsion_columns()[c]));
  const std::vector<double> wind_speed = on_t(wind, "speed"), wind_angle = on_t(wind, "angle");

  ErrorBudget b;
  b.skip = skip;
  b.cutoff_hz = cutoff_hz;
  b.rudder_split = loads.find("rudder_X") != nullptr;
  Series inertia{"inertia", {}}, hydro{"hydro", {}}, thrust{"thrust", {}}, rudder{"rudder", {}},
      windt{"wind", {}}, restoring{"restoring", {}}, model{"model", {}},
      estimation{"estimation", {}}, total{"total", {}};
  const RigidBodyModel rb = rigid_body_model(told);
  const double t_ded = told.propulsion.thrust_deduction, y_shaft = told.propulsion.shaft_y;
  for (size_t d = 0; d < 3; ++d) {
    for (Series* s :
         {&inertia, &hydro, &thrust, &rudder, &windt, &restoring, &model, &estimation, &total})
      s->x[d].resize(n);
  }
  std::array<std::vector<double>, 3> ice_true, tr_hydro, tr_prop, tr_wind, tr_rest, tr_rudder;
  for (size_t d = 0; d < 3; ++d) {
    ice_true[d] = on_t(loads, load_column("ice", kDofs[d]));
    tr_hydro[d] = on_t(loads, load_column("hydro", kDofs[d]));
    tr_prop[d] = on_t(loads, load_column("prop", kDofs[d]));
    tr_wind[d] = on_t(loads, load_column("wind", kDofs[d]));
    tr_rest[d] = on_t(loads, load_column("restoring", kDofs[d]));
    tr_rudder[d] = b.rudder_split ? on_t(loads, rundir::truth_rudder_columns()[d])
                                  : std::vector<double>(n, 0.0);
  }
  const std::array<const char*, 3> ice_cols = {"ice_X", "ice_Y", "ice_N"};
  for (size_t i = 0; i < n; ++i) {
    // The told models on the truth's motion and the logged actuators and wind.
    const Vec3 v_b(m[u][i], m[v][i], m[w][i]), w_b(m[p][i], m[q][i], m[r][i]);
    const Vec6 inert = newton_inertia_load(rb, Vec3(m[ax][i], m[ay][i], m[az][i]),
                                           Vec3(m[alx][i], m[aly][i], m[alz][i]), v_b, w_b);
    const double phi = m[roll][i], theta = m[pitch][i];
    const double psi_dot = (m[q][i] * std::sin(phi) + m[r][i] * std::cos(phi)) / std::cos(theta);
    const Vec3 h = hydrodynamic_load(told, m[u][i], m[v][i], psi_dot);
    PropulsionState a;
    a.rpm = {act[0][i], act[1][i]};
    a.pd = {act[2][i], act[3][i]};
    a.rudder = {act[4][i] * kDegToRad, act[5][i] * kDegToRad};
    const PropulsionLoad pl = propulsion_load(told, BSeries::standard(), a, m[u][i]);
    const double Tp = pl.unit[0].thrust, Ts = pl.unit[1].thrust;
    const Vec3 th((1.0 - t_ded) * (Tp + Ts), 0.0, y_shaft * (Tp - Ts));
    const Vec3 ru = pl.tau - th;
    const Vec3 wl = wind_load(told, wind_speed[i], wind_angle[i] * kDegToRad);
    const std::array<double, 3> told_inertia = {inert[0], inert[1], inert[5]};
    for (size_t d = 0; d < 3; ++d) {
      // The truth's inertia is its Newton's law: ice + every other load.
      const double true_inertia =
          ice_true[d][i] + tr_hydro[d][i] + tr_prop[d][i] + tr_wind[d][i] + tr_rest[d][i];
      const double true_thrust = tr_prop[d][i] - tr_rudder[d][i];
      inertia.x[d][i] = told_inertia[d] - true_inertia;
      hydro.x[d][i] = -(h[d] - tr_hydro[d][i]);
      thrust.x[d][i] = -(th[d] - true_thrust);
      rudder.x[d][i] = -(ru[d] - tr_rudder[d][i]);
      windt.x[d][i] = -(wl[d] - tr_wind[d][i]);
      restoring.x[d][i] = tr_rest[d][i];  // the told model has none in X, Y, N
      model.x[d][i] = inertia.x[d][i] + hydro.x[d][i] + thrust.x[d][i] + rudder.x[d][i] +
                      windt.x[d][i] + restoring.x[d][i];
      total.x[d][i] = est.at(ice_cols[d])[i] - ice_true[d][i];
      estimation.x[d][i] = total.x[d][i] - model.x[d][i];
    }
  }
  const double fs_hz = (static_cast<double>(n) - 1.0) / (t.back() - t.front());
  const size_t from =
      static_cast<size_t>(std::lower_bound(t.begin(), t.end(), t.front() + skip) - t.begin());
  if (from + 10 >= n) {
    throw InputError(fmt::format("{}: the log is shorter than the scoring skip of {} s",
                                 estimate_csv.string(), skip));
  }
  for (const Series* s :
       {&inertia, &hydro, &thrust, &rudder, &windt, &restoring, &model, &estimation, &total})
    b.terms.push_back(summarise(*s, from, fs_hz, cutoff_hz));
  return b;
}

std::string format_budget(const ErrorBudget& b) {
  std::string s = fmt::format(
      "error budget: contributions to the ice-load error (estimate − truth), after {} s; mean "
      "and RMS below {} Hz\n{:<11} {:>10} {:>10} | {:>10} {:>10} | {:>11} {:>11}\n",
      b.skip, b.cutoff_hz, "term", "X mean kN", "X rms", "Y mean kN", "Y rms", "N mean kNm",
      "N rms");
  for (const BudgetTerm& t : b.terms) {
    if (t.name == "model" || t.name == "total") s += std::string(80, '-') + "\n";
    s += fmt::format("{:<11} {:>10.1f} {:>10.1f} | {:>10.1f} {:>10.1f} | {:>11.1f} {:>11.1f}\n",
                     t.name, t.mean[0] / 1e3, t.rms[0] / 1e3, t.mean[1] / 1e3, t.rms[1] / 1e3,
                     t.mean[2] / 1e3, t.rms[2] / 1e3);
  }
  if (!b.rudder_split) s += "(the truth does not log its rudders apart: rudder is in thrust)\n";
  return s;
}

}  // namespace iceload::scenarios
