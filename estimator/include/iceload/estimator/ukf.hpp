// Unscented Kalman filter with additive noise (Julier & Uhlmann 2004; scaled sigma points of
// van der Merwe), fixed-size throughout: no heap allocation in predict() or update().
// Every Cholesky factorisation is checked (health.hpp): a step whose factorisation fails returns
// before it changes anything — the state and the covariance stay those before the step (the last
// good ones) — and counts one failure; updates then return NaN for the NIS.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

namespace iceload {

struct UkfWeights {
  double alpha = 1.0;  // spread of the sigma points; 1 keeps every weight non-negative
  double beta = 2.0;   // prior knowledge of the distribution (2 is optimal for a Gaussian)
  double kappa = 0.0;
};

template <int NX>
class Ukf {
 public:
  using State = Eigen::Matrix<double, NX, 1>;
  using Cov = Eigen::Matrix<double, NX, NX>;
  static constexpr int kSigma = 2 * NX + 1;
  using Sigmas = Eigen::Matrix<double, NX, kSigma>;

  explicit Ukf(UkfWeights w = {}) {
    lambda_ = w.alpha * w.alpha * (NX + w.kappa) - NX;
    wm0_ = lambda_ / (NX + lambda_);
    wc0_ = wm0_ + (1.0 - w.alpha * w.alpha + w.beta);
    wi_ = 0.5 / (NX + lambda_);
  }

  void reset(const State& x, const Cov& P) {
    x_ = x;
    P_ = P;
  }
  const State& x() const { return x_; }
  const Cov& P() const { return P_; }
  State& x() { return x_; }
  // Steps skipped so far because a factorisation failed.
  long factorisation_failures() const { return failures_; }

  // Propagates every sigma point through `f(const State&) -> State` and adds Q.
  template <typename F>
  void predict(F&& f, const Cov& Q) {
    if (!sigma_points(X_)) return;
    for (int i = 0; i < kSigma; ++i)
      X_.col(i) = f(State(X_.col(i)));
    x_ = wm0_ * X_.col(0);
    for (int i = 1; i < kSigma; ++i)
      x_ += wi_ * X_.col(i);
    // P = Σ w_i d_i d_iᵀ + Q as one product D W Dᵀ.
    Sigmas D = X_.colwise() - x_;
    Sigmas DW = D * wi_;
    DW.col(0) = D.col(0) * wc0_;
    P_ = DW.lazyProduct(D.transpose()) + Q;
    symmetrize();
  }

  // The unscented prediction of predict() for a model of the form f(x) = A x + E h(x_a): h
  // depends only on the first NA states x_a and adds to the first NH rows (E = [I; 0]), the rest
  // of the model is linear. Identical to predict(f, Q) in exact arithmetic, at a fraction of the
  // cost: the Cholesky factor L of (n+λ)P is lower triangular, so the sigma points x̄ ± L_j for
  // j ≥ NA leave x_a at its mean, share h(x̄_a), and cancel in ± pairs in the cross-covariance.
  // With h̄ the weighted mean of h over the sigma points,
  //   x̄′ = A x̄ + E h̄,   P′ = A P Aᵀ + A C Eᵀ + E Cᵀ Aᵀ + E H Eᵀ + Q,
  //   C = w Σ_{j<NA} L_j (h(x̄_a + L_aj) − h(x̄_a − L_aj)),   H = Σ_i w_i (h_i − h̄)(h_i − h̄)ᵀ,
  // and only the first NA columns of L are needed: [L_aa; P_ba L_aaᵀ⁻¹] (block Cholesky).
  // `apply_A(x)` and `apply_A_both(P)` (P ← A P Aᵀ) apply the linear part in place.
  template <int NA, int NH, typename Hfun, typename ApplyA, typename ApplyABoth>
  void predict_separable(Hfun&& h, ApplyA&& apply_A, ApplyABoth&& apply_A_both, const Cov& Q) {
    using VecA = Eigen::Matrix<double, NA, 1>;
    using VecH = Eigen::Matrix<double, NH, 1>;
    constexpr int NB = NX - NA;
    const double scale = NX + lambda_;
    // First NA columns of chol(scale · P).
    const Eigen::LLT<Eigen::Matrix<double, NA, NA>> llt_aa(scale *
                                                           P_.template topLeftCorner<NA, NA>());
    if (!succeeded(llt_aa)) return;
    Eigen::Matrix<double, NX, NA> L;
    L.template topRows<NA>() = llt_aa.matrixL();
    L.template bottomRows<NB>() = llt_aa.matrixU().template solve<Eigen::OnTheRight>(
        scale * P_.template bottomLeftCorner<NB, NA>());
    const VecA xa = x_.template head<NA>();
    const VecH h0 = h(xa);
    std::array<VecH, NA> hp, hm;
    VecH h_sum = static_cast<double>(2 * NB) * h0;
    for (int j = 0; j < NA; ++j) {
      hp[j] = h(VecA(xa + L.template block<NA, 1>(0, j)));
      hm[j] = h(VecA(xa - L.template block<NA, 1>(0, j)));
      h_sum += hp[j] + hm[j];
    }
    const VecH h_mean = wm0_ * h0 + wi_ * h_sum;
    Eigen::Matrix<double, NX, NH> C = Eigen::Matrix<double, NX, NH>::Zero();
    Eigen::Matrix<double, NH, NH> H =
        (wc0_ + 2.0 * NB * wi_) * (h0 - h_mean) * (h0 - h_mean).transpose();
    for (int j = 0; j < NA; ++j) {
      C.noalias() += wi_ * L.col(j) * (hp[j] - hm[j]).transpose();
      H.noalias() += wi_ * ((hp[j] - h_mean) * (hp[j] - h_mean).transpose() +
                            (hm[j] - h_mean) * (hm[j] - h_mean).transpose());
    }
    // A C: apply A to each column of C.
    for (int c = 0; c < NH; ++c) {
      State col = C.col(c);
      apply_A(col);
      C.col(c) = col;
    }
    apply_A(x_);
    x_.template head<NH>() += h_mean;
    apply_A_both(P_);
    P_.template leftCols<NH>() += C;
    P_.template topRows<NH>() += C.transpose();
    P_.template topLeftCorner<NH, NH>() += H;
    P_ += Q;
    symmetrize();
  }

  // For a linear model x ← F x the unscented transform is exact, so its result equals the
  // closed form F P Fᵀ + Q: used where a model is linear, at a fraction of the cost.
  void predict_linear(const Cov& F, const Cov& Q) {
    x_ = F.lazyProduct(x_);
    const Cov FP = F.lazyProduct(P_);  // small fixed sizes: coefficient-wise, no GEMM packing
    P_ = FP.lazyProduct(F.transpose()) + Q;
    symmetrize();
  }

  // Linear measurement z = H x + v: the unscented update is exact and equals the Kalman update.
  // `innovation` is z − H x̂ (wrapped by the caller where z is an angle). Returns NIS.
  template <int NZ>
  double update_linear(const Eigen::Matrix<double, NZ, NX>& H,
                       const Eigen::Matrix<double, NZ, 1>& innovation,
                       const Eigen::Matrix<double, NZ, NZ>& R,
                       double gate = std::numeric_limits<double>::infinity()) {
    const Eigen::Matrix<double, NX, NZ> PHt = P_.lazyProduct(H.transpose());
    return update_linear_from<NZ>(PHt, H.lazyProduct(PHt) + R, innovation, gate);
  }

  // The same update from P Hᵀ and S = H P Hᵀ + R (for callers that exploit the structure of H).
  // With S = L Lᵀ and W = P Hᵀ L⁻ᵀ: x ← x + W L⁻¹ ν, P ← P − W Wᵀ (= P − K S Kᵀ).
  template <int NZ>
  double update_linear_from(const Eigen::Matrix<double, NX, NZ>& PHt,
                            const Eigen::Matrix<double, NZ, NZ>& S,
                            const Eigen::Matrix<double, NZ, 1>& innovation,
                            double gate = std::numeric_limits<double>::infinity()) {
    const Eigen::LLT<Eigen::Matrix<double, NZ, NZ>> llt(S);
    if (!succeeded(llt)) return std::numeric_limits<double>::quiet_NaN();
    const Eigen::Matrix<double, NZ, 1> u = llt.matrixL().solve(innovation);
    if (!(u.squaredNorm() <= gate)) return u.squaredNorm();  // gated: not applied
    const Eigen::Matrix<double, NX, NZ> W =
        llt.matrixU().template solve<Eigen::OnTheRight>(PHt);  // PHt L⁻ᵀ
    x_ += W * u;
    P_.template selfadjointView<Eigen::Lower>().rankUpdate(W, -1.0);
    P_ = P_.template selfadjointView<Eigen::Lower>();  // mirror the lower triangle
    return u.squaredNorm();                            // NIS = νᵀ S⁻¹ ν
  }

  // Measurement update with `h(const State&) -> Vec<NZ>`; `residual(a, b)` gives a − b (wrap
  // angles there). Returns the normalised innovation squared (NIS); a NIS above `gate` (the
  // innovation gate) is returned without the update being applied.
  template <int NZ, typename H, typename Residual>
  double update(H&& h, const Eigen::Matrix<double, NZ, 1>& z,
                const Eigen::Matrix<double, NZ, NZ>& R, Residual&& residual,
                double gate = std::numeric_limits<double>::infinity()) {
    using VecZ = Eigen::Matrix<double, NZ, 1>;
    if (!sigma_points(X_)) return std::numeric_limits<double>::quiet_NaN();
    Eigen::Matrix<double, NZ, kSigma> Z;
    for (int i = 0; i < kSigma; ++i)
      Z.col(i) = h(State(X_.col(i)));
    // Mean of the predicted measurement, taken as a reference point plus weighted residuals so
    // that wrapped quantities average correctly.
    const VecZ z0 = Z.col(0);
    VecZ dz_mean = VecZ::Zero();
    for (int i = 1; i < kSigma; ++i)
      dz_mean += wi_ * residual(VecZ(Z.col(i)), z0);
    const VecZ z_hat = z0 + dz_mean;  // the weights sum to one
    Eigen::Matrix<double, NZ, NZ> S = R;
    Eigen::Matrix<double, NX, NZ> Pxz = Eigen::Matrix<double, NX, NZ>::Zero();
    for (int i = 0; i < kSigma; ++i) {
      const double w = i == 0 ? wc0_ : wi_;
      const VecZ dz = residual(VecZ(Z.col(i)), z_hat);
      const State dx = X_.col(i) - x_;
      S.noalias() += w * dz * dz.transpose();
      Pxz.noalias() += w * dx * dz.transpose();
    }
    const Eigen::LLT<Eigen::Matrix<double, NZ, NZ>> S_llt(S);
    if (!succeeded(S_llt)) return std::numeric_limits<double>::quiet_NaN();
    const VecZ nu = residual(z, z_hat);
    const double nis = nu.dot(S_llt.solve(nu));
    if (!(nis <= gate)) return nis;
    const Eigen::Matrix<double, NX, NZ> K = S_llt.solve(Pxz.transpose()).transpose();
    x_ += K * nu;
    P_ -= K * S * K.transpose();
    symmetrize();
    return nis;
  }

 private:
  // Fills X, or counts a failure and returns false (P not positive definite).
  bool sigma_points(Sigmas& X) {
    const Eigen::LLT<Cov> llt((NX + lambda_) * P_);
    if (!succeeded(llt)) return false;
    const Cov L = llt.matrixL();
    X.col(0) = x_;
    for (int i = 0; i < NX; ++i) {
      X.col(1 + i) = x_ + L.col(i);
      X.col(1 + NX + i) = x_ - L.col(i);
    }
    return true;
  }
  // Eigen's LLT reports a non-positive pivot (NumericalIssue) but lets a NaN through (NaN ≤ 0 is
  // false): the factor is checked for finiteness too.
  template <typename Llt>
  bool succeeded(const Llt& llt) {
    if (llt.info() == Eigen::Success && llt.matrixLLT().allFinite()) return true;
    ++failures_;
    return false;
  }
  void symmetrize() { P_ = 0.5 * (P_ + P_.transpose()).eval(); }

  State x_ = State::Zero();
  Cov P_ = Cov::Identity();
  Sigmas X_;
  double lambda_, wm0_, wc0_, wi_;
  long failures_ = 0;
};

}  // namespace iceload
