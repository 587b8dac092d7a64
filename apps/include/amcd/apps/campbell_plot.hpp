// The picture of a Campbell sweep (`amcd campbell --plot`).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "amcd/linearize/campbell.hpp"

namespace amcd::apps {

/// What the picture draws of one sweep point's mode: rev/min, Hz, damping ratio.
struct PlotSample {
  double rpm, frequency_hz, damping;
};

/// The gnuplot script of the Campbell diagram: one column per model, frequency above, damping
/// below; a line per tracked mode (forward whirl reds, backward blues, no whirl greens),
/// excitation lines n x rev dashed, crossings circled, peak responses as vertical lines. Forward
/// lines are drawn wider, so a backward line of the same damping (the continuous tilt pair) shows both.
std::string campbell_script(const linearize::CampbellResult& r, const std::array<std::map<int, std::vector<PlotSample>>, 3>& lines,
                            const std::array<std::vector<PlotSample>, 3>& real_poles, bool show_real_poles,
                            const std::string& png);

}  // namespace amcd::apps
