// One converter from the libraries' JSON reports (the documents `amcd ... --json` writes) to
// Python objects: objects -> dict (in the document's key order), strings, bools, null -> None,
// integers -> int, other numbers -> float, and rectangular arrays of numbers -> float64 numpy
// arrays (a list of numbers -> 1-D, a list of equal-length lists of numbers -> 2-D). Any other
// array (strings, objects, ragged or mixed, empty) stays a list.
#pragma once

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

namespace amcd::python {

pybind11::object to_python(const nlohmann::json& j);

}  // namespace amcd::python
