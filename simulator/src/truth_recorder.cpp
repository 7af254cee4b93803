#include "truth_recorder.hpp"

namespace iceload::sim {

void TruthRecorder::record(long n, const HullState& s, const Vec3& a_b, const Vec3& alpha_b,
                           const LoadSet& loads, Samples& out) {
  TruthSums& S = sums_;
  S.a_b += a_b;
  S.alpha_b += alpha_b;
  S.loads.ice += loads.ice;
  S.loads.hydro += loads.hydro;
  S.loads.prop += loads.prop;
  S.loads.wind += loads.wind;
  S.loads.restoring += loads.restoring;
  S.loads.added_mass += loads.added_mass;
  S.loads.rudder += loads.rudder;
  S.loads.wave += loads.wave;
  S.contacts += loads.contacts;
  ++S.count;
  if (n % every_ != 0) return;
  out.truth_due = true;
  const double inv = 1.0 / S.count;
  const Vec3 a = S.a_b * inv, al = S.alpha_b * inv;
  out.motion = {s.p_n.x(), s.p_n.y(), s.p_n.z(), s.euler.x(),   s.euler.y(),   s.euler.z(),
                s.v_b.x(), s.v_b.y(), s.v_b.z(), s.omega_b.x(), s.omega_b.y(), s.omega_b.z(),
                a.x(),     a.y(),     a.z(),     al.x(),        al.y(),        al.z()};
  size_t c = 0;
  for (const Vec6* v : {&S.loads.ice, &S.loads.hydro, &S.loads.prop, &S.loads.wind,
                        &S.loads.restoring, &S.loads.added_mass}) {
    for (int d = 0; d < 6; ++d)
      out.loads[c++] = (*v)[d] * inv;
  }
  out.loads[c] = S.contacts * inv;
  const Vec3 rudder = S.loads.rudder * inv;
  out.rudder = {rudder.x(), rudder.y(), rudder.z()};
  for (int d = 0; d < 6; ++d)
    out.wave[static_cast<size_t>(d)] = S.loads.wave[d] * inv;
  S = TruthSums{};
}

}  // namespace iceload::sim
