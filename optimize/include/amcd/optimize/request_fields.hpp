/// \file
/// A request's fields listed once. Each request (TuneRequest, FitRequest) has a
/// `visit_fields(request, visitor)` that calls `visitor(const RequestField&, value&)` for every
/// field, in order: the command line adds its options from it, the Python module its keyword
/// arguments and their defaults (a default-constructed request's values), the JSON reports
/// their `request` object, and error messages name the field's option. A field added there is
/// added to every door.
#pragma once

#include <string>
#include <type_traits>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace amcd::optimize {

/// One field of a request, as every door names it.
struct RequestField {
  std::string keyword;  ///< the struct field, the Python keyword and the JSON key: max_evaluations
  std::string help;     ///< what it is, its unit and its range (without the default)
  std::string group;    ///< the command line's help group: Tuning, Constraints, Fit
  /// The command-line option when it is not "--" + keyword with '-' for '_' (a bool field
  /// that is true by default is the flag "--no-..." which sets it false).
  std::string option = {};
  bool command_line = true;  ///< false: the command line sets it from another option
  bool required = false;     ///< no default: the command line's option is required, Python's argument positional
};

/// The command-line option of a field: its `option`, else "--" + keyword with '-' for '_'.
inline std::string option_of(const RequestField& field) {
  if (!field.option.empty()) return field.option;
  std::string name = "--" + field.keyword;
  for (char& ch : name)
    if (ch == '_') ch = '-';
  return name;
}

/// A list field's text form, "kaa,kar" -> {"kaa", "kar"}: items trimmed of spaces, empty
/// items dropped (the command line's form of a list field).
inline std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> items;
  std::size_t at = 0;
  while (at <= text.size()) {
    std::size_t comma = text.find(',', at);
    if (comma == std::string_view::npos) comma = text.size();
    std::string_view item = text.substr(at, comma - at);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (!item.empty()) items.emplace_back(item);
    at = comma + 1;
  }
  return items;
}

/// A request as JSON, {keyword: value} for every field (NaN as null).
template <class Request>
nlohmann::json request_json(const Request& request) {
  nlohmann::json j = nlohmann::json::object();
  visit_fields(request, [&](const RequestField& field, const auto& value) {
    if constexpr (std::is_same_v<std::decay_t<decltype(value)>, double>)
      j[field.keyword] = value == value ? nlohmann::json(value) : nlohmann::json(nullptr);
    else
      j[field.keyword] = value;
  });
  return j;
}

}  // namespace amcd::optimize
