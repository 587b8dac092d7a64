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
#include "amcd/model/geometry.hpp"
#include "amcd/model/parameters.hpp"
#include "amcd/model/state.hpp"

namespace amcd {

/// The block controller's memory: the loops' states and the previous sample's applied currents
/// (for the supply headroom).
template <class T>
struct BlockControllerMemory {
  blocks::ControllerBlockState<T> loops{};  ///< the six loops' block states and set points
  CurrentVector<T> previous_current{};  ///< IAA..IRC of the previous sample, after limits, A
  std::array<T, 2> tilt_previous{};     ///< the cross feedback's previous tilt errors q_x, q_y, ft
};

/// Puts the block controller at rest as a run starts, for the loops' starting errors (ft; the
/// listing's GAACP.. GRCP) and the axial set points (ft): each loop (or modal chain, on the modal
/// errors) at rest, the previous currents its at-rest commands, the cross feedback's tilts.
void start_blocks_at_rest(const blocks::DiscreteController& bc, const std::array<double, 6>& error,
                          const std::array<double, 3>& set_point, BlockControllerMemory<double>& bm);

/// The set point a loop's error is measured from (ft): its zero_power block's, or the case's
/// set point of `station` (0..2).
template <class T, class S>
AMCD_PHYSICS T loop_set_point(const blocks::DiscreteLoop& loop, const blocks::LoopState<T>& s,
                              const BasicControllerParameters<S>& c, int station) {
  if (loop.has_zero_power) return s.zero_power.x[0];
  return T(c.set_point[station]);
}

/// The block controller's inputs to a loop k (0..5) of this sample: the spin, the rim angle, the
/// shared terms, and the PID's range (the driver limits narrowed by the supply's headroom).
template <class T, class S>
AMCD_PHYSICS blocks::BlockInputs<T> loop_inputs(const BasicControllerParameters<S>& c, int k, const T& spin_rate,
                                                const T& rim_angle, const BlockControllerMemory<T>& memory,
                                                const T& previous_total, blocks::SynchronousShared<T>* shared,
                                                const blocks::TwoPerRev<T>* two_per_rev) {
  using std::abs;
  const double inf = std::numeric_limits<double>::infinity();
  const bool axial = k < kStations;
  blocks::BlockInputs<T> in;
  in.spin_rate = spin_rate;
  in.rim_angle = rim_angle;
  in.shared = shared;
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
  return in;
}

/// The modal chains' commands (A) on the axial errors e (ft), mapped to the three axial currents
/// (i_s = u_t + a_s*u_x + b_s*u_y). A chain's PID range is the drivers' [NILIM, PILIM].
template <class T, class S>
AMCD_PHYSICS void modal_commands(const BasicControllerParameters<S>& c, const blocks::DiscreteController& controller,
                                 const std::array<T, kStations>& e, blocks::BlockInputs<T> in,
                                 BlockControllerMemory<T>& memory, BasicControllerOutput<T>& out) {
  const std::array<T, blocks::kModes> q = blocks::modal_errors(e, geometry().sqrt3);
  in.command_min = T(c.negative_current_limit);
  in.command_max = T(c.positive_current_limit);
  std::array<T, blocks::kModes> u;
  for (int m = 0; m < blocks::kModes; ++m) u[m] = blocks::loop_step(controller.loops[m], memory.loops.loops[m], q[m], in);
  for (int st = 0; st < kStations; ++st) {
    const auto& w = controller.to_station[st];
    out.current[st] = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
  }
}

/// The cross feedback's currents added to the axial commands (A): c_x = gain*sign*OMG3*dq_y/dt,
/// c_y = -gain*sign*OMG3*dq_x/dt on the modal tilt errors q (ft), through i_s += a_s*c_x + b_s*c_y;
/// the tilts' previous errors move on.
template <class T>
AMCD_PHYSICS void cross_feedback_commands(const blocks::DiscreteController& controller, const std::array<T, kStations>& e,
                                          const T& spin_rate, double dt, BlockControllerMemory<T>& memory,
                                          BasicControllerOutput<T>& out) {
  const std::array<T, blocks::kModes> q = blocks::modal_errors(e, geometry().sqrt3);
  const double k = controller.cross.gain * controller.cross.sign;  // A*s^2/ft
  const T cx = (k * spin_rate) * ((q[2] - memory.tilt_previous[1]) / dt);
  const T cy = -(k * spin_rate) * ((q[1] - memory.tilt_previous[0]) / dt);
  for (int st = 0; st < kStations; ++st)
    out.current[st] = out.current[st] + (cx * controller.to_station[st][1] + cy * controller.to_station[st][2]);
  memory.tilt_previous = {q[1], q[2]};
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
  blocks::SynchronousShared<T> shared;  // the synchronous blocks' sin and cos, once per sample
  std::array<T, kStations> axial_error;
  for (int st = 0; st < kStations; ++st)
    axial_error[st] = T(gaps.axial[st] - loop_set_point(controller.loops[st], memory.loops.loops[st], c, st));
  for (int k = controller.modal ? kStations : 0; k < blocks::kLoops; ++k) {
    const blocks::BlockInputs<T> in =
        loop_inputs(c, k, spin_rate, rim_angle, memory, previous_total, &shared, two_per_rev);
    const T error = k < kStations ? axial_error[k] : gaps.radial[k - kStations];
    out.current[k] = blocks::loop_step(controller.loops[k], memory.loops.loops[k], error, in);
  }
  if (controller.modal)
    modal_commands(c, controller, axial_error,
                   loop_inputs(c, 0, spin_rate, rim_angle, memory, previous_total, &shared, two_per_rev), memory, out);
  if (controller.cross_feedback)
    cross_feedback_commands(controller, axial_error, spin_rate, controller.loops[0].path[0].sample_period, memory, out);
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
