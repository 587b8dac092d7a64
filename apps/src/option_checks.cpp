#include "amcd/apps/option_checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace amcd::apps {

namespace {

std::string shown(const std::string& text) { return "'" + printable(text) + "'"; }

/// A finite number, as std::strtod reads it whole.
std::string finite_number(std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) return shown(text) + " is not a number";
  if (!std::isfinite(v) || (errno == ERANGE && std::abs(v) > 1.0))
    return shown(text) + " is not a finite number (NaN, infinities and values beyond +-1.8e308 mean nothing here)";
  return "";
}

void add_checks(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_size() == 0) continue;  // a flag
    const std::string type = option->get_type_name();
    if (type.rfind("FLOAT", 0) == 0) {
      option->transform(CLI::Validator([](std::string& s) { return finite_number(s); }, ""));
    } else if (type.rfind("UINT", 0) == 0) {
      option->transform(CLI::Validator([](std::string& s) { return whole_number_problem(s, false); }, ""));
    } else if (type.rfind("INT", 0) == 0) {
      option->transform(CLI::Validator([](std::string& s) { return whole_number_problem(s, true); }, ""));
    } else if (type.rfind("TEXT", 0) == 0) {
      option->check(CLI::Validator(
          [](std::string& s) {
            return s.empty() ? std::string("an empty value (give a value, or leave the option out)") : std::string();
          },
          ""));
    }
  }
  for (CLI::App* sub : app.get_subcommands({})) add_checks(*sub);
}

}  // namespace

// Normalized so that CLI11's base-detecting conversion reads it as decimal.
std::string whole_number_problem(std::string& text, bool is_signed) {
  std::size_t at = 0;
  bool negative = false;
  if (at < text.size() && (text[at] == '+' || (is_signed && text[at] == '-'))) negative = text[at++] == '-';
  const std::string range = is_signed ? "-9223372036854775808..9223372036854775807" : "0..18446744073709551615";
  if (at == text.size()) return shown(text) + " is not a whole number";
  for (std::size_t i = at; i < text.size(); ++i)
    if (text[i] < '0' || text[i] > '9') {
      if (!is_signed && i == at && text[i] == '-') return shown(text) + " is negative; it must be a whole number in " + range;
      return shown(text) + " is not a whole number (decimal digits only)";
    }
  std::string digits = text.substr(at);
  digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size() - 1));
  errno = 0;
  if (is_signed) (void)std::strtoll((negative ? "-" + digits : digits).c_str(), nullptr, 10);
  else (void)std::strtoull(digits.c_str(), nullptr, 10);
  if (errno == ERANGE) return shown(text) + " does not fit: the range is " + range;
  text = (negative && digits != "0" ? "-" : "") + digits;
  return "";
}


void add_option_checks(CLI::App& app) { add_checks(app); }

std::string printable(const std::string& text) {
  static const char* const hex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(text[i]);
    if (ch == '\n') out += "\\n";
    else if (ch == '\t') out += "\\t";
    else if (ch == '\r') out += "\\r";
    else if (ch < 0x20 || ch == 0x7f) out += std::string("\\x") + hex[ch >> 4] + hex[ch & 15];
    else if (ch < 0x80) out += static_cast<char>(ch);
    else {
      // A UTF-8 sequence is kept whole; a stray byte is escaped.
      std::size_t length = ch >= 0xf0 && ch < 0xf5 ? 4 : ch >= 0xe0 ? 3 : ch >= 0xc2 && ch < 0xe0 ? 2 : 0;
      if (ch >= 0xf5) length = 0;
      bool valid = length > 0 && i + length <= text.size();
      for (std::size_t k = 1; valid && k < length; ++k) valid = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
      if (valid) {
        out.append(text, i, length);
        i += length - 1;
      } else {
        out += std::string("\\x") + hex[ch >> 4] + hex[ch & 15];
      }
    }
  }
  return out;
}

}  // namespace amcd::apps
