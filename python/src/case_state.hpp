// A case's controller blocks as case-file text, and a case's exact state for pickling.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "amcd/model/parameters.hpp"

namespace amcd::python {

/// The case's controller blocks as the TOML text of a case file's [controller.*] tables (file
/// units, numbers that read back as the same text), "" without blocks. Each group is one
/// [controller.GROUP] table when its three loops agree, else one table a station.
std::string controller_toml(const SimulationCase& c);

/// The case as a tuple for pickle: the plant, controller and run parameters as their bytes and
/// the controller blocks field by field, so a round trip is exact (the same build only).
pybind11::tuple case_state(const SimulationCase& c);
/// The case a case_state tuple holds; ValueError for a tuple of another shape or build.
SimulationCase case_from_state(const pybind11::tuple& state);

}  // namespace amcd::python
