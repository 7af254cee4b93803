#include "iceload/estimator/model_parameters.hpp"

#include <stdexcept>

namespace iceload {

// The prior on a told model is an operator's judgement, not a measurement: thrust deduction and
// wake fraction to ±0.1 (estimates from regressions scatter by that much for unusual hulls, and
// the issue that asked for identification names 0.1), the form factor to ±0.2 (ITTC form factors
// of full, blunt hulls range 0.1–0.4), the paper's time constants and drag coefficients to ±50 %
// (they are the paper's guesses, not derived from the hull), the rudder lift slope to ±30 %
// (Whicker–Fehlner's low-aspect-ratio curve against flow-straightening and hull interaction),
// the pitch offset δ (0 in the paper) to ±0.1 (of the order of a CP propeller's pitch-indicator
// and pitch-distribution offsets at off-design pitch), and the wave-making coefficient C_W (0 in
// the paper) to ±0.01 (Holtrop's wave resistance of a ship of Oden's form at Fn 0.2 corresponds to
// C_W of that order).
const std::vector<ModelParameterInfo>& model_parameters() {
  static const std::vector<ModelParameterInfo> list = {
      {"hydrodynamics.form_factor", 0.0, 2.0, 0.2, false},
      {"hydrodynamics.wave_resistance_coefficient", 0.0, 1.0, 0.01, false},
      {"hydrodynamics.surge_time_constant", 1.0, 1e6, 0.5, true},
      {"propulsion.thrust_deduction", -0.5, 0.9, 0.1, false},
      {"propulsion.wake_fraction", 0.0, 0.9, 0.1, false},
      {"propulsion.pitch_offset", -0.5, 0.5, 0.1, false},
      {"hydrodynamics.sway_time_constant", 1.0, 1e6, 0.5, true},
      {"hydrodynamics.crossflow_drag", 0.0, 5.0, 0.5, true},
      {"hydrodynamics.yaw_time_constant", 1.0, 1e6, 0.5, true},
      {"hydrodynamics.yaw_drag", 0.0, 5.0, 0.5, true},
      {"propulsion.rudder_lift_slope", 0.0, 10.0, 0.3, true},
  };
  return list;
}

std::optional<ModelParameterInfo> model_parameter_info(std::string_view key) {
  for (const ModelParameterInfo& p : model_parameters())
    if (p.key == key) return p;
  return std::nullopt;
}

double& model_parameter(VesselParams& v, std::string_view key) {
  if (key == "hydrodynamics.form_factor") return v.hydro.form_factor;
  if (key == "hydrodynamics.wave_resistance_coefficient") return v.hydro.wave_resistance;
  if (key == "hydrodynamics.surge_time_constant") return v.hydro.surge_time_constant;
  if (key == "hydrodynamics.sway_time_constant") return v.hydro.sway_time_constant;
  if (key == "hydrodynamics.crossflow_drag") return v.hydro.crossflow_drag;
  if (key == "hydrodynamics.yaw_time_constant") return v.hydro.yaw_time_constant;
  if (key == "hydrodynamics.yaw_drag") return v.hydro.yaw_drag;
  if (key == "propulsion.thrust_deduction") return v.propulsion.thrust_deduction;
  if (key == "propulsion.wake_fraction") return v.propulsion.wake_fraction;
  if (key == "propulsion.pitch_offset") return v.propulsion.pitch_offset;
  if (key == "propulsion.rudder_lift_slope") return v.propulsion.rudder_lift_slope;
  throw std::logic_error("not a model parameter: " + std::string(key));
}

double model_parameter(const VesselParams& v, std::string_view key) {
  return model_parameter(const_cast<VesselParams&>(v), key);
}

ModelUncertainty told_model_prior(const VesselParams& vessel) {
  ModelUncertainty u;
  u.present = true;
  u.source = "prior";
  const auto& list = model_parameters();
  const auto n = static_cast<Eigen::Index>(list.size());
  u.covariance = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const ModelParameterInfo& p = list[static_cast<size_t>(i)];
    u.names.emplace_back(p.key);
    // Relative priors at the told value; where the told value is 0, the same number absolute.
    const double rel = p.prior_sigma * std::abs(model_parameter(vessel, p.key));
    const double s = p.prior_relative && rel > 0.0 ? rel : p.prior_sigma;
    u.covariance(i, i) = s * s;
  }
  return u;
}

}  // namespace iceload
