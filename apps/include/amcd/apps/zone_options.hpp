// The ISO 14839-3 zone limits as command-line options (--iso-ab, --iso-bc, --iso-cd), shared
// by `linearize` and `tune` (the libraries validate them: linearize::IsValid(IsoZoneLimits)).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "amcd/linearize/frequency.hpp"

namespace amcd::apps {

struct ZoneOptions {
  linearize::IsoZoneLimits limits;  // peak |S| ratios
  void add(CLI::App& sub, const std::string& group) {
    sub.add_option("--iso-ab", limits.ab, "ISO 14839-3 zone A/B limit of the peak sensitivity |S| [default 3 = 9.5 dB]")
        ->group(group);
    sub.add_option("--iso-bc", limits.bc, "ISO 14839-3 zone B/C limit [default 4 = 12 dB]")->group(group);
    sub.add_option("--iso-cd", limits.cd, "ISO 14839-3 zone C/D limit [default 5 = 14 dB]")->group(group);
  }
};

}  // namespace amcd::apps
