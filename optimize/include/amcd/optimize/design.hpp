/// \file
/// Design variables of a tuning: the listing's gains and set points, each with bounds.
///
///     kaa  KAA axial position gain, A/ft        kar  KAR axial rate gain, A s/ft
///     kra  KRA radial position gain, A/ft       krr  KRR radial rate gain, A s/ft
///     set_point (all stations), set_point_a, set_point_b, set_point_c: SPA.., inches
///
/// The optimizers work in a unit box: gains on a log scale (they span decades), set points
/// linearly.
#pragma once

#include <string>
#include <vector>

#include "amcd/model/parameters.hpp"

/// Design and analysis by many nonlinear runs, library amcd::optimize: tuning the controller's
/// gains and set points (design variables, metrics and objectives, a bounded derivative-free
/// minimizer, the tuner), fitting the rim warp to measured data, and grid and Monte Carlo
/// studies. Values at this level are in report and file units (inches for lengths, degrees for
/// phases, the listing's units otherwise); rpm in rev/min.
namespace amcd::optimize {

/// One design variable of a tuning: its name, what it is, and its search bounds.
struct DesignVariable {
  std::string name;        ///< as on the command line and in the JSON (underscores)
  std::string description; ///< with the listing's symbol and unit
  /// The search range, in report units (A/ft, A s/ft, in).
  ///@{
  double lower = 0.0, upper = 0.0;
  ///@}
  bool logarithmic = false;  ///< searched on a log scale (the gains), else linearly
  bool axial = true;       ///< affects the axial loops (else the radial ones)
};

/// All variables a tuning may use, with the default bounds (a hardware engineer's ranges).
const std::vector<DesignVariable>& design_variables();

/// Parses "kaa,kar,set-point-a" (dashes or underscores). Throws std::invalid_argument naming
/// the bad entry and the known names.
/// A controller block's field by name ("axial.notch.frequency", "radial.pid.ki", "axial.pd.kar")
/// is a design variable too when `base` has controller blocks; its default bounds come from its
/// value in `base` (see design.cpp), and a field at 0 needs --bounds.
std::vector<DesignVariable> parse_design_variables(const std::string& list, const SimulationCase* base = nullptr);

/// Applies "kaa=3000:12000,kar=10:80" to the chosen variables' bounds; throws std::invalid_argument.
void apply_bounds(const std::string& spec, std::vector<DesignVariable>& variables);

/// Value of a variable in a case, report units (get_case_parameter).
double get_variable(const SimulationCase& c, const std::string& name);
/// Sets a variable in a case, report units (set_case_parameter; throws ParameterError).
void set_variable(SimulationCase& c, const std::string& name, double value);

/// Unit-box coordinate (0..1, clamped) of a value in report units: log scale for a logarithmic
/// variable, else linear between its bounds.
double to_unit(const DesignVariable& v, double value);
/// The value (report units) at a unit-box coordinate (clamped to 0..1): to_unit's inverse.
double from_unit(const DesignVariable& v, double unit);

/// The seven values every report lists: kaa, kar, kra, krr, set_point_a, set_point_b, set_point_c.
const std::vector<std::string>& reported_variables();

}  // namespace amcd::optimize
