#include "iceload/design/prediction.hpp"

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "iceload/estimator/aided_ins.hpp"
#include "iceload/estimator/aided_pipeline.hpp"
#include "iceload/estimator/bseries.hpp"
#include "iceload/estimator/error.hpp"
#include "iceload/estimator/load_models.hpp"
#include "iceload/estimator/virtual_accelerometer.hpp"

namespace iceload::design {
namespace {

using cd = std::complex<double>;
using MatX = Eigen::MatrixXd;
using MatXc = Eigen::MatrixXcd;
using VecXc = Eigen::VectorXcd;
using Vec4c = Eigen::Matrix<cd, 4, 1>;
constexpr cd kI(0.0, 1.0);
constexpr int kFrequencies = 160;

// Steady-state gain of a continuous Kalman filter ẋ = F x + w (density Qc), z = H x + v
// (density Rc): the Riccati equation integrated to convergence with a small step, measurements
// taken at every step with R = Rc/dt (the continuous limit). Returns K = P Hᵀ Rc⁻¹.
MatX continuous_gain(const MatX& F, const MatX& Qc, const MatX& H, const MatX& Rc, double dt) {
  const int n = static_cast<int>(F.rows());
  const MatX Fdt = F * dt;
  const MatX Phi = MatX::Identity(n, n) + Fdt + 0.5 * Fdt * Fdt;
  const MatX Q = Qc * dt, R = Rc / dt;
  MatX P = MatX::Identity(n, n);
  for (int k = 0; k < 2000000; ++k) {
    MatX Pp = Phi * P * Phi.transpose() + Q;
    const MatX S = H * Pp * H.transpose() + R;
    const MatX K = S.ldlt().solve(H * Pp).transpose();
    MatX Pn = (MatX::Identity(n, n) - K * H) * Pp;
    Pn = 0.5 * (Pn + Pn.transpose());
    const double change = (Pn - P).norm() / std::max(Pn.norm(), 1e-300);
    P = Pn;
    if (change < 1e-12 && k > 100) break;
  }
  return P * H.transpose() * Rc.inverse();
}

// Zero-phase low-pass of the scoring (lowpass.hpp): a bilinear 2nd-order Butterworth run forward
// and backward, power gain (1 + (tan(πf/fs)/tan(πf_c/fs))⁴)⁻².
double band_power(double f, double cutoff, double fs) {
  if (!(cutoff < 0.5 * fs)) return 1.0;
  const double x = std::tan(kPi * std::min(f, 0.4999 * fs) / fs) / std::tan(kPi * cutoff / fs);
  const double h2 = 1.0 / (1.0 + x * x * x * x);
  return h2 * h2;
}

// Two-sided power spectral density (per Hz) of a first-order Gauss–Markov process of σ and τ
// plus a random walk of density N (the bias model of sensors.hpp).
double bias_power(const InertialNoise& g, double f) {
  const double w = 2.0 * kPi * f;
  double s = 0.0;
  if (g.bias_instability > 0.0 && g.bias_time > 0.0) {
    const double wt = w * g.bias_time;
    s += 2.0 * g.bias_instability * g.bias_instability * g.bias_time / (1.0 + wt * wt);
  }
  s += g.bias_random_walk * g.bias_random_walk / (w * w);
  return s;
}

// Central difference of a vector function in one scalar input.
template <typename F>
Vec4 derivative(F&& fn, double step) {
  return (fn(step) - fn(-step)) / (2.0 * step);
}

}  // namespace

std::vector<std::string> DesignModel::caveats() {
  return {
      "the load models' error (the told model against the real ship): a bias and a slowly "
      "varying error the sensors cannot show; `iceload identify` and the accuracy tables measure "
      "it",
      "the paper pipeline's attitude error from the ship's own accelerations (eqs. (16)–(17) read "
      "a sustained acceleration as tilt: 0.58° per 0.1 m/s², docs/accuracy.md)",
      "what the ship's motion does to the filters (observability of tilt and accelerometer bias "
      "in turns and rolling, the centripetal terms, the scale-factor and cross-axis errors that "
      "multiply the motion): the prediction linearises about a straight, level transit",
      "the IMUs' misalignment left after calibration, lever-arm survey error, quantisation",
      "the anemometer's and the propulsion sensors' noise (wind speed and angle, rpm, pitch, "
      "rudder), which enter the told wind and propulsion loads directly",
      "the causal load filter's lag on the true ice load (a signal error, not a sensor error)",
      "the discrete GNSS and gyrocompass updates are taken as continuous corrections of the same "
      "mean gain (the filters' bandwidths are well below the update rates)"};
}

DesignModel::DesignModel(const VesselParams& vessel, const SensorNoise& sensors,
                         const PipelineOptions& options, const OperatingPoint& point)
    : vessel_(vessel), sensors_(sensors), options_(options), point_(point) {
  if (!(point_.speed > 0.5 && point_.speed < 15.0))
    throw InputError(fmt::format("design: speed {} m/s outside 0.5–15 m/s", point_.speed));
  if (!(point_.window >= 10.0)) throw InputError("design: the window must be at least 10 s");
  if (!(sensors_.imu_rate > 2.0 * kBands.back()))
    throw InputError("design: the IMU rate must exceed twice the highest band (1 Hz)");
  build();
}

void DesignModel::build() {
  const double g = vessel_.env.gravity, u0 = point_.speed;
  const double fs = sensors_.imu_rate, dt_imu = 1.0 / fs;
  const AidedOptions& ao = options_.aided;

  // The pipeline at the operating point: wind, and the pitch that balances the told surge force.
  AidedPipeline pipeline(vessel_, options_);
  pipeline.on_wind(WindSample{0.0, point_.wind_speed, point_.wind_angle});
  const BSeries& bseries = BSeries::standard();
  auto surge_balance = [&](double pd) {
    PropulsionState s;
    s.rpm = {point_.shaft_rpm, point_.shaft_rpm};
    s.pd = {pd, pd};
    const Vec3 prop = propulsion_load(vessel_, bseries, s, u0).tau;
    const Vec3 hydro = hydrodynamic_load(vessel_, u0, 0.0, 0.0);
    const Vec3 wind = wind_load(vessel_, point_.wind_speed, point_.wind_angle);
    return prop.x() + hydro.x() + wind.x();
  };
  double lo = 0.05, hi = 2.0;
  if (surge_balance(lo) > 0.0 || surge_balance(hi) < 0.0)
    throw InputError(
        fmt::format("design: no propeller pitch at {} rpm holds {} m/s against the told resistance",
                    point_.shaft_rpm, u0));
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (surge_balance(mid) < 0.0 ? lo : hi) = mid;
  }
  PropulsionState cmd;
  cmd.rpm = {point_.shaft_rpm, point_.shaft_rpm};
  cmd.pd = {0.5 * (lo + hi), 0.5 * (lo + hi)};
  pipeline.on_propulsion(PropulsionSample{0.0, cmd});
  const std::array<bool, 6> dofs6 = pipeline.estimated_dofs();
  aided_dofs_ = {dofs6[0], dofs6[1], dofs6[3], dofs6[5]};
  alpha_bias_walk_ = ao.alpha_bias_walk;

  // The aided residual's sensitivities at the nominal state (level, heading north): to the INS
  // error state (the pipeline's own Jacobian) and directly to the measured a_b, α_b, ω_b.
  const Vec3 zero = Vec3::Zero(), v_b(u0, 0.0, 0.0);
  const Eigen::Matrix<double, 4, AidedIns::N> J =
      pipeline.residual_jacobian(zero, zero, v_b, zero, zero);
  Eigen::Matrix<double, 4, 3> D_a, D_alpha, D_omega;
  for (int j = 0; j < 3; ++j) {
    const Vec3 e = Vec3::Unit(j);
    D_a.col(j) = derivative(
        [&](double h) { return pipeline.motion_residual(h * e, zero, v_b, zero, zero); }, 1e-3);
    D_alpha.col(j) = derivative(
        [&](double h) { return pipeline.motion_residual(zero, h * e, v_b, zero, zero); }, 1e-5);
    D_omega.col(j) = derivative(
        [&](double h) { return pipeline.motion_residual(zero, zero, v_b, h * e, zero); }, 1e-5);
  }

  // The INS in steady state: the pipeline's own filter run noise-free along the nominal line
  // for `settle` seconds with its GNSS and gyrocompass updates; the covariance before an update
  // gives its discrete gain, and gain × rate the continuous-equivalent correction.
  AidedIns ins(ao.ins, g);
  const Mat3 R_nb = Mat3::Identity();
  const Vec3& l_gnss = vessel_.gnss.lever_arm_b;
  ins.initialize(0.0, R_nb, Vec3(u0, 0.0, 0.0), Vec3::Zero());
  const long steps = static_cast<long>(point_.settle * fs);
  const int per_gnss = std::max(1, static_cast<int>(std::lround(fs / sensors_.gnss_rate)));
  const int per_heading = std::max(1, static_cast<int>(std::lround(fs / sensors_.heading_rate)));
  using Cov = AidedIns::Cov;
  Cov P_gnss_pre = Cov::Zero(), P_gnss_post = Cov::Zero(), P_heading_pre = Cov::Zero();
  for (long k = 1; k <= steps; ++k) {
    ins.propagate(dt_imu, Vec3(0.0, 0.0, -g), Vec3::Zero());
    const bool gnss = k % per_gnss == 0, heading = k % per_heading == 0;
    if (gnss) {
      ins.flush_covariance();
      P_gnss_pre = ins.P();
      ins.update_gnss(ins.p_n() + ins.R_nb() * l_gnss, l_gnss);
      P_gnss_post = ins.P();
    }
    if (heading) {
      ins.flush_covariance();
      if (!gnss) P_heading_pre = ins.P();
      ins.update_heading(0.0);
    }
  }
  const auto H_g = AidedIns::gnss_jacobian(R_nb, l_gnss, 0.0);
  const auto H_h = AidedIns::heading_jacobian(R_nb);
  Mat3 Rg = Mat3::Zero();
  Rg.diagonal() << ao.ins.sigma_gnss_horizontal * ao.ins.sigma_gnss_horizontal,
      ao.ins.sigma_gnss_horizontal * ao.ins.sigma_gnss_horizontal,
      ao.ins.sigma_gnss_vertical * ao.ins.sigma_gnss_vertical;
  const Eigen::Matrix<double, 15, 3> K_g =
      (H_g * P_gnss_pre * H_g.transpose() + Rg).ldlt().solve(H_g * P_gnss_pre).transpose() *
      sensors_.gnss_rate;
  const double S_h =
      (H_h * P_heading_pre * H_h.transpose())(0, 0) + ao.ins.sigma_heading * ao.ins.sigma_heading;
  const Eigen::Matrix<double, 15, 1> K_h =
      (P_heading_pre * H_h.transpose()) / S_h * sensors_.heading_rate;
  // Error dynamics at the nominal state (aided_ins.hpp): ω = 0, f = (0, 0, −g).
  using I = AidedIns;
  Cov F = Cov::Zero();
  F.block<3, 3>(I::kTheta, I::kBg) = -Mat3::Identity();
  F.block<3, 3>(I::kVel, I::kTheta) = -R_nb * skew(Vec3(0.0, 0.0, -g));
  F.block<3, 3>(I::kVel, I::kBa) = -R_nb;
  F.block<3, 3>(I::kPos, I::kVel) = Mat3::Identity();
  const Cov A_cl = F - K_g * H_g - K_h * H_h;
  // The RTS smoother's continuous form, x̂_s' = F x̂_s + Γ (x̂_s − x̂_f), Γ = G Q Gᵀ P⁻¹ (Gelb
  // §5.3), with the filter's own process noise and P the mean of the covariance about an update.
  Cov GQG = Cov::Zero();
  GQG.block<3, 3>(I::kTheta, I::kTheta)
      .diagonal()
      .setConstant(ao.ins.gyro_noise * ao.ins.gyro_noise);
  GQG.block<3, 3>(I::kVel, I::kVel).diagonal().setConstant(ao.ins.accel_noise * ao.ins.accel_noise);
  GQG.block<3, 3>(I::kBa, I::kBa)
      .diagonal()
      .setConstant(ao.ins.accel_bias_walk * ao.ins.accel_bias_walk);
  GQG.block<3, 3>(I::kBg, I::kBg)
      .diagonal()
      .setConstant(ao.ins.gyro_bias_walk * ao.ins.gyro_bias_walk);
  const Cov P_mean = 0.5 * (P_gnss_pre + P_gnss_post);
  const Cov Gamma = P_mean.ldlt().solve(GQG).transpose();  // GQG P⁻¹ (both symmetric)

  // The paper pipeline's filters as linear chains about the level straight line. Attitude, per
  // axis: (Θ, ω, α, b_ω, b_α), Θ̇ = ω, ω̇ = α, random walks; measured by the angle (φ_m, θ_m of
  // eqs. (16)–(17), or the gyrocompass in yaw), ω_m = ω + b_ω, α^m = α + b_α.
  const AttitudeFilterOptions& at = options_.attitude;
  MatX F_att = MatX::Zero(5, 5);
  F_att(0, 1) = 1.0;
  F_att(1, 2) = 1.0;
  MatX Q_att = MatX::Zero(5, 5);
  Q_att.diagonal() << at.q_euler * at.q_euler, at.q_omega * at.q_omega, at.q_alpha * at.q_alpha,
      at.q_gyro_bias * at.q_gyro_bias, at.q_alpha_bias * at.q_alpha_bias;
  MatX H_att = MatX::Zero(3, 5);
  H_att(0, 0) = 1.0;
  H_att(1, 1) = H_att(1, 3) = 1.0;
  H_att(2, 2) = H_att(2, 4) = 1.0;
  MatX R_tilt = MatX::Zero(3, 3), R_yaw = MatX::Zero(3, 3);
  R_tilt.diagonal() << at.sigma_roll_pitch_meas * at.sigma_roll_pitch_meas * dt_imu,
      at.sigma_gyro * at.sigma_gyro * dt_imu, at.sigma_alpha_meas * at.sigma_alpha_meas * dt_imu;
  R_yaw = R_tilt;
  R_yaw(0, 0) = at.sigma_heading * at.sigma_heading / sensors_.heading_rate;
  const MatX K_tilt = continuous_gain(F_att, Q_att, H_att, R_tilt, 0.01);
  const MatX K_yaw = continuous_gain(F_att, Q_att, H_att, R_yaw, 0.01);
  const MatX A_tilt = F_att - K_tilt * H_att, A_yaw = F_att - K_yaw * H_att;
  // Linear motion, per horizontal axis: (p, v, b), ṗ = v, v̇ = a^m − b (eqs. (28)–(30)), measured
  // by GNSS position and, with use_gnss_velocity, by its difference over one fix interval.
  const LinearMotionFilterOptions& lm = options_.linear;
  const bool use_velocity = lm.use_gnss_velocity;
  MatX F_lin = MatX::Zero(3, 3);
  F_lin(0, 1) = 1.0;
  F_lin(1, 2) = -1.0;
  MatX Q_lin = MatX::Zero(3, 3);
  Q_lin.diagonal() << lm.q_position * lm.q_position, lm.q_velocity * lm.q_velocity,
      lm.q_accel_bias * lm.q_accel_bias;
  const int m_lin = use_velocity ? 2 : 1;
  MatX H_lin = MatX::Zero(m_lin, 3);
  H_lin(0, 0) = 1.0;
  MatX R_lin = MatX::Zero(m_lin, m_lin);
  const double T_gnss = 1.0 / sensors_.gnss_rate;
  R_lin(0, 0) = lm.sigma_gnss_horizontal * lm.sigma_gnss_horizontal * T_gnss;
  if (use_velocity) {
    H_lin(1, 1) = 1.0;
    R_lin(1, 1) = 2.0 * lm.sigma_gnss_horizontal * lm.sigma_gnss_horizontal / T_gnss;
  }
  const MatX K_lin = continuous_gain(F_lin, Q_lin, H_lin, R_lin, 0.01);
  const MatX A_lin = F_lin - K_lin * H_lin;
  // The paper's ice load (X, Y, N) in its motion errors (δa_x, δa_y, δα_z, δu, δv, δr).
  Eigen::Matrix<double, 4, 6> E_paper = Eigen::Matrix<double, 4, 6>::Zero();
  {
    auto ice = [&](const Eigen::Matrix<double, 6, 1>& m) {
      const Vec3 in = inertia_load(vessel_, m(0), m(1), m(2));
      const Vec3 pr = propulsion_load(vessel_, bseries, cmd, u0 + m(3)).tau;
      const Vec3 hy = hydrodynamic_load(vessel_, u0 + m(3), m(4), m(5));
      const Vec3 r = in - pr - hy;
      return Vec4(r(0), r(1), 0.0, r(2));
    };
    const std::array<double, 6> step = {1e-3, 1e-3, 1e-5, 1e-3, 1e-3, 1e-5};
    for (int j = 0; j < 6; ++j) {
      E_paper.col(j) = derivative(
          [&](double h) {
            Eigen::Matrix<double, 6, 1> m = Eigen::Matrix<double, 6, 1>::Zero();
            m(j) = h;
            return ice(m);
          },
          step[static_cast<size_t>(j)]);
    }
  }

  // The load filter (load_filter.hpp): in steady state a second-order low-pass of cut-off f_c,
  // causal H(s) = (√2 ω_c s + ω_c²) / (s² + √2 ω_c s + ω_c²) (the integrated random walk's
  // Kalman gains), its RTS smoother the Wiener filter 1 / (1 + (ω/ω_c)⁴).
  const double wc = 2.0 * kPi * ao.load_bandwidth;

  // Accelerometer bias shapes and the frequency grid: log-spaced from 1/window to Nyquist,
  // trapezoidal in ln f, both signs of f (two-sided densities).
  const double f_lo = 1.0 / point_.window, f_hi = 0.5 * fs;
  const double dlog = std::log(f_hi / f_lo) / (kFrequencies - 1);
  freqs_.assign(kFrequencies, Frequency{});
  accel_gm_power_.assign(kFrequencies, 0.0);
  for (auto& b : fixed_paper_)
    for (auto& x : b)
      x.fill(0.0);
  fixed_aided_ = fixed_smoothed_ = fixed_paper_;
  for (PathBudget* pb : {&fixed_aided_paths_, &fixed_smoothed_paths_, &fixed_aided_paths_gyro_,
                         &fixed_smoothed_paths_gyro_})
    for (auto& d : *pb)
      for (auto& b : d)
        b.fill(0.0);
  const double n_gyro_psd = sensors_.gyro.noise_density * sensors_.gyro.noise_density;
  const double gnss_psd_h = sensors_.gnss_sigma_horizontal * sensors_.gnss_sigma_horizontal /
                            sensors_.gnss_rate,
               gnss_psd_v =
                   sensors_.gnss_sigma_vertical * sensors_.gnss_sigma_vertical / sensors_.gnss_rate;
  const double heading_psd =
      sensors_.heading_sigma * sensors_.heading_sigma / sensors_.heading_rate;
  // The gyros of the layout are averaged: their white noise and biases by 1/n (n in predict()).

  for (int k = 0; k < kFrequencies; ++k) {
    Frequency& q = freqs_[static_cast<size_t>(k)];
    q.f = f_lo * std::exp(dlog * k);
    q.weight = 2.0 * q.f * dlog * ((k == 0 || k == kFrequencies - 1) ? 0.5 : 1.0);
    for (size_t b = 0; b < kBands.size(); ++b)
      q.band[b] = band_power(q.f, kBands[b], fs);
    accel_gm_power_[static_cast<size_t>(k)] = bias_power(sensors_.accel, q.f);
    const double w = 2.0 * kPi * q.f;
    const cd s = kI * w;
    q.lf_causal = (std::sqrt(2.0) * wc * s + wc * wc) / (s * s + std::sqrt(2.0) * wc * s + wc * wc);
    const double x = w / wc;
    q.lf_smoothed = 1.0 / (1.0 + x * x * x * x);

    // Aided: δx_f = (sI − A_cl)⁻¹ (u − K v); δx_s = (sI − F − Γ)⁻¹ (u − Γ δx_f).
    const Eigen::Matrix<cd, 15, 15> Rf =
        (s * Eigen::Matrix<cd, 15, 15>::Identity() - A_cl.cast<cd>()).inverse();
    const Eigen::Matrix<cd, 15, 15> Rs =
        (s * Eigen::Matrix<cd, 15, 15>::Identity() - (F + Gamma).cast<cd>()).inverse();
    const Eigen::Matrix<cd, 4, 15> Jc = J.cast<cd>();
    // The residual's error (estimate − truth) for a process input u, a measurement-noise
    // correction m (= −K v), and a direct error d: d − J δx.
    // Index 0 the whole error, 1 + p the path p alone (direct; attitude δθ; velocity and
    // position δv, δp; the bias estimates δb_a, δb_g).
    using Paths = std::array<Vec4c, kPaths + 1>;
    auto split = [&](const Eigen::Matrix<cd, 15, 1>& e, const Vec4c& d, cd lf) {
      Paths out;
      out[1] = lf * d;
      out[2] = -lf * (Jc.middleCols<3>(I::kTheta) * e.segment<3>(I::kTheta));
      out[3] = -lf * (Jc.middleCols<6>(I::kVel) * e.segment<6>(I::kVel));
      out[4] = -lf * (Jc.middleCols<6>(I::kBa) * e.segment<6>(I::kBa));
      out[0] = out[1] + out[2] + out[3] + out[4];
      return out;
    };
    auto aided = [&](const Eigen::Matrix<cd, 15, 1>& u, const Eigen::Matrix<cd, 15, 1>& m,
                     const Vec4c& d, Paths& causal, Paths& smoothed) {
      const Eigen::Matrix<cd, 15, 1> ef = Rf * (u + m);
      const Eigen::Matrix<cd, 15, 1> es = Rs * (u - Gamma.cast<cd>() * ef);
      causal = split(ef, d, q.lf_causal);
      smoothed = split(es, d, q.lf_smoothed);
    };
    using V15 = Eigen::Matrix<cd, 15, 1>;
    const V15 z15 = V15::Zero();
    for (int j = 0; j < 3; ++j) {
      Paths c, sm;
      // f₀ white: δv̇ = −R n (and the direct a_b error); f₀ bias: δḃ_a = s b.
      V15 u = z15;
      u.segment<3>(I::kVel) = -(R_nb.col(j)).cast<cd>();
      aided(u, z15, D_a.col(j).cast<cd>(), c, sm);
      for (size_t h = 0; h <= kPaths; ++h) {
        q.aided_white[h].col(j) = c[h];
        q.smoothed_white[h].col(j) = sm[h];
      }
      u = z15;
      u(I::kBa + j) = s;
      aided(u, z15, Vec4c::Zero(), c, sm);
      for (size_t h = 0; h <= kPaths; ++h) {
        q.aided_bias[h].col(j) = c[h];
        q.smoothed_bias[h].col(j) = sm[h];
      }
      // α white and bias: direct only (the INS does not use α); the α-bias filter's high-pass is
      // applied per layout.
      for (size_t h = 0; h <= kPaths; ++h) {
        const bool direct = h == 0 || h == 1;
        q.aided_white[h].col(3 + j) =
            direct ? Vec4c(q.lf_causal * D_alpha.col(j).cast<cd>()) : Vec4c::Zero();
        q.smoothed_white[h].col(3 + j) =
            direct ? Vec4c(q.lf_smoothed * D_alpha.col(j).cast<cd>()) : Vec4c::Zero();
        q.aided_bias[h].col(3 + j) = q.aided_white[h].col(3 + j);
        q.smoothed_bias[h].col(3 + j) = q.smoothed_white[h].col(3 + j);
      }
    }
    // Layout-independent sources, per unit density: gyro white (δθ̇ = −n and the direct ω_b
    // error), gyro bias (δḃ_g = s b), GNSS per axis (−K_g v), gyrocompass (−K_h v).
    auto add = [&](Budget& budget, const Vec4c& e, double psd, Source src) {
      for (int d = 0; d < 4; ++d)
        for (size_t b = 0; b < kBands.size(); ++b)
          budget[static_cast<size_t>(d)][b][static_cast<size_t>(src)] +=
              q.weight * q.band[b] * std::norm(e(d)) * psd;
    };
    // The aided pipelines' fixed sources: the whole error into the budget, each path apart.
    auto add_paths = [&](Budget& budget, PathBudget& paths, PathBudget& gyro_paths, const Paths& e,
                         double psd, Source src) {
      add(budget, e[0], psd, src);
      const bool gyro = src == Source::gyro_noise || src == Source::gyro_bias;
      for (int d = 0; d < 4; ++d)
        for (size_t b = 0; b < kBands.size(); ++b)
          for (size_t h = 0; h < kPaths; ++h) {
            const double v = q.weight * q.band[b] * std::norm(e[h + 1](d)) * psd;
            (gyro ? gyro_paths : paths)[static_cast<size_t>(d)][b][h] += v;
          }
    };
    auto add_both = [&](const Paths& c, const Paths& sm, double psd, Source src) {
      add_paths(fixed_aided_, fixed_aided_paths_, fixed_aided_paths_gyro_, c, psd, src);
      add_paths(fixed_smoothed_, fixed_smoothed_paths_, fixed_smoothed_paths_gyro_, sm, psd, src);
    };
    for (int j = 0; j < 3; ++j) {
      Paths c, sm;
      V15 u = z15;
      u(I::kTheta + j) = -1.0;
      aided(u, z15, D_omega.col(j).cast<cd>(), c, sm);
      add_both(c, sm, n_gyro_psd, Source::gyro_noise);  // ÷ n in predict()
      u = z15;
      u(I::kBg + j) = s;
      aided(u, z15, Vec4c::Zero(), c, sm);
      add_both(c, sm, bias_power(sensors_.gyro, q.f), Source::gyro_bias);  // ÷ n in predict()
      aided(z15, -K_g.col(j).cast<cd>(), Vec4c::Zero(), c, sm);
      add_both(c, sm, j < 2 ? gnss_psd_h : gnss_psd_v, Source::gnss);
    }
    {
      Paths c, sm;
      aided(z15, -K_h.cast<cd>(), Vec4c::Zero(), c, sm);
      add_both(c, sm, heading_psd, Source::heading);
    }

    // Paper. Chains per unit input; the ice error from the motion errors through E_paper.
    const MatXc Ra_tilt = (s * MatXc::Identity(5, 5) - A_tilt.cast<cd>()).inverse();
    const MatXc Ra_yaw = (s * MatXc::Identity(5, 5) - A_yaw.cast<cd>()).inverse();
    const MatXc R_lin_s = (s * MatXc::Identity(3, 3) - A_lin.cast<cd>()).inverse();
    const cd diff = (1.0 - std::exp(-s * T_gnss)) / T_gnss;  // fixes differenced over T
    // Attitude chain error for process input u (5) and measurement noise v (3).
    auto attitude = [&](int axis, const VecXc& u, const VecXc& v) -> VecXc {
      const MatX& K = axis == 2 ? K_yaw : K_tilt;
      const MatXc& Rr = axis == 2 ? Ra_yaw : Ra_tilt;
      return Rr * (u - K.cast<cd>() * v);
    };
    // Linear chain error for the a^m error ε and GNSS position noise n_p.
    auto linear = [&](cd eps, cd n_p) -> VecXc {
      VecXc u = VecXc::Zero(3);
      u(2) = s * eps;  // the model's b is the whole a^m error
      VecXc v(m_lin);
      v(0) = n_p;
      if (use_velocity) v(1) = diff * n_p;
      return R_lin_s * (u - K_lin.cast<cd>() * v);
    };
    // One paper input: white/bias of a′ (0–2) or α^m (3–5) with its effect on the attitude
    // chains' measurements and on a^m; returns the ice error (X, Y, K = 0, N).
    struct PaperInput {
      std::array<cd, 3> a_err{};          // a′ error per axis
      std::array<VecXc, 3> att_u, att_v;  // attitude chains' inputs
      std::array<cd, 2> gnss{};           // GNSS noise per horizontal axis
    };
    auto paper = [&](PaperInput in) -> Vec4c {
      std::array<VecXc, 3> e_att;
      for (int a = 0; a < 3; ++a) {
        if (in.att_u[a].size() == 0) in.att_u[a] = VecXc::Zero(5);
        if (in.att_v[a].size() == 0) in.att_v[a] = VecXc::Zero(3);
        e_att[a] = attitude(a, in.att_u[a], in.att_v[a]);
      }
      // a^m error: x = n + g e_θ, y = n − g e_φ (gravity compensated with the estimated tilt).
      const cd eps_x = in.a_err[0] + g * e_att[1](0), eps_y = in.a_err[1] - g * e_att[0](0);
      const VecXc lx = linear(eps_x, in.gnss[0]), ly = linear(eps_y, in.gnss[1]);
      Eigen::Matrix<cd, 6, 1> motion;  // (δa_x, δa_y, δα_z, δu, δv, δr), estimate − truth
      motion << lx(2), ly(2), -e_att[2](2), -lx(1), -ly(1), -e_att[2](1);
      return E_paper.cast<cd>() * motion;
    };
    for (int j = 0; j < 6; ++j) {
      for (int shape = 0; shape < 2; ++shape) {  // 0: white, 1: bias (constant per unit)
        PaperInput in;
        if (j < 3) {
          in.a_err[static_cast<size_t>(j)] = 1.0;
          // φ_m = atan2(−a′_y, −a′_z): −1/g per a′_y; θ_m: +1/g per a′_x.
          if (j == 0) in.att_v[1] = (VecXc(3) << 1.0 / g, 0.0, 0.0).finished();
          if (j == 1) in.att_v[0] = (VecXc(3) << -1.0 / g, 0.0, 0.0).finished();
        } else {
          const int a = j - 3;
          if (shape == 0) {
            in.att_v[static_cast<size_t>(a)] = (VecXc(3) << 0.0, 0.0, 1.0).finished();
          } else {
            in.att_u[static_cast<size_t>(a)] = (VecXc(5) << 0.0, 0.0, 0.0, 0.0, s).finished();
          }
        }
        (shape == 0 ? q.paper_white : q.paper_bias).col(j) = paper(in);
      }
    }
    for (int a = 0; a < 3; ++a) {
      PaperInput in;
      in.att_v[static_cast<size_t>(a)] = (VecXc(3) << 0.0, 1.0, 0.0).finished();
      add(fixed_paper_, paper(in), n_gyro_psd, Source::gyro_noise);
      PaperInput inb;
      inb.att_u[static_cast<size_t>(a)] = (VecXc(5) << 0.0, 0.0, 0.0, s, 0.0).finished();
      add(fixed_paper_, paper(inb), bias_power(sensors_.gyro, q.f), Source::gyro_bias);
    }
    for (int a = 0; a < 2; ++a) {
      PaperInput in;
      in.gnss[static_cast<size_t>(a)] = 1.0;
      add(fixed_paper_, paper(in), gnss_psd_h, Source::gnss);
    }
    {
      PaperInput in;
      in.att_v[2] = (VecXc(3) << 1.0, 0.0, 0.0).finished();
      add(fixed_paper_, paper(in), heading_psd, Source::heading);
    }
  }
}

LayoutPrediction DesignModel::predict(const std::vector<Vec3>& l) const {
  LayoutPrediction out;
  const size_t n = l.size();
  const double n_d = static_cast<double>(n);
  const double accel_psd = sensors_.accel.noise_density * sensors_.accel.noise_density;
  const double fs = sensors_.imu_rate;

  // Aided: the least squares of wls_accelerometer.hpp with equal weights, A = [I −S(l_i)].
  Eigen::MatrixXd A(3 * n, 6);
  for (size_t i = 0; i < n; ++i) {
    A.block<3, 3>(3 * static_cast<long>(i), 0) = Mat3::Identity();
    A.block<3, 3>(3 * static_cast<long>(i), 3) = -skew(l[i]);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd_a(A);
  const auto& sv = svd_a.singularValues();
  out.condition_wls = sv(sv.size() - 1) > 0.0 ? sv(0) / sv(sv.size() - 1) : INFINITY;
  // Paper: G(l_c) of eqs. (10)–(11), z′ = G⁺ a_mc.
  if (n >= 4) {
    Eigen::MatrixXd G(3 * n, 12);
    for (size_t i = 0; i < n; ++i)
      G.middleRows<3>(3 * static_cast<long>(i)) = W_matrix(l[i]);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd_g(G);
    const auto& sg = svd_g.singularValues();
    out.condition_G = sg(sg.size() - 1) > 0.0 ? sg(0) / sg(sg.size() - 1) : INFINITY;
  }

  auto finish = [](PipelinePrediction& p) {
    for (int d = 0; d < 4; ++d)
      for (size_t b = 0; b < kBands.size(); ++b) {
        double v = 0.0;
        for (double x : p.budget[static_cast<size_t>(d)][b])
          v += x;
        p.sigma[static_cast<size_t>(d)][b] =
            p.estimated[static_cast<size_t>(d)] ? std::sqrt(v) : NAN;
      }
  };
  // σ² per DoF and band from a 6-channel covariance C (per unit IMU variance) through the
  // transfers `white` and `bias` of each frequency.
  // Into `white_var` and `bias_var` [dof][band]: the accelerometers' share.
  using DofBand = std::array<std::array<double, 3>, 4>;
  auto accumulate = [&](DofBand& white_var, DofBand& bias_var, const Mat6& C, auto&& white_of,
                        auto&& bias_of, const Vec3& hp_alpha) {
    for (size_t k = 0; k < freqs_.size(); ++k) {
      const Frequency& q = freqs_[k];
      Eigen::Matrix<std::complex<double>, 4, 6> Tw = white_of(q), Tb = bias_of(q);
      if (hp_alpha.maxCoeff() > 0.0) {
        for (int j = 0; j < 3; ++j) {
          const std::complex<double> s(0.0, 2.0 * kPi * q.f);
          const std::complex<double> hp = s / (s + hp_alpha(j));
          Tw.col(3 + j) *= hp;
          Tb.col(3 + j) *= hp;
        }
      }
      const Eigen::Matrix<std::complex<double>, 4, 4> Sw = Tw * C * Tw.adjoint();
      const Eigen::Matrix<std::complex<double>, 4, 4> Sb = Tb * C * Tb.adjoint();
      const double pb = accel_gm_power_[k];
      for (int d = 0; d < 4; ++d)
        for (size_t b = 0; b < kBands.size(); ++b) {
          white_var[static_cast<size_t>(d)][b] +=
              q.weight * q.band[b] * Sw(d, d).real() * accel_psd;
          bias_var[static_cast<size_t>(d)][b] += q.weight * q.band[b] * Sb(d, d).real() * pb;
        }
    }
  };
  auto into_budget = [](PipelinePrediction& p, const DofBand& white, const DofBand& bias) {
    for (size_t d = 0; d < 4; ++d)
      for (size_t b = 0; b < kBands.size(); ++b) {
        p.budget[d][b][static_cast<size_t>(Source::accel_noise)] += white[d][b];
        p.budget[d][b][static_cast<size_t>(Source::accel_bias)] += bias[d][b];
      }
  };
  // The aided pipelines: the whole error and each path.
  auto aided_prediction = [&](PipelinePrediction& p, const Mat6& C,
                              Frequency::Channels Frequency::*white,
                              Frequency::Channels Frequency::*bias, const Vec3& hp,
                              const PathBudget& fixed_paths, const PathBudget& fixed_gyro) {
    DofBand w{}, b{};
    accumulate(
        w, b, C, [&](const Frequency& q) { return (q.*white)[0]; },
        [&](const Frequency& q) { return (q.*bias)[0]; }, hp);
    into_budget(p, w, b);
    for (int k = 0; k < kPaths; ++k) {
      DofBand pw{}, pb{};
      accumulate(
          pw, pb, C, [&](const Frequency& q) { return (q.*white)[static_cast<size_t>(k + 1)]; },
          [&](const Frequency& q) { return (q.*bias)[static_cast<size_t>(k + 1)]; }, hp);
      for (size_t d = 0; d < 4; ++d)
        for (size_t band = 0; band < kBands.size(); ++band) {
          const size_t kk = static_cast<size_t>(k);
          const double v =
              pw[d][band] + pb[d][band] + fixed_paths[d][band][kk] + fixed_gyro[d][band][kk] / n_d;
          p.path_sigma[d][band][kk] = p.estimated[d] ? std::sqrt(v) : NAN;
        }
    }
  };
  auto add_fixed = [&](PipelinePrediction& p, const Budget& fixed) {
    for (int d = 0; d < 4; ++d)
      for (size_t b = 0; b < kBands.size(); ++b)
        for (int s = 0; s < kSources; ++s) {
          double v = fixed[static_cast<size_t>(d)][b][static_cast<size_t>(s)];
          // The layout's gyros are averaged: noise and bias variances ÷ n.
          if (s == static_cast<int>(Source::gyro_noise) || s == static_cast<int>(Source::gyro_bias))
            v /= n_d;
          p.budget[static_cast<size_t>(d)][b][static_cast<size_t>(s)] += v;
        }
  };

  // Aided (causal and smoothed).
  const bool wls_ok = n >= 3 && out.condition_wls <= options_.max_condition;
  for (PipelinePrediction* p : {&out.aided, &out.aided_smoothed}) {
    p->estimated = aided_dofs_;
    p->available = wls_ok;
    if (!wls_ok)
      p->why_not = n < 3 ? "fewer than three IMUs"
                         : fmt::format("the least squares' condition number {:.3g} exceeds {:.3g}",
                                       out.condition_wls, options_.max_condition);
  }
  if (wls_ok) {
    const Mat6 C = (A.transpose() * A).inverse();
    // The α-bias filter (aided_pipeline.hpp, AlphaBiasFilter): a random walk q seen through α's
    // white noise r has the first-order bandwidth √(q / r); α's error is high-passed by it.
    const AidedOptions& ao = options_.aided;
    const double sa = ao.sigma_accel;
    Vec3 hp = Vec3::Zero();
    for (int j = 0; j < 3; ++j) {
      const double r = sa * sa * C(3 + j, 3 + j) / fs;  // density of α's noise as told
      hp(j) = alpha_bias_walk_ / std::sqrt(r);
    }
    aided_prediction(out.aided, C, &Frequency::aided_white, &Frequency::aided_bias, hp,
                     fixed_aided_paths_, fixed_aided_paths_gyro_);
    aided_prediction(out.aided_smoothed, C, &Frequency::smoothed_white, &Frequency::smoothed_bias,
                     hp, fixed_smoothed_paths_, fixed_smoothed_paths_gyro_);
    add_fixed(out.aided, fixed_aided_);
    add_fixed(out.aided_smoothed, fixed_smoothed_);
  }
  finish(out.aided);
  finish(out.aided_smoothed);

  // Paper: exactly four IMUs or more, G well conditioned.
  out.paper.estimated = {true, true, false, true};
  out.paper.available = n >= 4 && out.condition_G <= options_.max_condition;
  if (!out.paper.available) {
    out.paper.why_not = n < 4 ? "the paper's G(l_c) needs four IMUs or more"
                              : fmt::format("G(l_c)'s condition number {:.3g} exceeds {:.3g}",
                                            out.condition_G, options_.max_condition);
  } else {
    Eigen::MatrixXd G(3 * n, 12);
    for (size_t i = 0; i < n; ++i)
      G.middleRows<3>(3 * static_cast<long>(i)) = W_matrix(l[i]);
    const Eigen::MatrixXd Cz = (G.transpose() * G).inverse();
    const Mat6 C = Cz.topLeftCorner<6, 6>();
    DofBand w{}, b{};
    accumulate(
        w, b, C, [](const Frequency& q) { return q.paper_white; },
        [](const Frequency& q) { return q.paper_bias; }, Vec3::Zero());
    into_budget(out.paper, w, b);
    add_fixed(out.paper, fixed_paper_);
  }
  for (auto& d : out.paper.path_sigma)
    for (auto& b : d)
      b.fill(NAN);
  finish(out.paper);
  return out;
}

}  // namespace iceload::design
