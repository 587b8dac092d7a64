/// \file
/// Discrete PD controller with power-driver and power-supply limits (listing block 3000).
///  - axial error   e = G - SP (station centre gap minus set point), ft
///  - axial command I = -KAA*e - KAR*(e - e_prev)/DELT                        [A]
///  - radial        I = -KRA*GR - KRR*(GR - GR_prev)/DELT                      [A]
///
/// Power driver: each axial command clipped to [NILIM, PILIM]; station A's hits are
/// counted (CNG at NILIM, CPS at PILIM). Power supply: CR = sum |I| over all six; if
/// CR >= CRLIM every command is scaled by CRLIM/CR and CR = CRLIM.
#pragma once

#include <cmath>

#include "amcd/model/gaps.hpp"
#include "amcd/model/parameters.hpp"

namespace amcd {

/// The controller's memory: previous-sample errors (GAACP, GABCP, GACCP, GRAP, GRBP, GRCP), ft.
/// Templated on the scalar so the linearization can differentiate one sample.
template <class T>
struct BasicControllerMemory {
  std::array<T, 6> previous_error{};  ///< GAACP, GABCP, GACCP (axial gap - set point), GRAP, GRBP, GRCP, ft
};
/// The controller's memory of one case.
using ControllerMemory = BasicControllerMemory<double>;

/// What one controller sample commands: the six currents after the limits, the supply current
/// and station A's driver-limit flags (for CNG, CPS).
template <class T>
struct BasicControllerOutput {
  CurrentVector<T> current{};  ///< IAA, IAB, IAC, IRA, IRB, IRC after limits, A
  T supply_current = T(0.0);   ///< CR, A
  mask_t<T> station_a_negative_limit = false;  ///< IAA hit NILIM (counted in CNG); per lane for a Pack
  mask_t<T> station_a_positive_limit = false;  ///< IAA hit PILIM (counted in CPS)
};
/// The controller's output for one case.
using ControllerOutput = BasicControllerOutput<double>;

template <class T, class S>
AMCD_PHYSICS void apply_current_limits(const BasicControllerParameters<S>& c, BasicControllerOutput<T>& out);

/// One controller sample at the gaps (ft), sample period DELT = `sample_period` (s): the PD law
/// above, then apply_current_limits; updates `memory` to this sample's errors.
template <class T, class S>
AMCD_PHYSICS BasicControllerOutput<T> controller_sample(const BasicControllerParameters<S>& c, double sample_period,
                                                   const Gaps<T>& gaps, BasicControllerMemory<T>& memory) {
  using std::abs;
  BasicControllerOutput<T> out;
  // Six channels at once: axial errors GA - SP, radial errors GR - 0 (the same bits as GR).
  const T measured[6] = {gaps.axial[0], gaps.axial[1], gaps.axial[2],
                         gaps.radial[0], gaps.radial[1], gaps.radial[2]};
  const S set_point[6] = {c.set_point[0], c.set_point[1], c.set_point[2], S(0.0), S(0.0), S(0.0)};
  const S position_gain[6] = {c.axial_position_gain, c.axial_position_gain, c.axial_position_gain,
                                   c.radial_position_gain, c.radial_position_gain, c.radial_position_gain};
  const S rate_gain[6] = {c.axial_rate_gain, c.axial_rate_gain, c.axial_rate_gain,
                               c.radial_rate_gain, c.radial_rate_gain, c.radial_rate_gain};
  T* previous = memory.previous_error.data();
  for (int k = 0; k < 6; ++k) {
    const T error = measured[k] - set_point[k];
    out.current[k] = -position_gain[k] * error - rate_gain[k] * (error - previous[k]) / sample_period;
    previous[k] = error;
  }
  apply_current_limits(c, out);
  return out;
}

/// The power driver and power supply limits on the six commands in out.current (in place), the
/// supply current CR and station A's limit flags (listing block 3000, after the control law).
template <class T, class S>
AMCD_PHYSICS void apply_current_limits(const BasicControllerParameters<S>& c, BasicControllerOutput<T>& out) {
  using std::abs;
  // Driver limits (per lane for a Pack: masks instead of branches, the same values).
  for (int st = 0; st < kStations; ++st) {
    T& i = out.current[kIAA + st];
    const mask_t<T> at_negative = !(i > c.negative_current_limit);
    const mask_t<T> at_positive = !at_negative && !(i < c.positive_current_limit);
    if (st == 0) {
      out.station_a_negative_limit = at_negative;
      out.station_a_positive_limit = at_positive;
    }
    assign_where(at_negative, i, T(c.negative_current_limit));
    assign_where(at_positive, i, T(c.positive_current_limit));
  }
  T cr = T(0.0);
  for (const T& i : out.current) cr += abs(i);
  const mask_t<T> supply_limited = !(cr < c.supply_current_limit);
  if (any(supply_limited)) {
    for (T& i : out.current) assign_where(supply_limited, i, T(i * c.supply_current_limit / cr));
    assign_where(supply_limited, cr, T(c.supply_current_limit));
  }
  out.supply_current = cr;
}

}  // namespace amcd
