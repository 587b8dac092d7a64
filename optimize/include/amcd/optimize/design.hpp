// Design variables of a tuning: the listing's gains and set points, each with bounds.
//   kaa  KAA axial position gain, A/ft        kar  KAR axial rate gain, A s/ft
//   kra  KRA radial position gain, A/ft       krr  KRR radial rate gain, A s/ft
//   set_point (all stations), set_point_a, set_point_b, set_point_c: SPA.., inches
// The optimizers work in a unit box: gains on a log scale (they span decades), set points
// linearly.
#pragma once

#include <string>
#include <vector>

#include "amcd/model/parameters.hpp"

namespace amcd::optimize {

struct DesignVariable {
  std::string name;        // as on the command line and in the JSON (underscores)
  std::string description; // with the listing's symbol and unit
  double lower = 0.0, upper = 0.0;  // in report units (A/ft, A s/ft, in)
  bool logarithmic = false;
  bool axial = true;       // affects the axial loops (else the radial ones)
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

/// Value of a variable in a case, report units; and setting it.
double get_variable(const SimulationCase& c, const std::string& name);
void set_variable(SimulationCase& c, const std::string& name, double value);

/// Unit-box coordinate of a value and back.
double to_unit(const DesignVariable& v, double value);
double from_unit(const DesignVariable& v, double unit);

/// The seven values every report lists: kaa, kar, kra, krr, set_point_a, set_point_b, set_point_c.
const std::vector<std::string>& reported_variables();

}  // namespace amcd::optimize
