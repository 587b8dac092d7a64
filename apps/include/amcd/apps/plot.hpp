// Pictures for people: a gnuplot script piped to gnuplot (PNG output).
#pragma once

#include <string>
#include <vector>

namespace amcd::apps {

/// Runs gnuplot on `script`. Returns "" on success, else what went wrong (gnuplot missing,
/// gnuplot's error). A failed plot never loses data: the tables are written first.
std::string run_gnuplot(const std::string& script);

/// A path quoted for a gnuplot string literal.
std::string gnuplot_quote(const std::string& path);

/// The legend entries a gnuplot script draws: the non-empty `title '...'` of every curve of
/// its `plot` commands, in order (`notitle` curves and `set title` lines are not entries).
std::vector<std::string> gnuplot_legend(const std::string& script);

}  // namespace amcd::apps
