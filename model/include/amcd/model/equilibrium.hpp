/// \file
/// Secant-solved axial equilibrium (listing block 1000, statement function FCNY).
/// With the rim level and centred, each station's four segments share its centre gap Z
/// and its PD command I = KAA*(SP - Z) (rate term zero at rest); the station carries a
/// third of the weight, so for the listing's common set point
///
///     FCNY(Z) = 12*K1*[((IBIAS + KAA*(SP-Z))/(XBARO-Z))^2 - ((IBIAS - KAA*(SP-Z))/(XBARO+Z))^2] - WEIGHT = 0.
///
/// Solved by the listing's secant iteration from Z = 0.010 and 0.020 in to |FCNY| <= 1e-10 lb.
#pragma once

#include <stdexcept>
#include "amcd/model/errors.hpp"
#include <string>

#include "amcd/model/parameters.hpp"

namespace amcd {

/// No equilibrium: the secant solve does not converge (the rim cannot be held): bad input.
class EquilibriumError : public InputError {
 public:
  using InputError::InputError;
};

/// FCNY(Z) for one station's set point (ft) at centre gap `gap` (ft), lb (12 segments' force
/// minus the weight).
double equilibrium_residual(const PlantParameters& plant, const ControllerParameters& controller,
                            double set_point, double gap);

/// The secant solve's result: the equilibrium gap X30 as a double plus its low part.
struct EquilibriumSolution {
  double gap = 0.0;        ///< X30, ft (rounded to double)
  double gap_low = 0.0;    ///< X30 - gap, ft: the rest of the 16-byte solution
  double residual = 0.0;   ///< FCNY at the solution, lb
  int iterations = 0;      ///< secant iterations taken
};

/// The listing's secant solve of FCNY(Z) = 0 for one station's set point (ft), at most
/// `max_iterations` iterations; throws EquilibriumError if it does not converge.
EquilibriumSolution solve_equilibrium_gap(const PlantParameters& plant,
                                          const ControllerParameters& controller,
                                          double set_point, int max_iterations = 200);

}  // namespace amcd
