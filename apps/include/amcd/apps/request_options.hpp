// A request's fields (optimize::visit_fields) as command-line options: each field's option,
// help and group from its RequestField, the default from the request the options are bound
// to (a default-constructed one). Scalars are bound to the request itself; a list field is one
// comma-separated text, split into the request by finish(); a bool that is true by default is
// its "--no-..." flag.
#pragma once

#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/option_checks.hpp"
#include "amcd/optimize/request_fields.hpp"

namespace amcd::apps {

template <class Request>
class RequestOptions {
 public:
  /// Adds every command-line field of `request` to `sub`; `request` must outlive the parse.
  void add(CLI::App& sub, Request& request) {
    visit_fields(request, [&](const optimize::RequestField& field, auto& value) {
      keywords_.push_back(field.keyword);
      if (!field.command_line) return;
      const std::string option = optimize::option_of(field);
      using Value = std::decay_t<decltype(value)>;
      if constexpr (std::is_same_v<Value, bool>) {
        if (value) {  // true by default: the flag turns it off
          bool& off = flags_.emplace_back(false);
          sub.add_flag(option, off, "turn off the " + field.help)->group(field.group);
          finish_.push_back([&value, &off] { value = !off; });
        } else {
          sub.add_flag(option, value, field.help)->group(field.group);
        }
      } else if constexpr (std::is_same_v<Value, std::vector<std::string>> || std::is_same_v<Value, std::vector<int>>) {
        std::string shown;
        for (const auto& item : value) shown += (shown.empty() ? "" : ",") + describe(item);
        std::string& text = lists_.emplace_back(shown);
        CLI::Option* added = sub.add_option(option, text, field.help + default_note(shown))->group(field.group);
        if (field.required) added->required();
        finish_.push_back([&value, &text, field] {
          if constexpr (std::is_same_v<Value, std::vector<std::string>>) {
            value = optimize::split_list(text);
          } else {
            value.clear();
            for (const std::string& item : optimize::split_list(text)) value.push_back(whole_number(field, item));
          }
        });
      } else {
        CLI::Option* added = sub.add_option(option, value, field.help + default_note(describe(value)))->group(field.group);
        if (field.required) added->required();
      }
    });
  }

  /// After parsing: the "--no-..." flags and the list texts into the request. Throws
  /// InputError naming the option when a list item is not of its type.
  void finish() const {
    for (const auto& step : finish_) step();
  }

  /// The fields' keywords, for with_flags (an error naming a field names its option).
  const std::vector<std::string>& keywords() const { return keywords_; }

 private:
  // A list item as a whole number, by the rule of the whole-number options (option_checks).
  static int whole_number(const optimize::RequestField& field, std::string item) {
    std::string problem = whole_number_problem(item, true);
    const long long n = problem.empty() ? std::stoll(item) : 0;
    if (problem.empty() && (n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max()))
      problem = "'" + item + "' does not fit: the range is " + std::to_string(std::numeric_limits<int>::min()) + ".." +
                std::to_string(std::numeric_limits<int>::max());
    if (!problem.empty()) throw InputError(optimize::option_of(field) + ": " + problem + " (" + field.help + ")");
    return static_cast<int>(n);
  }

  static std::string describe(const std::string& s) { return s; }
  template <class Number>
  static std::string describe(Number x) {
    if constexpr (std::is_floating_point_v<Number>) {
      if (!std::isfinite(x)) return "";
      char b[32];
      std::snprintf(b, sizeof b, "%g", x);
      return b;
    } else {
      return std::to_string(x);
    }
  }
  static std::string default_note(const std::string& shown) { return shown.empty() ? "" : " [default " + shown + "]"; }

  std::vector<std::string> keywords_;
  std::deque<bool> flags_;                     // the "--no-..." flags (a deque: stable references)
  std::deque<std::string> lists_;              // the list fields' texts
  std::vector<std::function<void()>> finish_;  // what finish() moves into the request
};

}  // namespace amcd::apps
