#include "json_to_python.hpp"

#include <cstddef>

#include <pybind11/numpy.h>

namespace amcd::python {

namespace py = pybind11;
using nlohmann::json;

namespace {

bool all_numbers(const json& a) {
  for (const json& x : a)
    if (!x.is_number()) return false;
  return true;
}

/// Columns of a list of equal-length, non-empty lists of numbers; 0 if it is not one.
std::size_t matrix_columns(const json& a) {
  std::size_t columns = 0;
  for (const json& row : a) {
    if (!row.is_array() || row.empty() || !all_numbers(row)) return 0;
    if (columns == 0) columns = row.size();
    if (row.size() != columns) return 0;
  }
  return columns;
}

}  // namespace

py::object to_python(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return py::none();
    case json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float:
      return py::float_(j.get<double>());
    case json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return d;
    }
    case json::value_t::array: {
      if (!j.empty() && all_numbers(j)) {
        py::array_t<double> a(static_cast<py::ssize_t>(j.size()));
        auto v = a.mutable_unchecked<1>();
        for (std::size_t i = 0; i < j.size(); ++i) v(static_cast<py::ssize_t>(i)) = j[i].get<double>();
        return a;
      }
      if (const std::size_t columns = j.empty() ? 0 : matrix_columns(j); columns > 0) {
        py::array_t<double> a({static_cast<py::ssize_t>(j.size()), static_cast<py::ssize_t>(columns)});
        auto v = a.mutable_unchecked<2>();
        for (std::size_t r = 0; r < j.size(); ++r)
          for (std::size_t c = 0; c < columns; ++c)
            v(static_cast<py::ssize_t>(r), static_cast<py::ssize_t>(c)) = j[r][c].get<double>();
        return a;
      }
      py::list l;
      for (const json& x : j) l.append(to_python(x));
      return l;
    }
    case json::value_t::binary: {
      const auto& b = j.get_binary();
      return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
    }
    case json::value_t::discarded:
      break;
  }
  return py::none();
}

}  // namespace amcd::python
