// The ice load as a state (the aided pipeline, step 3): per DoF a second-order process — the
// load τ and its rate τ̇, with τ̇ a random walk (an integrated random walk: d/dt (τ, τ̇) = (τ̇, w),
// w white of density q) — measured by the Newton residual r = M ν̇ + C(ν) ν − τ_prop − τ_hydro −
// τ_wind − τ_restoring of each IMU epoch with white noise of variance σ_r² (from the virtual
// accelerometer's noise). The process noise follows from a bandwidth: q = (2π f_c)² σ_r² Δt, so
// the filter's steady-state cut-off is ≈ f_c whatever the DoF's units.
//
// A Kalman filter runs causally; with history kept, a Rauch–Tung–Striebel pass gives the smoothed
// load over a whole log (zero lag). The DoFs are filtered independently (the residual noise's
// cross-correlations between DoFs are left out).
//
// Numerical health (health.hpp): a DoF's update whose innovation variance S = P₀₀ + σ_r² is not
// positive and finite is skipped (its prediction stands, the covariance is the predicted one) and
// counted; the RTS pass uses gain zero where the predicted 2 × 2 covariance is not positive
// definite (the row keeps its filtered value).
#pragma once

#include <array>

#include "iceload/estimator/geometry.hpp"
#include "iceload/estimator/spool.hpp"

namespace iceload {

class LoadFilter {
 public:
  struct DofState {
    Vec2 x = Vec2::Zero();                            // τ, τ̇
    Eigen::Matrix2d P = Eigen::Matrix2d::Identity();  // covariance
  };
  struct Smoothed {
    Vec6 load = Vec6::Zero();
    Vec6 sigma = Vec6::Zero();         // standard deviation of the smoothed load (white part)
    Vec6 causal_sigma = Vec6::Zero();  // the causal filter's, at the same epoch
    bool fallback = false;             // some DoF's gain was zero here (P_p not invertible)
  };

  LoadFilter(double bandwidth_hz, const std::array<bool, 6>& dofs)
      : f_c_(bandwidth_hz), dofs_(dofs) {}

  // Record every epoch for the smoother (1 + 6 doubles per epoch and estimated DoF, spooled to
  // disk: memory stays flat).
  void keep_history(bool keep) { keep_history_ = keep; }

  // One epoch dt after the last: residual r and its white-noise variance per DoF. Returns the
  // normalised innovation squared summed over the DoFs (its dof count is the number of DoFs).
  double update(double dt, const Vec6& residual, const Vec6& variance);

  Vec6 load() const;
  Vec6 sigma() const;  // standard deviation of the causal estimate (white part)
  bool initialized() const { return initialized_; }
  long epochs() const { return epochs_; }
  // DoF updates skipped because S was not positive and finite.
  long factorisation_failures() const { return failures_; }

  // The RTS pass over the kept history, indexed oldest first (one entry per update()).
  ReversedSpool<Smoothed> smooth() const;

 private:
  struct Record {  // one DoF at one epoch: filtered state and the process noise that led to it
    double x0, x1, p00, p01, p11, q;
  };
  double f_c_;
  std::array<bool, 6> dofs_;
  bool keep_history_ = false, initialized_ = false;
  long epochs_ = 0, failures_ = 0;
  std::array<DofState, 6> s_;
  Spool<double> dt_history_;
  Spool<Record> history_;  // epoch-major, estimated DoFs only
};

}  // namespace iceload
