/// \file
/// Integrators of the plant between controller samples, currents held.
///  - Adams-Bashforth 2 (the listing, block 7000): y += h*(3*f_n - f_{n-1})/2, the first
///    step using the initial derivatives as f_{-1}.
///  - Classical Runge-Kutta 4: y += h/6*(k1 + 2 k2 + 2 k3 + k4).
#pragma once

#include "amcd/model/state.hpp"

namespace amcd {

/// AB2 update of y with the current and previous derivatives; the listing's arithmetic order.
/// Templated on the scalar so the linearization can differentiate a step.
/// `derivative` is f_n, `previous_derivative` f_{n-1} (both at the state's layout), `h` the step, s.
template <class T>
AMCD_PHYSICS void adams_bashforth2_step(StateVector<T>& y, const StateVector<T>& derivative,
                                  const StateVector<T>& previous_derivative, double h) {
  for (std::size_t i = 0; i < kStateSize; ++i)
    y[i] = y[i] + h * (3.0 * derivative[i] - previous_derivative[i]) / 2.0;
}

/// One RK4 step of y' = f(y) from y, given k1 = f(y), step `h` (s). f(state, derivative) fills
/// the derivative and returns false to abort (touchdown); the step then returns false with y
/// unchanged, else true with y advanced.
/// Forced inline: the batch's packs (lanes in lock-step) run faster with the stages inlined.
template <class T, class F>
AMCD_PHYSICS bool runge_kutta4_step_inlined(StateVector<T>& y, const StateVector<T>& k1, double h, F&& f) {
  StateVector<T> stage, k2, k3, k4;
  for (std::size_t i = 0; i < kStateSize; ++i) stage[i] = y[i] + 0.5 * h * k1[i];
  if (!f(stage, k2)) return false;
  for (std::size_t i = 0; i < kStateSize; ++i) stage[i] = y[i] + 0.5 * h * k2[i];
  if (!f(stage, k3)) return false;
  for (std::size_t i = 0; i < kStateSize; ++i) stage[i] = y[i] + h * k3[i];
  if (!f(stage, k4)) return false;
  for (std::size_t i = 0; i < kStateSize; ++i)
    y[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return true;
}

/// The same step as runge_kutta4_step_inlined, left to the compiler's inlining: the single-case
/// run (double) is faster so (g2 RK4, measured: forcing it inline cost about 18 %).
template <class T, class F>
bool runge_kutta4_step(StateVector<T>& y, const StateVector<T>& k1, double h, F&& f) {
  return runge_kutta4_step_inlined(y, k1, h, f);
}

}  // namespace amcd
