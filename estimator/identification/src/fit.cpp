// The open-water fit (docs/identification.md, "The fit"): Ceres least squares of
//   inertia − wind − prop(θ) − hydro(θ) = 0   in X, Y and N, at 1 Hz in the ice-free windows,
// every residual over its DoF's scatter; the covariance from Ceres, inflated for the serial
// correlation of the residuals; parameters the data do not determine held at their told value.
#include <ceres/ceres.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/load_models.hpp"
#include "iceload/estimator/lowpass.hpp"
#include "iceload/estimator/model_parameters.hpp"
#include "iceload/identification/identify.hpp"

namespace iceload::identification {

namespace {

// One fit sample: the motion and propulsion state, and the measured inertia − wind (X, Y, N).
struct Sample {
  double t = 0.0;
  long segment = 0;  // consecutive samples of one window and one log share it
  double u = 0.0, v = 0.0, psi_dot = 0.0;
  PropulsionState state;
  Vec3 measured = Vec3::Zero();
  Vec3 told_model = Vec3::Zero();  // told prop + hydro
  Vec3 weight = Vec3::Ones();      // Huber weights of the final pass (IRLS), per DoF
};

// The fit's coordinates θ: zero at the told model, one prior σ per unit. A time constant T is
// fitted through its damping x = T_told / T (linear in the loads), x = 1 + θ · prior.
struct Coordinates {
  std::vector<ModelParameterInfo> info;
  std::vector<double> told;

  bool inverse(size_t k) const { return info[k].key.find("time_constant") != std::string::npos; }
  // One unit of θ: the prior σ (of x for a time constant, else of the value).
  double scale(size_t k) const { return info[k].prior_sigma; }
  // One unit of θ in the value's own units (not for a time constant): a relative prior at the
  // told value, or the absolute one where the told value is 0.
  double unit(size_t k) const {
    const double rel = scale(k) * std::abs(told[k]);
    return info[k].prior_relative && rel > 0.0 ? rel : scale(k);
  }
  double value(size_t k, double theta) const {
    if (inverse(k)) {
      const double x = std::max(1.0 + theta * scale(k), told[k] / info[k].max);
      return std::clamp(told[k] / x, info[k].min, info[k].max);
    }
    return told[k] + theta * unit(k);
  }
  // d value / d θ at θ (for σ in vessel.toml units).
  double slope(size_t k, double theta) const {
    const double h = 1e-6;
    return (value(k, theta + h) - value(k, theta - h)) / (2.0 * h);
  }
  std::pair<double, double> bounds(size_t k) const {
    if (inverse(k)) return {(told[k] / info[k].max - 1.0) / scale(k), 1e3};
    return {(info[k].min - told[k]) / unit(k), (info[k].max - told[k]) / unit(k)};
  }
  void apply(VesselParams& v, const double* theta) const {
    for (size_t k = 0; k < info.size(); ++k)
      model_parameter(v, info[k].key) = value(k, theta[k]);
  }
};

Vec3 model_load(const VesselParams& v, const Sample& s) {
  const Vec3 prop = propulsion_load(v, BSeries::standard(), s.state, s.u).tau;
  return prop + hydrodynamic_load(v, s.u, s.v, s.psi_dot);
}

// The residual of one sample in X, Y and N, each over its DoF's scatter times the square root
// of its serial-correlation inflation.
struct SampleResidual {
  const Coordinates* coords;
  const Sample* sample;
  Vec3 inv_sigma;
  mutable VesselParams vessel;  // the told model, its fitted fields overwritten per call
  bool operator()(double const* const* theta, double* r) const {
    coords->apply(vessel, theta[0]);
    const Vec3 e = (sample->measured - model_load(vessel, *sample))
                       .cwiseProduct(inv_sigma)
                       .cwiseProduct(sample->weight.cwiseSqrt());
    for (int k = 0; k < 3; ++k)
      r[k] = e(k);
    return std::isfinite(e.sum());
  }
};

Vec3 robust_sigma(const std::vector<Sample>& samples, const VesselParams& model) {
  std::array<std::vector<double>, 3> a;
  for (const Sample& s : samples) {
    const Vec3 e = s.measured - model_load(model, s);
    for (int k = 0; k < 3; ++k)
      a[static_cast<size_t>(k)].push_back(std::abs(e(k)));
  }
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    std::vector<double>& v = a[static_cast<size_t>(k)];
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    out(k) = 1.4826 * v[v.size() / 2];
  }
  return out;
}

struct PriorResidual {
  int n;
  bool operator()(double const* const* theta, double* r) const {
    for (int k = 0; k < n; ++k)
      r[k] = theta[0][k];
    return true;
  }
};

struct FitResult {
  std::vector<double> theta;
  Eigen::MatrixXd covariance;   // of θ
  Eigen::MatrixXd information;  // JᵀJ of θ (scaled residuals)
  Vec3 rms = Vec3::Zero();
  bool covariance_ok = false;
};

FitResult fit(const std::vector<Sample>& samples, const Coordinates& coords,
              const VesselParams& told, const Vec3& sigma, double huber, const Vec3& inflation) {
  const size_t n = coords.info.size();
  FitResult out;
  out.theta.assign(n, 0.0);
  ceres::Problem problem;
  VesselParams model = told;
  model.imus.clear();
  // Each DoF's weight divided by its serial-correlation inflation; with `huber` > 0 a sample
  // whose residual norm exceeds it weighs as an outlier (Huber's loss, the first pass).
  const Vec3 inv_sigma = sigma.cwiseProduct(inflation.cwiseSqrt()).cwiseInverse();
  for (const Sample& s : samples) {
    auto* cost = new ceres::DynamicNumericDiffCostFunction<SampleResidual, ceres::CENTRAL>(
        new SampleResidual{&coords, &s, inv_sigma, model});
    cost->AddParameterBlock(static_cast<int>(n));
    cost->SetNumResiduals(3);
    problem.AddResidualBlock(cost, huber > 0.0 ? new ceres::HuberLoss(huber) : nullptr,
                             out.theta.data());
  }
  // The told-model prior: θ ~ N(0, 1) in every coordinate (model_parameters.hpp).
  auto* prior = new ceres::DynamicNumericDiffCostFunction<PriorResidual, ceres::CENTRAL>(
      new PriorResidual{static_cast<int>(n)});
  prior->AddParameterBlock(static_cast<int>(n));
  prior->SetNumResiduals(static_cast<int>(n));
  problem.AddResidualBlock(prior, nullptr, out.theta.data());
  for (size_t k = 0; k < n; ++k) {
    const auto [lo, hi] = coords.bounds(k);
    problem.SetParameterLowerBound(out.theta.data(), static_cast<int>(k), lo);
    problem.SetParameterUpperBound(out.theta.data(), static_cast<int>(k), hi);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-10;
  options.parameter_tolerance = 1e-10;
  options.num_threads = 1;  // deterministic
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  // Robust scatter per DoF, in newtons: 1.4826 × the median absolute residual.
  VesselParams fitted = told;
  coords.apply(fitted, out.theta.data());
  out.rms = robust_sigma(samples, fitted);

  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::DENSE_SVD;
  copt.null_space_rank = -1;
  copt.min_reciprocal_condition_number = 1e-12;
  ceres::Covariance covariance(copt);
  std::vector<std::pair<const double*, const double*>> blocks = {
      {out.theta.data(), out.theta.data()}};
  out.covariance =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  if (covariance.Compute(blocks, &problem)) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(n, n);
    covariance.GetCovarianceBlock(out.theta.data(), out.theta.data(), c.data());
    out.covariance = c;
    out.covariance_ok = true;
  }
  // The information matrix, for what the data determine.
  ceres::CRSMatrix J;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &J);
  Eigen::MatrixXd Jd = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int i = 0; i < J.num_rows; ++i)
    for (int p = J.rows[static_cast<size_t>(i)]; p < J.rows[static_cast<size_t>(i) + 1]; ++p)
      Jd(i, J.cols[static_cast<size_t>(p)]) = J.values[static_cast<size_t>(p)];
  out.information = Jd.transpose() * Jd;
  return out;
}

// Lag-1 autocorrelation of the residuals of consecutive samples (per window), over all DoFs.
// The variance inflation of serially correlated residuals per DoF, Newey & West (1987):
// 1 + 2 Σ_{k=1..L} (1 − k/(L+1)) ρ_k, with ρ_k the autocorrelation at lag k among samples of
// one segment (one window of one log, one sample interval apart), L = `max_lag` samples.
Vec3 serial_inflation(const std::vector<Sample>& samples, const VesselParams& model, double dt,
                      long max_lag) {
  std::vector<Vec3> e(samples.size());
  for (size_t i = 0; i < samples.size(); ++i)
    e[i] = samples[i].measured - model_load(model, samples[i]);
  Vec3 den = Vec3::Zero();
  for (const Vec3& x : e)
    den += x.cwiseAbs2();
  den = den.cwiseMax(1e-300);
  Vec3 sum = Vec3::Zero();
  for (long k = 1; k <= max_lag; ++k) {
    Vec3 num = Vec3::Zero();
    for (size_t i = static_cast<size_t>(k); i < samples.size(); ++i) {
      const Sample& a = samples[i];
      const Sample& b = samples[i - static_cast<size_t>(k)];
      if (a.segment == b.segment && std::abs(a.t - b.t - static_cast<double>(k) * dt) < 0.5 * dt)
        num += e[i].cwiseProduct(e[i - static_cast<size_t>(k)]);
    }
    sum +=
        (1.0 - static_cast<double>(k) / static_cast<double>(max_lag + 1)) * num.cwiseQuotient(den);
  }
  return (Vec3::Ones() + 2.0 * sum).cwiseMax(1.0);
}

}  // namespace

Identification identify(const std::vector<OpenWaterLog>& logs, const VesselParams& told,
                        const IdentifyOptions& o) {
  Identification id;
  // Windows: given or detected; samples at 1 Hz of the low-passed series inside them.
  std::vector<Sample> samples;
  long segment = 0;
  double usable_seconds = 0.0;
  for (const OpenWaterLog& log : logs) {
    std::vector<Window> windows = o.windows;
    if (windows.empty()) windows = detect_ice_free(log, o.ice_free).windows;
    const size_t n = log.size();
    auto lp = [&](auto get) {
      std::vector<double> x(n);
      for (size_t i = 0; i < n; ++i)
        x[i] = get(i);
      return lowpass_zero_phase(x, o.lowpass_hz, log.rate);
    };
    std::array<std::vector<double>, 3> meas, u_v_r;
    for (int k = 0; k < 3; ++k)
      meas[static_cast<size_t>(k)] =
          lp([&](size_t i) { return log.inertia[i](k) - log.wind[i](k); });
    u_v_r[0] = lp([&](size_t i) { return log.v_b[i].x(); });
    u_v_r[1] = lp([&](size_t i) { return log.v_b[i].y(); });
    u_v_r[2] = lp([&](size_t i) { return log.psi_dot[i]; });
    std::array<std::vector<double>, 6> prop;
    for (int k = 0; k < 2; ++k) {
      prop[static_cast<size_t>(k)] =
          lp([&](size_t i) { return log.propulsion[i].rpm[static_cast<size_t>(k)]; });
      prop[static_cast<size_t>(2 + k)] =
          lp([&](size_t i) { return log.propulsion[i].pd[static_cast<size_t>(k)]; });
      prop[static_cast<size_t>(4 + k)] =
          lp([&](size_t i) { return log.propulsion[i].rudder[static_cast<size_t>(k)]; });
    }
    const long step = std::max(1L, std::lround(log.rate / o.sample_rate));
    // Times with a reversed pitch or rpm on either shaft (raw, not low-passed).
    std::vector<double> astern_t;
    for (size_t i = 0; i < n; ++i) {
      const PropulsionState& p = log.propulsion[i];
      if (p.pd[0] < 0.0 || p.pd[1] < 0.0 || p.rpm[0] < 0.0 || p.rpm[1] < 0.0)
        astern_t.push_back(log.t[i]);
    }
    auto near_astern = [&](double t) {
      const auto it = std::lower_bound(astern_t.begin(), astern_t.end(), t - o.astern_margin);
      return it != astern_t.end() && *it <= t + o.astern_margin;
    };
    for (const Window& w : windows) {
      const double a = std::max(w.from + o.edge_margin, log.t.front() + o.ice_free.settle);
      const double b = w.to - o.edge_margin;
      if (b <= a) continue;
      id.windows.emplace_back(log.source, w);
      usable_seconds += b - a;
      ++segment;
      const size_t i0 =
          static_cast<size_t>(std::lower_bound(log.t.begin(), log.t.end(), a) - log.t.begin());
      for (size_t i = i0; i < n && log.t[i] <= b; i += static_cast<size_t>(step)) {
        if (o.ahead_only && near_astern(log.t[i])) continue;
        Sample s;
        s.t = log.t[i];
        s.segment = segment;
        s.u = u_v_r[0][i], s.v = u_v_r[1][i], s.psi_dot = u_v_r[2][i];
        for (size_t k = 0; k < 2; ++k) {
          s.state.rpm[k] = prop[k][i];
          s.state.pd[k] = prop[2 + k][i];
          s.state.rudder[k] = prop[4 + k][i];
        }
        s.measured = Vec3(meas[0][i], meas[1][i], meas[2][i]);
        s.told_model = model_load(told, s);
        samples.push_back(s);
      }
    }
  }
  id.seconds = usable_seconds;
  if (samples.empty())
    throw InputError("identify: no open water found in the logs (no ice-free window of at least " +
                     fmt::format("{:g} s; give windows with --from/--to)",
                                 o.ice_free.min_length + 2.0 * o.edge_margin));
  if (usable_seconds < o.min_open_water)
    throw InputError(fmt::format(
        "identify: {:.0f} s of open water found, at least {:g} s are needed (windows: {})",
        usable_seconds, o.min_open_water, id.windows.size()));
  double u_max = 0.0;
  for (const Sample& s : samples)
    u_max = std::max(u_max, std::abs(s.u));
  if (u_max < 1.0)
    throw InputError(
        fmt::format("identify: no excitation: the ship does not move ahead in the "
                    "open water (largest speed {:.2f} m/s, at least 1 m/s needed)",
                    u_max));

  // Which parameters: all of model_parameters() but those the user holds.
  Coordinates coords;
  for (const ModelParameterInfo& p : model_parameters()) {
    if (std::find(o.fixed.begin(), o.fixed.end(), p.key) != o.fixed.end()) {
      id.messages.push_back(fmt::format("{}: held at its told value (--fix)", p.key));
      continue;
    }
    coords.info.push_back(p);
    coords.told.push_back(model_parameter(told, p.key));
  }
  // The told model's residual scatter (weights of the first pass).
  Vec3 ss_told = Vec3::Zero();
  for (const Sample& s : samples)
    ss_told += (s.measured - s.told_model).cwiseAbs2();
  id.rms_told = (ss_told / static_cast<double>(samples.size())).cwiseSqrt();

  // Fit, hold the worst-determined parameter, refit, until every one left is determined.
  FitResult result;
  Vec3 sigma = robust_sigma(samples, told).cwiseMax(Vec3(1e3, 1e3, 1e4));
  for (;;) {
    // A first, robust fit (Huber's loss) for the scatter, its serial correlation and each
    // residual's Huber weight; then the weighted least squares with all three, whose covariance
    // is the reported one (iteratively reweighted least squares, one step).
    for (Sample& s : samples)
      s.weight = Vec3::Ones();
    result = fit(samples, coords, told, sigma, o.huber, Vec3::Ones());
    sigma = result.rms.cwiseMax(Vec3(1e2, 1e2, 1e3));
    VesselParams model = told;
    coords.apply(model, result.theta.data());
    id.variance_inflation = serial_inflation(samples, model, 1.0 / o.sample_rate,
                                             std::lround(o.correlation_time * o.sample_rate));
    for (Sample& s : samples) {
      const Vec3 z = (s.measured - model_load(model, s)).cwiseQuotient(sigma).cwiseAbs();
      for (int k = 0; k < 3; ++k)
        s.weight(k) = z(k) <= o.huber ? 1.0 : o.huber / z(k);
    }
    result = fit(samples, coords, told, sigma, 0.0, id.variance_inflation);
    // σ of each θ is in units of its prior σ.
    long worst = -1;
    double worst_score = 0.0;
    for (size_t k = 0; k < coords.info.size(); ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      const double sd = std::sqrt(std::max(0.0, result.covariance(kk, kk)));
      const double score = result.covariance_ok ? sd : 1e9;
      if (score > o.max_relative_sigma && score > worst_score) {
        worst = static_cast<long>(k);
        worst_score = score;
      }
    }
    if (worst < 0) break;
    const ModelParameterInfo& p = coords.info[static_cast<size_t>(worst)];
    id.messages.push_back(fmt::format(
        "{}: not determined by these data (posterior σ {:.2g} of its prior σ, more than {:g}): "
        "held at its told value {:g}",
        p.key, worst_score, o.max_relative_sigma, coords.told[static_cast<size_t>(worst)]));
    coords.info.erase(coords.info.begin() + worst);
    coords.told.erase(coords.told.begin() + worst);
    if (coords.info.empty()) break;
  }
  if (coords.info.empty())
    throw InputError(
        fmt::format("identify: no excitation: no parameter is determined by the open "
                    "water (the speed, thrust and heading hardly vary):\n  {}",
                    fmt::join(id.messages, "\n  ")));

  // The identified vessel and its covariance in vessel.toml units.
  id.vessel = told;
  coords.apply(id.vessel, result.theta.data());
  const auto m = static_cast<Eigen::Index>(coords.info.size());
  Eigen::VectorXd slope(m);
  for (Eigen::Index k = 0; k < m; ++k)
    slope(k) = coords.slope(static_cast<size_t>(k), result.theta[static_cast<size_t>(k)]);
  const Eigen::MatrixXd cov = slope.asDiagonal() * result.covariance * slope.asDiagonal();
  ModelUncertainty& mu = id.vessel.model_uncertainty;
  mu.present = true;
  mu.source = "identified";
  mu.names.clear();
  for (const ModelParameterInfo& p : coords.info)
    mu.names.emplace_back(p.key);
  mu.covariance = cov;
  id.fitted_keys = mu.names;
  const Eigen::VectorXd sd = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  id.correlation = cov;
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j)
      id.correlation(i, j) = sd(i) > 0 && sd(j) > 0 ? cov(i, j) / (sd(i) * sd(j)) : 0.0;
  for (const ModelParameterInfo& p : model_parameters()) {
    FittedParameter f;
    f.key = p.key;
    f.told = model_parameter(told, p.key);
    f.value = model_parameter(id.vessel, p.key);
    const auto it = std::find(mu.names.begin(), mu.names.end(), std::string(p.key));
    f.fitted = it != mu.names.end();
    if (f.fitted) f.sigma = sd(it - mu.names.begin());
    id.parameters.push_back(f);
  }
  // What the data determine: eigen-directions of the information in prior units.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(result.information);
  for (Eigen::Index k = m - 1; k >= 0; --k) {
    Identification::Combination c;
    const double lambda = std::max(eig.eigenvalues()(k), 1e-300);
    c.sigma_prior_units = 1.0 / std::sqrt(lambda);
    for (Eigen::Index j = 0; j < m; ++j)
      if (std::abs(eig.eigenvectors()(j, k)) >= 0.1)
        c.weights.emplace_back(mu.names[static_cast<size_t>(j)], eig.eigenvectors()(j, k));
    id.combinations.push_back(c);
  }
  // Residual RMS of the fit, in newtons.
  Vec3 ss = Vec3::Zero();
  for (const Sample& s : samples)
    ss += (s.measured - model_load(id.vessel, s)).cwiseAbs2();
  id.rms_fitted = (ss / static_cast<double>(samples.size())).cwiseSqrt();

  // The surge balance per 0.5 m/s of speed.
  std::map<long, std::vector<const Sample*>> bins;
  for (const Sample& s : samples)
    bins[std::lround(s.u / 0.5)].push_back(&s);
  for (const auto& entry : bins) {
    // named, not a structured binding: clang 14 cannot capture one in the lambda below
    const auto bin = entry.first;
    const auto& members = entry.second;
    const double secs = static_cast<double>(members.size()) / o.sample_rate;
    if (secs < 20.0) continue;
    SurgeBalance b;
    b.speed = 0.5 * static_cast<double>(bin);
    b.seconds = secs;
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(m);
    std::vector<double> theta = result.theta;
    auto mean_net = [&](const std::vector<double>& th) {
      VesselParams v = told;
      coords.apply(v, th.data());
      double sum = 0.0;
      for (const Sample* s : members)
        sum += model_load(v, *s).x();
      return sum / static_cast<double>(members.size());
    };
    b.fitted_net = mean_net(theta);
    for (const Sample* s : members) {
      b.told_net += s->told_model.x() / static_cast<double>(members.size());
      b.thrust += (propulsion_load(id.vessel, BSeries::standard(), s->state, s->u).tau.x()) /
                  static_cast<double>(members.size());
    }
    for (Eigen::Index k = 0; k < m; ++k) {
      std::vector<double> tp = theta, tm = theta;
      tp[static_cast<size_t>(k)] += 1e-4;
      tm[static_cast<size_t>(k)] -= 1e-4;
      grad(k) = (mean_net(tp) - mean_net(tm)) / 2e-4;
    }
    b.sigma = std::sqrt(std::max(0.0, grad.dot(result.covariance * grad)));
    id.surge.push_back(b);
  }
  return id;
}

}  // namespace iceload::identification
