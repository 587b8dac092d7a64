// The parts of a run the single-case simulator (simulator.cpp) and the batch simulator
// (batch_simulator.cpp) share: the start of a run (equilibrium, initial state, controller
// memory, statistics) and the touchdown check. Internal to amcd_model.
#pragma once

#include <array>
#include <cmath>
#include <optional>

#include "amcd/model/simulator.hpp"
#include "amcd/model/step.hpp"

namespace amcd::detail {

/// A run ready for its first sample.
struct RunStart {
  std::array<double, 3> equilibrium_gap{};  // X30 per station, ft
  StepState<double> step;                   // state, AB2's initial derivative, controller memory
  IntervalStatistics stats;                 // cleared, with the listing's initial extremes
  ControllerParameters stepped_controller;  // the set points in effect from the first sample
  double warp_limit = 0.0;                  // warp_bound(plant.warp), ft
  std::optional<blocks::DiscreteController> block_controller;  // the case's blocks at dt, if any
};

/// Validates the case (std::invalid_argument with validate_case's message) and solves its
/// equilibrium (EquilibriumError if there is none).
RunStart start_run(const SimulationCase& c);

// Largest |axial warp| any point can have, ft: |WAL*(sin2*cos(w) + cos2*sin(w))| <= sqrt(2)*|WAL|
// (1.5 is used), plus each extra harmonic's amplitude. Computed once per run.
inline double warp_bound(const WarpParameters& w) {
  double b = 1.5 * std::abs(w.axial_amplitude);
  for (int h = 0; h < w.harmonic_count; ++h) b += std::abs(w.harmonics[h].amplitude);
  return b;
}

// True when every axial gap is inside (-limit, limit) and every gap is finite; else fills
// the event. Fast path: each axial gap is RM*(TH1*a + TH2*b) + X3 + warp with |a|, |b| <= 1
// and |warp| <= warp_bound, so a bound on the state clears all fifteen at once.
// Not inlined: the hot loop of simulate() is faster calling it (measured, 219 against 246 ms on g2).
[[gnu::noinline]] inline bool gaps_clear(const PlantParameters& plant, const StateVector<double>& x, const Gaps<double>& gaps,
                double warp_limit, double limit, TouchdownEvent& event) {
  const double bound = std::abs(x[kX3]) + plant.rim.radius * (std::abs(x[kTH1]) + std::abs(x[kTH2])) + warp_limit +
                       0.0 * (x[kX1] + x[kX2]) + 0.0 * gaps.radial[0];
  if (bound * (1.0 + 1e-12) < limit) return true;  // NaN or Inf anywhere fails this
  for (int st = 0; st < kStations; ++st)
    for (int p = 0; p < kPointsPerStation; ++p) {
      const double g = p == kCentrePoint ? gaps.axial[st]
                                         : gaps.segment[st * kSegmentsPerStation + (p < 2 ? p : p - 1)];
      if (!(std::abs(g) < limit)) {
        event.station = st;
        event.point = p;
        event.gap = g;
        return false;
      }
    }
  for (double g : gaps.radial)
    if (!std::isfinite(g)) {
      event.station = -1;  // a radial gap is non-finite
      event.gap = g;
      return false;
    }
  return true;
}

inline bool finite_state(const StateVector<double>& x) {
  for (double v : x)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace amcd::detail
