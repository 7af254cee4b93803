#include "iceload/estimator/load_filter.hpp"

#include <algorithm>
#include <cmath>

namespace iceload {
namespace {

// Integrated random walk over dt: Φ and the process noise of jerk density q.
Eigen::Matrix2d transition(double dt) {
  Eigen::Matrix2d Phi;
  Phi << 1.0, dt, 0.0, 1.0;
  return Phi;
}
Eigen::Matrix2d process_noise(double dt, double q) {
  Eigen::Matrix2d Q;
  Q << q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt * dt / 2.0, q * dt;
  return Q;
}

}  // namespace

double LoadFilter::update(double dt, const Vec6& r, const Vec6& var) {
  const double wc = 2.0 * kPi * f_c_;
  double nis = 0.0;
  if (keep_history_) dt_history_.push_back(dt);
  for (int i = 0; i < 6; ++i) {
    if (!dofs_[i]) continue;
    DofState& s = s_[i];
    double q = 0.0;
    if (!initialized_) {
      // Start at the first residual; its rate unknown on the scale of the bandwidth.
      s.x = Vec2(r(i), 0.0);
      s.P << var(i), 0.0, 0.0, var(i) * wc * wc;
    } else {
      // Prediction, then the scalar update with the residual.
      q = wc * wc * wc * wc * var(i) * dt;
      const Eigen::Matrix2d Phi = transition(dt);
      s.x = Phi * s.x;
      s.P = Phi * s.P * Phi.transpose() + process_noise(dt, q);
      const double S = s.P(0, 0) + var(i);
      if (!(S > 0.0 && std::isfinite(S))) {  // the scalar "factorisation" failed: no update
        ++failures_;
        if (keep_history_) history_.push_back({s.x(0), s.x(1), s.P(0, 0), s.P(0, 1), s.P(1, 1), q});
        continue;
      }
      const double innovation = r(i) - s.x(0);
      nis += innovation * innovation / S;
      const Vec2 K = s.P.col(0) / S;
      s.x += K * innovation;
      s.P -= K * s.P.row(0);
      s.P = (0.5 * (s.P + s.P.transpose())).eval();
    }
    if (keep_history_) history_.push_back({s.x(0), s.x(1), s.P(0, 0), s.P(0, 1), s.P(1, 1), q});
  }
  initialized_ = true;
  ++epochs_;
  return nis;
}

Vec6 LoadFilter::load() const {
  Vec6 v = Vec6::Constant(std::nan(""));
  for (int i = 0; i < 6; ++i)
    if (dofs_[i]) v(i) = s_[i].x(0);
  return v;
}

Vec6 LoadFilter::sigma() const {
  Vec6 v = Vec6::Constant(std::nan(""));
  for (int i = 0; i < 6; ++i)
    if (dofs_[i]) v(i) = std::sqrt(s_[i].P(0, 0));
  return v;
}

ReversedSpool<LoadFilter::Smoothed> LoadFilter::smooth() const {
  const size_t n = dt_history_.size();
  ReversedSpool<Smoothed> out;
  if (n == 0) return out;
  std::array<int, 6> column{};  // index among the estimated DoFs (−1: not estimated)
  int m = 0;
  for (int i = 0; i < 6; ++i)
    column[i] = dofs_[i] ? m++ : -1;
  auto filtered = [&](size_t k, int j) {
    const Record& r = history_[k * m + j];
    DofState s;
    s.x = Vec2(r.x0, r.x1);
    s.P << r.p00, r.p01, r.p01, r.p11;
    return s;
  };
  // Backward, newest epoch first: x_s(k) = x_f(k) + C (x_s(k+1) − x_p(k+1)),
  // C = P_f(k) Φᵀ P_p(k+1)⁻¹, every DoF on its own.
  std::array<DofState, 6> next;
  Smoothed row;
  for (int i = 0; i < 6; ++i) {
    if (column[i] < 0) {
      row.load(i) = row.sigma(i) = row.causal_sigma(i) = std::nan("");
      continue;
    }
    next[i] = filtered(n - 1, column[i]);
    row.load(i) = next[i].x(0);
    row.sigma(i) = std::sqrt(next[i].P(0, 0));
    row.causal_sigma(i) = std::sqrt(next[i].P(0, 0));
  }
  out.push_front(row);
  for (size_t k = n - 1; k-- > 0;) {
    row.fallback = false;
    const double dt = dt_history_[k + 1];
    for (int i = 0; i < 6; ++i) {
      const int j = column[i];
      if (j < 0) continue;
      const DofState f = filtered(k, j);
      row.causal_sigma(i) = std::sqrt(f.P(0, 0));
      const double q = history_[(k + 1) * m + j].q;
      const Eigen::Matrix2d Phi = transition(dt);
      const Vec2 x_p = Phi * f.x;
      const Eigen::Matrix2d P_p = Phi * f.P * Phi.transpose() + process_noise(dt, q);
      DofState s = f;  // gain zero where P_p is not positive definite
      if (!(P_p(0, 0) > 0.0 && P_p.determinant() > 0.0 && P_p.allFinite())) {
        row.fallback = true;
      } else {
        const Eigen::Matrix2d C = f.P * Phi.transpose() * P_p.inverse();
        s.x = f.x + C * (next[i].x - x_p);
        s.P = f.P + C * (next[i].P - P_p) * C.transpose();
      }
      row.load(i) = s.x(0);
      row.sigma(i) = std::sqrt(std::max(0.0, s.P(0, 0)));
      next[i] = s;
    }
    out.push_front(row);
  }
  return out;
}

}  // namespace iceload
