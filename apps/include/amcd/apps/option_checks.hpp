// Checks every subcommand's options share, added to each option by its type after the
// subcommands are registered: a number option takes a finite number, a whole-number option a
// decimal whole number that fits, a text option (a file name, a list) a non-empty value.
// Without them CLI11 takes "nan" and "inf" for numbers, reads "-1" as 2^64 - 1 and
// "18446744073709551616" as 2^64 - 1 for an unsigned option, "010" as 8 (octal) and "0x10"
// as 16, and an empty file name as "not given".
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace amcd::apps {

/// Adds the checks to every option of `app`'s subcommands (and of `app`): FLOAT options refuse
/// NaN, infinities and overflow; INT and UINT options take decimal digits only (a sign for INT;
/// leading zeros are decimal, "010" is ten) within the 64-bit range (CLI11 then checks the
/// option's own type); TEXT options refuse "".
void add_option_checks(CLI::App& app);

/// Why `text` is not a decimal whole number within the 64-bit range (signed or not), or "" when
/// it is; then `text` is normalized to its digits without leading zeros (a '-' for a negative).
/// The rule add_option_checks applies to INT and UINT options.
std::string whole_number_problem(std::string& text, bool is_signed);

/// `text` with every control character (and DEL) written as \n, \t, \r or \xNN, and bytes
/// that are not UTF-8 as \xNN: one line, safe on a terminal.
std::string printable(const std::string& text);

}  // namespace amcd::apps
