// The picture of a spin-up (`amcd simulate --plot`): station A's gap statistics and the supply
// current per print interval against the spin rate.
#pragma once

#include <string>
#include <vector>

#include "amcd/model/simulator.hpp"

namespace amcd::apps {

/// The gnuplot script drawing `rows` (the run's print intervals; the one-sample row at TIME = 0
/// is left out) into `file`: above, GPPP and GPRMS (in); below, CRBAR and CRU (A) with the
/// supply limit CRLIM `supply_limit` (A); RPM (rev/min) on both x axes. `title` heads it.
std::string simulate_plot_script(const std::vector<IntervalRow>& rows, double supply_limit, const std::string& title,
                                 const std::string& file);

}  // namespace amcd::apps
