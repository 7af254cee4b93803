// Ka 4-70 in nozzle 19A: Oosterveld (1970) polynomials and their documented off-design extension.
#include "iceload/simulator/ducted_propeller.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>

namespace iceload::sim {
namespace {

// Oosterveld (1970), NSMB Publ. 345, Ka 4-70 in nozzle 19A, K = Σ A (P/D)^x J^y, as tabulated in
// Carlton (Marine Propellers and Propulsion, ch. 6) and Kuiper (1992). Transcribed from two
// independent public transcriptions that agree digit for digit (docs/simulator.md).
constexpr std::array<SeriesTerm, 8> kKtTotal{{
    {+0.030550, 0, 0},
    {-0.148687, 0, 1},
    {-0.391137, 0, 3},
    {-0.432612, 1, 1},
    {+0.667657, 2, 0},
    {+0.285076, 2, 2},
    {-0.172529, 3, 0},
    {-0.017283, 6, 1},
}};
constexpr std::array<SeriesTerm, 18> kKtNozzle{{
    {+0.076594, 0, 0},
    {+0.075223, 0, 1},
    {-0.061881, 0, 2},
    {-0.138094, 0, 3},
    {-0.370620, 0, 5},
    {+0.323447, 0, 6},
    {-0.271337, 1, 0},
    {-0.687921, 1, 1},
    {+0.225189, 1, 2},
    {-0.081101, 1, 6},
    {+0.666028, 2, 0},
    {+0.734285, 2, 2},
    {-0.202467, 3, 0},
    {-0.542490, 3, 2},
    {-0.016149, 3, 6},
    {+0.099819, 4, 3},
    {+0.030084, 5, 1},
    {-0.001876, 6, 2},
}};
constexpr std::array<SeriesTerm, 10> kKq{{
    {+0.006735, 0, 0},
    {-0.016306, 0, 2},
    {-0.007244, 0, 4},
    {-0.024012, 1, 2},
    {+0.005193, 2, 2},
    {+0.046605, 3, 0},
    {-0.007366, 4, 0},
    {-0.001730, 6, 0},
    {-0.000337, 6, 1},
    {+0.000861, 6, 2},
}};

// Powers 0…6 of x (the series' highest power is 6): the sums below without std::pow.
std::array<double, 8> powers(double x) {
  std::array<double, 8> p{};
  p[0] = 1.0;
  for (size_t i = 1; i < p.size(); ++i)
    p[i] = p[i - 1] * x;
  return p;
}

double evaluate(std::span<const SeriesTerm> terms, double j, double pd) {
  const std::array<double, 8> P = powers(pd), J = powers(j);
  double sum = 0.0;
  for (const SeriesTerm& t : terms)
    sum += t.a * P[static_cast<size_t>(t.pd_power)] * J[static_cast<size_t>(t.j_power)];
  return sum;
}

// ∂K/∂J of the polynomial.
double evaluate_dj(std::span<const SeriesTerm> terms, double j, double pd) {
  const std::array<double, 8> P = powers(pd), J = powers(j);
  double sum = 0.0;
  for (const SeriesTerm& t : terms) {
    if (t.j_power == 0) continue;
    sum += t.a * t.j_power * P[static_cast<size_t>(t.pd_power)] *
           J[static_cast<size_t>(t.j_power - 1)];
  }
  return sum;
}

}  // namespace

double kt_total(double j, double pd) {
  return evaluate(kKtTotal, j, pd);
}
double kt_nozzle(double j, double pd) {
  return evaluate(kKtNozzle, j, pd);
}
double kq(double j, double pd) {
  return evaluate(kKq, j, pd);
}

double zero_thrust_advance_ratio(double pd) {
  // K_T(0) > 0 > K_T(2) for every P/D of the series; K_T falls monotonically on [0, J₀], so
  // Newton's method from the bracket's secant converges in a few steps, kept inside the bracket
  // (bisection where a step would leave it) until the bracket or the step is at round-off.
  double lo = 0.0, hi = 2.0;
  const double k_lo = kt_total(lo, pd), k_hi = kt_total(hi, pd);
  if (!(k_lo > 0.0 && k_hi < 0.0))
    throw std::invalid_argument("zero_thrust_advance_ratio: P/D outside the Ka 4-70/19A series");
  double j = lo + (hi - lo) * k_lo / (k_lo - k_hi);
  for (int i = 0; i < 60; ++i) {
    const double k = kt_total(j, pd);
    (k > 0.0 ? lo : hi) = j;
    const double slope = evaluate_dj(kKtTotal, j, pd);
    double next = slope < 0.0 ? j - k / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - j) <= 1e-15 || hi - lo <= 1e-15) return next;
    j = next;
  }
  return j;
}

double open_water_efficiency(double j, double pd) {
  return j * kt_total(j, pd) / (2.0 * std::numbers::pi * kq(j, pd));
}

namespace {

// Inside the series' pitch range: bollard values for inflow from behind, the polynomials up to
// zero thrust, continued linearly beyond it (braking, windmilling).
DuctedCoefficients in_series(double j_along, double pd) {
  const double j0 = zero_thrust_advance_ratio(pd);
  if (j_along <= 0.0) return {kt_total(0.0, pd), kq(0.0, pd)};
  if (j_along <= j0) return {kt_total(j_along, pd), kq(j_along, pd)};
  const double dj = j_along - j0;
  return {evaluate_dj(kKtTotal, j0, pd) * dj, kq(j0, pd) + evaluate_dj(kKq, j0, pd) * dj};
}

}  // namespace

double low_pitch_exponent_kt(const DuctedSeriesCurves& curves) {
  const double p0 = curves.pd_min, p1 = p0 + 0.2;
  return std::log(kt_total(0.0, p1) / kt_total(0.0, p0)) / std::log(p1 / p0);
}

double low_pitch_exponent_kq(const DuctedSeriesCurves& curves) {
  const double p0 = curves.pd_min, p1 = p0 + 0.2;
  return std::log(kq(0.0, p1) / kq(0.0, p0)) / std::log(p1 / p0);
}

DuctedCoefficients ducted_coefficients(const DuctedSeriesCurves& curves, double j_along,
                                       double pd_abs) {
  // above the series: held at its highest pitch
  if (pd_abs >= curves.pd_min) return in_series(j_along, std::min(pd_abs, curves.pd_max));
  if (pd_abs <= 0.0) return {0.0, 0.0};
  // below it: the series' own similarity in pitch — J₀ ∝ P/D and K(0) ∝ (P/D)^a —,
  // K(J, p) = s^a K(J / s, p_min) with s = p / p_min (docs/simulator.md)
  const double scale = pd_abs / curves.pd_min;
  const DuctedCoefficients c = in_series(j_along / scale, curves.pd_min);
  return {std::pow(scale, low_pitch_exponent_kt(curves)) * c.kt,
          std::pow(scale, low_pitch_exponent_kq(curves)) * c.kq};
}

PropellerForces thrust_torque(const DuctedPropellerParams& params, double rho_water_kg_m3,
                              double rpm, double pd, double u_a_m_s) {
  if (!(params.diameter > 0.0) || !(rho_water_kg_m3 > 0.0))
    throw std::invalid_argument("thrust_torque: diameter and density must be positive");
  PropellerForces out{};
  const double n = rpm / 60.0;  // rev/s, signed
  if (n == 0.0 || pd == 0.0) return out;
  // direction the blades push: + ahead for n > 0 with P/D > 0; reversed rpm or pitch flips it
  const double push = (n > 0.0) == (pd > 0.0) ? 1.0 : -1.0;
  const double d = params.diameter;
  const double j_along = push * u_a_m_s / (std::abs(n) * d);
  const DuctedCoefficients c = ducted_coefficients(params.curves, j_along, std::abs(pd));
  const double kt_factor = push > 0.0 ? 1.0 : params.curves.astern_thrust_factor;
  const double kq_factor = push > 0.0 ? 1.0 : params.curves.astern_torque_factor;
  // T = ρ n² D⁴ K_T, Q = ρ n² D⁵ K_Q, P = 2π n Q
  out.thrust_n = push * kt_factor * rho_water_kg_m3 * n * n * (d * d * d * d) * c.kt;
  out.torque_nm =
      (n > 0.0 ? 1.0 : -1.0) * kq_factor * rho_water_kg_m3 * n * n * (d * d * d * d * d) * c.kq;
  out.shaft_power_w = 2.0 * std::numbers::pi * n * out.torque_nm;
  out.advance_ratio = u_a_m_s / (std::abs(n) * d);
  return out;
}

}  // namespace iceload::sim
