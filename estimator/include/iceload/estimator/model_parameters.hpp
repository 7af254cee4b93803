// The load models' parameters by their vessel.toml keys: what `iceload identify` fits, what
// [model_uncertainty] gives a covariance over, and the aided pipeline's prior on the told model.
// One list, so the keys are spelled once.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "iceload/estimator/vessel.hpp"

namespace iceload {

struct ModelParameterInfo {
  std::string_view key;  // dotted vessel.toml key
  double min, max;       // the parser's range
  double prior_sigma;    // the told model's prior standard deviation (README, [model_uncertainty])
  bool prior_relative;   // prior_sigma as a fraction of the told value
};

// Every parameter a covariance may name, in a fixed order.
const std::vector<ModelParameterInfo>& model_parameters();
std::optional<ModelParameterInfo> model_parameter_info(std::string_view key);
// The field of `vessel` a key names; std::logic_error for a key not in model_parameters().
double& model_parameter(VesselParams& vessel, std::string_view key);
double model_parameter(const VesselParams& vessel, std::string_view key);

// The documented prior on the told model: every parameter of model_parameters(), uncorrelated,
// with its prior_sigma (relative ones at the told value; where that is 0, absolute).
// source = "prior".
ModelUncertainty told_model_prior(const VesselParams& vessel);

}  // namespace iceload
