// The shaft and rudder state as sensors/propulsion.csv logs it: part of the log format, shared
// by the simulator (which writes it) and the estimator (which reads it); no load model here.
#pragma once

#include <array>

namespace iceload {

// Shaft and rudder commands as logged: index 0 is port, 1 is starboard.
struct PropulsionState {
  std::array<double, 2> rpm{0.0, 0.0};     // rev/min, negative astern
  std::array<double, 2> pd{0.0, 0.0};      // pitch ratio P/D, negative for reversed pitch
  std::array<double, 2> rudder{0.0, 0.0};  // rad, positive turns the ship to starboard
};

}  // namespace iceload
