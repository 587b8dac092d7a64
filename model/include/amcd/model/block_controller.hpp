/// \file
/// One controller sample with the case's controller blocks in place of the listing's
/// PD: each of the six station loops runs its blocks (controller_blocks.hpp) on its error, then
/// the listing's driver and supply limits act as in controller_sample (block 3000), then each
/// axial zero_power block moves its station's set point with the current actually applied.
///  - axial loop   e = GA - SP   (SP: the zero_power block's set point, or SPA/SPB/SPC)   [ft]
///  - radial loop  e = GR                                                                 [ft]
///  - command      I = loop(e), measured spin OMG3 = H3/INA3 and TH3 for scheduled blocks  [A]
///
/// A PID's anti-windup range is the driver's [NILIM, PILIM] (axial) narrowed by the supply's
/// headroom CRLIM - sum |I| of the other five commands of the previous sample.
#pragma once

#include <algorithm>
#include <cmath>

#include "amcd/model/controller.hpp"
#include "amcd/model/controller_blocks.hpp"
#include "amcd/model/parameters.hpp"
#include "amcd/model/state.hpp"

namespace amcd {

/// The block controller's memory: the loops' states and the previous sample's applied currents
/// (for the supply headroom).
template <class T>
struct BlockControllerMemory {
  blocks::ControllerBlockState<T> loops{};  ///< the six loops' block states and set points
  CurrentVector<T> previous_current{};  ///< IAA..IRC of the previous sample, after limits, A
};

/// The set point a loop's error is measured from (ft): its zero_power block's, or the case's
/// set point of `station` (0..2).
template <class T, class S>
AMCD_PHYSICS T loop_set_point(const blocks::DiscreteLoop& loop, const blocks::LoopState<T>& s,
                              const BasicControllerParameters<S>& c, int station) {
  if (loop.has_zero_power) return s.zero_power.x[0];
  return T(c.set_point[station]);
}

/// One sample of the block controller at the gaps (ft), the measured spin rate OMG3 (rad/s) and
/// the rim angle TH3 (rad): the six currents after the limits (A); updates `memory`.
/// `two_per_rev`: the warp's sin, cos(2*TH3) of this sample, for 2/rev synchronous blocks.
template <class T, class S>
AMCD_PHYSICS BasicControllerOutput<T> block_controller_sample(const BasicControllerParameters<S>& c,
                                                              const blocks::DiscreteController& controller,
                                                              const Gaps<T>& gaps, const T& spin_rate,
                                                              const T& rim_angle, BlockControllerMemory<T>& memory,
                                                              const blocks::TwoPerRev<T>* two_per_rev = nullptr) {
  using std::abs;
  BasicControllerOutput<T> out;
  T previous_total = T(0.0);
  for (const T& i : memory.previous_current) previous_total += abs(i);
  const double inf = std::numeric_limits<double>::infinity();
  blocks::SynchronousShared<T> shared;  // the synchronous blocks' sin and cos, once per sample
  for (int k = 0; k < blocks::kLoops; ++k) {
    const blocks::DiscreteLoop& loop = controller.loops[k];
    blocks::LoopState<T>& s = memory.loops.loops[k];
    const bool axial = k < kStations;
    const T error = axial ? T(gaps.axial[k] - loop_set_point(loop, s, c, k)) : gaps.radial[k - kStations];
    blocks::BlockInputs<T> in;
    in.spin_rate = spin_rate;
    in.rim_angle = rim_angle;
    in.shared = &shared;
    in.two_per_rev = two_per_rev;
    // The supply's headroom for this loop: CRLIM less the other commands (previous sample).
    const T headroom = T(c.supply_current_limit) - (previous_total - abs(memory.previous_current[k]));
    const T bound = blocks::max_of(headroom, T(0.0));
    in.command_max = axial ? blocks::select(bound < T(c.positive_current_limit), bound, T(c.positive_current_limit))
                           : blocks::select(bound < T(inf), bound, T(inf));
    const T negative_bound = -bound;
    in.command_min = axial ? blocks::select(T(c.negative_current_limit) < negative_bound, negative_bound,
                                            T(c.negative_current_limit))
                           : negative_bound;
    out.current[k] = blocks::loop_step(loop, s, error, in);
  }
  apply_current_limits(c, out);
  // Zero-power outer loops: the set point for the next sample, from the current applied now.
  for (int st = 0; st < kStations; ++st) {
    const blocks::DiscreteLoop& loop = controller.loops[st];
    if (loop.has_zero_power)
      blocks::zero_power_step(loop.zero_power.zero_power, loop.zero_power.sample_period,
                              memory.loops.loops[st].zero_power, out.current[st]);
  }
  memory.previous_current = out.current;
  return out;
}

}  // namespace amcd
