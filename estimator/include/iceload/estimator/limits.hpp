// Plausibility limits of the sensor readings (vessel.toml [limits], README "Sensor limits"). A
// reading outside them, or not finite, is not data: the ingestion drops it, counts it and flags
// the row. The defaults are wide enough for any ship at sea and still catch what a glitch writes
// (1e308, a latitude of 95°, a heading of 400°); a ship narrows them in its vessel.toml.
#pragma once

namespace iceload {

struct SensorLimits {
  // IMUs: a reading beyond the range is not plausible; one within 0.5 % of the accelerometer's
  // range (accel_range, the sensor's full scale per axis) is clipped: saturation.
  double accel_range = 156.9;      // m/s² per axis: ±16 g, the full scale of common MEMS IMUs
  double angular_rate_max = 10.0;  // rad/s per axis (573 °/s)
  // Propulsion (per shaft).
  double rpm_max = 1000.0;       // |rpm|
  double pitch_ratio_max = 3.0;  // |P/D|
  double rudder_max_deg = 90.0;  // |δ|
  // Wind (relative): speed in [0, wind_speed_max]; the angle any finite value in ±360°.
  double wind_speed_max = 100.0;  // m/s
  // GNSS: latitude in ±90°, longitude in ±180°, altitude in ±altitude_max.
  double altitude_max = 1000.0;  // m
  // GNSS fixes reporting an HDOP above this are dropped (where gnss.csv has an hdop column);
  // below it they are weighted by HDOP ([gates] hdop_nominal). A fix quality that is not a
  // measured position (GGA 0, 6, 7, 8) is dropped always.
  double hdop_max = 10.0;
  // Speed log: |water speed| per axis.
  double water_speed_max = 25.0;  // m/s
  // Heading: in [heading_min_deg, heading_max_deg] (a gyrocompass reports 0–360°).
  double heading_min_deg = -180.0, heading_max_deg = 360.0;
  // How long a stream may be silent before the rows are flagged (outage / stale), s.
  double gnss_timeout = 3.0;
  double heading_timeout = 3.0;
  double wind_timeout = 10.0;
  double propulsion_timeout = 5.0;
};

}  // namespace iceload
