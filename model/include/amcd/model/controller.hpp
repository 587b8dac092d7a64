// Discrete PD controller with power-driver and power-supply limits (listing block 3000).
//   axial error   e = G - SP (station centre gap minus set point), ft
//   axial command I = -KAA*e - KAR*(e - e_prev)/DELT                        [A]
//   radial        I = -KRA*GR - KRR*(GR - GR_prev)/DELT                      [A]
// Power driver: each axial command clipped to [NILIM, PILIM]; station A's hits are
// counted (CNG at NILIM, CPS at PILIM). Power supply: CR = sum |I| over all six; if
// CR >= CRLIM every command is scaled by CRLIM/CR and CR = CRLIM.
#pragma once

#include <cmath>

#include "amcd/model/gaps.hpp"
#include "amcd/model/parameters.hpp"

namespace amcd {

/// The controller's memory: previous-sample errors (GAACP, GABCP, GACCP, GRAP, GRBP, GRCP), ft.
/// Templated on the scalar so the linearization can differentiate one sample.
template <class T>
struct BasicControllerMemory {
  std::array<T, 6> previous_error{};  // GAACP, GABCP, GACCP (axial gap - set point), GRAP, GRBP, GRCP
};
using ControllerMemory = BasicControllerMemory<double>;

template <class T>
struct BasicControllerOutput {
  CurrentVector<T> current{};  // IAA, IAB, IAC, IRA, IRB, IRC after limits, A
  T supply_current = T(0.0);   // CR, A
  bool station_a_negative_limit = false;  // IAA hit NILIM (counted in CNG)
  bool station_a_positive_limit = false;  // IAA hit PILIM (counted in CPS)
};
using ControllerOutput = BasicControllerOutput<double>;

/// One controller sample; updates `memory` to this sample's errors.
template <class T>
AMCD_PHYSICS BasicControllerOutput<T> controller_sample(const ControllerParameters& c, double sample_period,
                                                   const Gaps<T>& gaps, BasicControllerMemory<T>& memory) {
  using std::abs;
  BasicControllerOutput<T> out;
  // Six channels at once: axial errors GA - SP, radial errors GR - 0 (the same bits as GR).
  const T measured[6] = {gaps.axial[0], gaps.axial[1], gaps.axial[2],
                         gaps.radial[0], gaps.radial[1], gaps.radial[2]};
  const double set_point[6] = {c.set_point[0], c.set_point[1], c.set_point[2], 0.0, 0.0, 0.0};
  const double position_gain[6] = {c.axial_position_gain, c.axial_position_gain, c.axial_position_gain,
                                   c.radial_position_gain, c.radial_position_gain, c.radial_position_gain};
  const double rate_gain[6] = {c.axial_rate_gain, c.axial_rate_gain, c.axial_rate_gain,
                               c.radial_rate_gain, c.radial_rate_gain, c.radial_rate_gain};
  T* previous = memory.previous_error.data();
  for (int k = 0; k < 6; ++k) {
    const T error = measured[k] - set_point[k];
    out.current[k] = -position_gain[k] * error - rate_gain[k] * (error - previous[k]) / sample_period;
    previous[k] = error;
  }
  for (int st = 0; st < kStations; ++st) {
    T& i = out.current[kIAA + st];
    if (!(i > c.negative_current_limit)) {
      if (st == 0) out.station_a_negative_limit = true;
      i = T(c.negative_current_limit);
    } else if (!(i < c.positive_current_limit)) {
      if (st == 0) out.station_a_positive_limit = true;
      i = T(c.positive_current_limit);
    }
  }
  T cr = T(0.0);
  for (const T& i : out.current) cr += abs(i);
  if (!(cr < c.supply_current_limit)) {
    for (T& i : out.current) i = i * c.supply_current_limit / cr;
    cr = T(c.supply_current_limit);
  }
  out.supply_current = cr;
  return out;
}

}  // namespace amcd
