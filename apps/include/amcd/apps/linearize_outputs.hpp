// What `amcd linearize` writes besides its report: the frequency-response table, the gnuplot
// scripts of its pictures (Bode, sensitivity, Nyquist; continuous and sampled loops side by
// side, the data inline, so no picture depends on a table's header), and the MATLAB/Octave
// script of its linear models. The numbers come from linearize::LinearizationReport; these
// functions only format them.
#pragma once

#include <cstdio>
#include <string>

#include "amcd/linearize/report.hpp"

namespace amcd::apps {

/// The --sensitivity CSV: one row per frequency of the grid; for each model (sampled, then
/// continuous) and loop the columns S_<model>_<loop>, L_<model>_<loop> (|S|, |L|), then the
/// complex loop gain and sensitivity of each (L_db_, L_phase_deg_, L_re_, L_im_, S_db_,
/// S_phase_deg_, S_re_, S_im_). A first line starting with '#' says what they are.
void write_frequency_response_csv(std::FILE* f, const linearize::LinearizationReport& report);

/// "500 rpm, dt 0.5 ms" (with the integrator when it is not the listing's).
std::string plot_title_conditions(const linearize::LinearizationReport& report);

/// gnuplot scripts writing a PNG to `png`.
/// Bode: magnitude (dB) and phase (deg, unwrapped) of every station loop's L versus frequency.
std::string bode_plot_script(const linearize::LinearizationReport& report, const std::string& png);
/// |S| in dB with the ISO 14839-3 zone limits (A/B, B/C, C/D) as horizontal lines.
std::string sensitivity_plot_script(const linearize::LinearizationReport& report, const std::string& png);
/// Nyquist: L for positive (solid) and negative (dashed, no legend entry) frequencies, the
/// critical point -1 and the |S|-peak circle of radius 1/max|S| around it (the worst loop's).
std::string nyquist_plot_script(const linearize::LinearizationReport& report, const std::string& png);

/// The --matlab script: ss objects plant_continuous, plant_sampled (currents in, gaps out) and
/// the station loops L_continuous.axial_A .. L_sampled.radial_C, names and sample time set;
/// runs in MATLAB (Control System Toolbox) and GNU Octave (pkg load control).
std::string matlab_script(const linearize::LinearizationReport& report);

}  // namespace amcd::apps
