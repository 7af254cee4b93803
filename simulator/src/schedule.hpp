// The World's clock: the physics substep and how many substeps each periodic stage waits (the
// rates of options.hpp as whole ratios), validated once.
#pragma once

#include "iceload/simulator/options.hpp"

namespace iceload::sim {

struct Schedule {
  double dt = 0.01;        // s, one physics substep
  int control_every = 10;  // autopilot, 10 Hz
  int contact_every = 2;   // Bullet steps
  int field_every = 50;    // ice-field streaming, 2 Hz
  int truth_every = 1;     // truth samples
  SensorRatios sensors;    // IMU, GNSS, heading, anemometer, propulsion feedback, speed log
};

// Throws InputError when the physics rate is not positive, the duration negative, or a rate does
// not divide the physics rate.
void check_run(const RunParams& run);
Schedule make_schedule(const SimOptions& opt);

}  // namespace iceload::sim
