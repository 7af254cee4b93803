// The truth's own open-water curves: the Wageningen Ka 4-70 propeller in nozzle No. 19A.
//
// Source: Oosterveld (1970), "Wake adapted ducted propellers", NSMB Publ. 345; the regression
// polynomials as reproduced in Carlton, Marine Propellers and Propulsion (ch. 6, Ka-series table)
// and Kuiper (1992), The Wageningen Propeller Series. K = Σ A_xy (P/D)^x J^y. Independent of the
// estimator's open B-series regression (estimator/src/bseries.cpp): nothing is shared.
#pragma once

namespace iceload::sim {

// One term A · (P/D)^x · J^y of an Oosterveld polynomial.
struct SeriesTerm {
  double a;
  int pd_power;  // x
  int j_power;   // y
};

// Read-only description of the series and of its documented off-design extension.
struct DuctedSeriesCurves {
  double pd_min = 0.6;  // validity of the regression in P/D (Oosterveld 1970)
  double pd_max = 1.4;
  // Reverse thrust (n < 0 or P/D < 0) is the ahead curve mirrored, times this factor (see
  // docs/simulator.md "Truth models: ducted propeller"). 1 = plain mirror: no astern data for
  // Ka 4-70/19A were found, and 19A is known to back down worse than ahead, so 1 is an upper bound.
  double astern_thrust_factor = 1.0;
  double astern_torque_factor = 1.0;
};

// Open-water coefficients; the regression is valid for J ∈ [0, J(K_T = 0)], P/D ∈ [0.6, 1.4].
// Outside it these are the bare polynomials (the off-design extension is `ducted_coefficients`).
double kt_total(double j, double pd);   // propeller + nozzle thrust coefficient
double kt_nozzle(double j, double pd);  // nozzle share of K_T
double kq(double j, double pd);         // torque coefficient
// J at which K_T = 0 for this P/D (bisection on [0, 2]).
double zero_thrust_advance_ratio(double pd);
// η₀ = J K_T / (2π K_Q).
double open_water_efficiency(double j, double pd);

// The coefficients with the documented off-design extension (docs/simulator.md), seen along the
// direction the blades push (ahead for n > 0 with P/D > 0): j_along is u_a/(|n| D) signed so that
// inflow from the side the blades push toward is positive; pd_abs = |P/D|.
//   j_along < 0          K_T, K_Q held at their J = 0 (bollard) values;
//   0 ≤ j_along ≤ J₀     the polynomials;
//   j_along > J₀         continued linearly with their slope at J₀ (braking / windmilling);
//   |P/D| < 0.6          the series' own similarity in pitch, s = |P/D|/0.6:
//                        K(J, |P/D|) = s^a K(J/s, 0.6) — the zero-thrust J₀ proportional to
//                        P/D (the series: J₀ = 0.85, 0.84, 0.83 P/D at 0.6, 0.8, 1.0) and the
//                        bollard K(0) ∝ (P/D)^a, a from the series between 0.6 and 0.8
//                        (low_pitch_exponent_*: 1.60 for K_T, 1.89 for K_Q); zero at zero pitch;
//   |P/D| > 1.4          held at 1.4.
struct DuctedCoefficients {
  double kt;  // along the push direction: T = ρ n² D⁴ kt
  double kq;  // opposing the rotation:    Q = ρ n² D⁵ kq
};
DuctedCoefficients ducted_coefficients(const DuctedSeriesCurves& curves, double j_along,
                                       double pd_abs);
// The exponents a of the low-pitch similarity: ln(K(0, p_min + 0.2) / K(0, p_min)) / ln of the
// pitch ratio, from the series' own bollard values.
double low_pitch_exponent_kt(const DuctedSeriesCurves& curves);
double low_pitch_exponent_kq(const DuctedSeriesCurves& curves);

// A propeller in its nozzle (SI).
struct DuctedPropellerParams {
  double diameter = 4.8;  // m, Oden: two CP propellers in nozzles
  DuctedSeriesCurves curves{};
};

struct PropellerForces {
  double thrust_n = 0.0;       // N along the shaft, + ahead
  double torque_nm = 0.0;      // N m absorbed by the propeller, sign of the rotation
  double shaft_power_w = 0.0;  // W = 2π n Q (≥ 0 when the shaft drives the water)
  double advance_ratio = 0.0;  // J = u_a / (|n| D) (0 when n = 0)
};

// Thrust, torque and shaft power of one ducted propeller at rpm (signed), pitch ratio pd
// (signed: negative = reversed CP pitch) and axial inflow u_a (m/s, + from ahead).
PropellerForces thrust_torque(const DuctedPropellerParams& params, double rho_water_kg_m3,
                              double rpm, double pd, double u_a_m_s);

}  // namespace iceload::sim
