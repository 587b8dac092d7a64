#include "amcd/apps/linearize_outputs.hpp"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <sstream>

#include "amcd/apps/output_files.hpp"
#include "amcd/apps/plot.hpp"

namespace amcd::apps {

namespace lin = amcd::linearize;

namespace {

using Complex = std::complex<double>;

double db(double ratio) { return 20.0 * std::log10(ratio); }

/// "axial A" -> "axial_A".
std::string identifier(std::string name) {
  for (char& ch : name)
    if (ch == ' ') ch = '_';
  return name;
}

/// The shortest "%.Ng", N >= 6, that reads back as v (0.0005, not 0.00050000000000000001).
/// No N below the shortest round-trip digit count (std::to_chars') can read back, so the
/// search starts there: one or two tries instead of up to twelve.
std::string number(double v) {
  if (v == 0.0) v = 0.0;  // no "-0"
  char b[40];
  int shortest = 6;
  if (std::isfinite(v)) {
    const auto [end, error] = std::to_chars(b, b + sizeof b, v, std::chars_format::scientific);
    if (error == std::errc()) {
      shortest = 0;
      for (const char* c = b; c != end && *c != 'e'; ++c) shortest += std::isdigit(static_cast<unsigned char>(*c)) != 0;
    }
  }
  for (int digits = std::max(6, shortest); digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

/// Phase in degrees made continuous along the grid (steps of 360 removed), as MATLAB's bode draws it.
std::vector<double> unwrapped(const std::vector<double>& phase_deg) {
  std::vector<double> out(phase_deg.size());
  double shift = 0.0;
  for (std::size_t i = 0; i < phase_deg.size(); ++i) {
    if (i > 0) {
      const double step = phase_deg[i] + shift - out[i - 1];
      shift -= 360.0 * std::round(step / 360.0);
    }
    out[i] = phase_deg[i] + shift;
  }
  return out;
}

// Loop styles: the axial loops in blues, the radial in reds; B dashed, C dotted (the three
// stations of an axis may coincide by symmetry, the styles keep them visible).
const char* const kColour[6] = {"#1f77b4", "#17becf", "#2c3e91", "#d62728", "#ff7f0e", "#9467bd"};
const char* const kDash[6] = {"1", "2", "3", "1", "2", "4"};
const char* const kWidth[6] = {"3", "2", "2", "3", "2", "2"};

std::string style(int k, bool thin = false) {
  return std::string("with lines lw ") + (thin ? "1" : kWidth[k]) + " dt " + kDash[k] + " lc rgb '" + kColour[k] + "'";
}

std::string title(const std::string& text) { return "title " + gnuplot_quote(text); }

/// A datablock $name: frequency, then per loop (column 2+5k ..): |L| dB, phase (unwrapped, deg),
/// |S| dB, Re L, Im L.
std::string data_block(const std::string& name, const std::vector<lin::LoopResponse>& loops) {
  std::ostringstream s;
  s << "$" << name << " << EOD\n";
  std::vector<std::vector<double>> phase;
  for (const auto& l : loops) phase.push_back(unwrapped(l.loop_phase_deg));
  for (std::size_t i = 0; i < loops[0].frequency_hz.size(); ++i) {
    s << number(loops[0].frequency_hz[i]);
    for (std::size_t k = 0; k < loops.size(); ++k) {
      const Complex L = loops[k].loop_response[i];
      s << ' ' << number(db(std::abs(L))) << ' ' << number(phase[k][i]) << ' ' << number(db(loops[k].sensitivity[i]))
        << ' ' << number(L.real()) << ' ' << number(L.imag());
    }
    s << '\n';
  }
  s << "EOD\n";
  return s.str();
}

/// The frequency axis: the grid's range, 0.01 Hz to the Nyquist frequency.
std::string frequency_range(const lin::LinearizationReport& r) {
  const auto& grid = r.loops_sampled[0].frequency_hz;
  return "set xrange [" + number(grid.front()) + ":" + number(grid.back()) + "]\n";
}

std::string header(const lin::LinearizationReport& r, const std::string& png, int width, int height) {
  return "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height) +
         " font 'Sans,10'\nset output " + gnuplot_quote(png) + "\n" + data_block("continuous", r.loops_continuous) +
         data_block("sampled", r.loops_sampled);
}

const char* const kModels[2] = {"continuous", "sampled"};
const char* const kModelTitles[2] = {"continuous loop (analog PD)", "sampled loop (ZOH plant, the listing's PD)"};

const std::vector<lin::LoopResponse>& loops_of(const lin::LinearizationReport& r, int model) {
  return model == 0 ? r.loops_continuous : r.loops_sampled;
}

/// plot for each loop of `model`: column `column(k)` against `x(k)`.
template <class Using>
std::string loop_curves(const lin::LinearizationReport& r, int model, Using&& using_columns, bool titled = true,
                        bool thin = false) {
  std::string out;
  const auto& loops = loops_of(r, model);
  for (std::size_t k = 0; k < loops.size(); ++k) {
    if (!out.empty()) out += ", ";
    out += std::string("$") + kModels[model] + " using " + using_columns(static_cast<int>(k)) + " " +
           style(static_cast<int>(k), thin) + " " +
           (titled ? title(loops[k].loop) : std::string("notitle"));
  }
  return out;
}

std::string column(int c) { return "(column(" + std::to_string(c) + "))"; }

}  // namespace

std::string plot_title_conditions(const lin::LinearizationReport& r) {
  std::string s = plot_number(r.options.rpm) + " rpm, dt " + plot_number(r.models.dt * 1e3) + " ms";
  if (r.models.integrator != Integrator::kAdamsBashforth2 || r.models.substeps != 1)
    s += std::string(", ") + integrator_name(r.models.integrator) + " x" + std::to_string(r.models.substeps);
  return s;
}

void write_frequency_response_csv(std::FILE* f, const lin::LinearizationReport& r) {
  const auto& grid = r.loops_sampled[0].frequency_hz;
  std::fprintf(f,
               "# amcd linearize --rpm %g, dt %g s: each station loop broken at its current command, the other five "
               "closed; L the loop gain (negative feedback: S = 1/(1+L)); %zu frequencies log-spaced from %g Hz to "
               "the Nyquist frequency %g Hz; S_, L_ ratios; _db 20 log10 |.|; _phase_deg in (-180, 180]; _re, _im "
               "parts\n",
               r.options.rpm, r.models.dt, grid.size(), lin::kLowestFrequencyHz, grid.back());
  std::fprintf(f, "frequency_hz");
  const std::vector<lin::LoopResponse>* sets[2] = {&r.loops_sampled, &r.loops_continuous};
  const char* names[2] = {"sampled", "continuous"};
  for (int s = 0; s < 2; ++s)
    for (const auto& l : *sets[s]) {
      const std::string n = identifier(l.loop);
      std::fprintf(f, ",S_%s_%s,L_%s_%s", names[s], n.c_str(), names[s], n.c_str());
    }
  for (int s = 0; s < 2; ++s)
    for (const auto& l : *sets[s]) {
      const std::string n = std::string(names[s]) + "_" + identifier(l.loop);
      for (const char* q : {"L_db_", "L_phase_deg_", "L_re_", "L_im_", "S_db_", "S_phase_deg_", "S_re_", "S_im_"})
        std::fprintf(f, ",%s%s", q, n.c_str());
    }
  std::fprintf(f, "\n");
  for (std::size_t i = 0; i < grid.size(); ++i) {
    std::fprintf(f, "%s", format_number(grid[i]).c_str());
    for (int s = 0; s < 2; ++s)
      for (const auto& l : *sets[s])
        std::fprintf(f, ",%s,%s", format_number(l.sensitivity[i]).c_str(), format_number(l.loop_gain[i]).c_str());
    for (int s = 0; s < 2; ++s)
      for (const auto& l : *sets[s]) {
        const Complex L = l.loop_response[i], S = l.sensitivity_response[i];
        for (double v : {db(std::abs(L)), std::arg(L) * 180.0 / M_PI, L.real(), L.imag(), db(std::abs(S)),
                         std::arg(S) * 180.0 / M_PI, S.real(), S.imag()})
          std::fprintf(f, ",%s", format_number(v).c_str());
      }
    std::fprintf(f, "\n");
  }
}

/// The Bode picture's note on where each loop's phase starts: arg L(0) is -180 deg where
/// L(0) < 0, the station's loop alone holding a direction that is statically unstable (the
/// magnets' negative stiffness): every axial station (opening one frees a tilt), and radial C
/// with the listing's force resolution (F1 = (FRA - FRB) sin30 - FRC has no X1 from A and B);
/// 0 deg where L(0) > 0, the other loops already holding it.
std::string phase_start_note(const lin::LinearizationReport& r) {
  std::string negative, positive;
  for (const lin::LoopResponse& l : loops_of(r, 0)) {
    if (l.loop_response.empty()) continue;
    std::string& list = l.loop_response.front().real() < 0.0 ? negative : positive;
    list += (list.empty() ? "" : ", ") + l.loop;
  }
  std::string note = "phase at 0 Hz:";
  if (!negative.empty())
    note += " -180 deg where L(0) < 0 (" + negative + "): that loop alone holds a direction the magnets' negative "
            "stiffness makes statically unstable;";
  if (!positive.empty()) note += " 0 deg where L(0) > 0 (" + positive + "): the other loops hold it too";
  return note;
}

std::string bode_plot_script(const lin::LinearizationReport& r, const std::string& png) {
  std::string s = header(r, png, 1500, 980);
  s += "set multiplot layout 2,2 title " +
       gnuplot_quote("AMCD station loops, Bode diagram of the loop gain L (each loop broken at its current, the others "
                     "closed): " + plot_title_conditions(r)) +
       "\nset logscale x\nset grid xtics mxtics ytics\nset format x '10^{%T}'\nset key top right opaque box\n" +
       frequency_range(r);
  // The sampled loop's ZOH zero at the Nyquist frequency sends |L| towards -inf dB there: the
  // magnitude axis stops 100 dB below the largest gain.
  double highest = 0.0;
  for (int model = 0; model < 2; ++model)
    for (const auto& l : loops_of(r, model))
      for (double g : l.loop_gain) highest = std::max(highest, db(g));
  s += "set yrange [" + number(10.0 * std::floor(highest / 10.0) - 100.0) + ":*]\n";
  for (int model = 0; model < 2; ++model) {
    s += "set title " + gnuplot_quote(std::string("magnitude, ") + kModelTitles[model]) +
         "\nset xlabel 'frequency (Hz)'\nset ylabel '|L| (dB)'\n";
    s += "plot " + loop_curves(r, model, [](int k) { return "1:" + column(2 + 5 * k); }) +
         ", 0 with lines lc rgb 'black' dt 2 lw 1 title '0 dB'\n";
  }
  s += "unset key\nset label 10 " + gnuplot_quote(phase_start_note(r)) + " at screen 0.01, screen 0.012 left font ',9'\n";
  s += "set bmargin 4.5\n";
  for (int model = 0; model < 2; ++model) {
    s += "set title " + gnuplot_quote(std::string("phase, ") + kModelTitles[model] + " (legend above)") +
         "\nset ylabel 'phase of L (deg)'\nset ytics 90\nset yrange [*:*]\n";
    s += "plot " + loop_curves(r, model, [](int k) { return "1:" + column(3 + 5 * k); }, false) +
         "\nset ytics autofreq\n";
  }
  return s + "unset multiplot\n";
}

std::string sensitivity_plot_script(const lin::LinearizationReport& r, const std::string& png) {
  const lin::IsoZoneLimits& z = r.options.zones;
  std::string s = header(r, png, 1500, 700);
  s += "set multiplot layout 1,2 title " +
       gnuplot_quote("AMCD station-loop sensitivity |S| = |1/(1+L)| (each loop broken at its current, the others "
                     "closed): " + plot_title_conditions(r)) +
       "\nset logscale x\nset grid xtics mxtics ytics\nset format x '10^{%T}'\nset key below box maxrows 3\n"
       "set bmargin 9\nset xlabel 'frequency (Hz)'\nset ylabel '|S| (dB)'\n" + frequency_range(r);
  double top = db(z.cd) + 3.0;
  for (int model = 0; model < 2; ++model)
    for (const auto& l : loops_of(r, model)) top = std::max(top, db(l.peak) + 3.0);
  s += "set yrange [*:" + number(std::ceil(top)) + "]\n";
  auto iso = [&](double limit, const char* name, const char* colour) {
    char b[200];
    std::snprintf(b, sizeof b, "%.17g with lines lw 1.5 dt 4 lc rgb '%s' title 'ISO 14839-3 %s: |S| = %g (%.1f dB)'",
                  db(limit), colour, name, limit, db(limit));
    return std::string(b);
  };
  for (int model = 0; model < 2; ++model) {
    s += "set title " + gnuplot_quote(kModelTitles[model]) + "\n";
    s += "plot " + loop_curves(r, model, [](int k) { return "1:" + column(4 + 5 * k); }) + ", " +
         iso(z.ab, "A/B", "#2ca02c") + ", " + iso(z.bc, "B/C", "#bcbd22") + ", " + iso(z.cd, "C/D", "#7f0000") + "\n";
  }
  return s + "unset multiplot\n";
}

std::string nyquist_plot_script(const lin::LinearizationReport& r, const std::string& png) {
  std::string s = header(r, png, 1500, 900);
  // Axes around the critical point, wide enough for L at 0 Hz (real) on the negative axis.
  double left = -3.0;
  for (int model = 0; model < 2; ++model)
    for (const auto& l : loops_of(r, model)) left = std::min(left, std::max(-10.0, l.loop_response.front().real()));
  left = std::floor(left - 0.5);
  // The |S|-peak circle of each panel: the worst loop's, radius 1/max|S| around -1.
  for (int model = 0; model < 2; ++model) {
    const auto& loops = loops_of(r, model);
    const auto worst = std::max_element(loops.begin(), loops.end(), [](const auto& a, const auto& b) { return a.peak < b.peak; });
    s += std::string("$circle_") + kModels[model] + " << EOD\n";
    for (int i = 0; i <= 360; ++i) {
      const double t = i * M_PI / 180.0;
      s += number(-1.0 + worst->stability_margin * std::cos(t)) + " " + number(worst->stability_margin * std::sin(t)) + "\n";
    }
    s += "EOD\n";
  }
  s += "set multiplot layout 1,2 title " +
       gnuplot_quote("AMCD station loops, Nyquist diagram of L (f > 0 and its mirror image f < 0, thinner; each loop "
                     "broken at its current, the others closed): " + plot_title_conditions(r)) +
       "\nset grid\nset size ratio -1\nset key below box maxrows 3\nset xlabel 'Re L'\nset ylabel 'Im L'\n"
       "set xrange [" + number(left) + ":1.5]\nset yrange [" + number(0.45 * (left - 1.5)) + ":" +
       number(-0.45 * (left - 1.5)) + "]\n";
  for (int model = 0; model < 2; ++model) {
    const auto& loops = loops_of(r, model);
    const auto worst = std::max_element(loops.begin(), loops.end(), [](const auto& a, const auto& b) { return a.peak < b.peak; });
    char circle[200];
    std::snprintf(circle, sizeof circle, "1/max|S| = %.3f (%s)", worst->stability_margin, worst->loop.c_str());
    s += "set title " + gnuplot_quote(kModelTitles[model]) + "\n";
    s += "plot " + loop_curves(r, model, [](int k) { return column(5 + 5 * k) + ":" + column(6 + 5 * k); }) + ", " +
         loop_curves(r, model, [](int k) { return column(5 + 5 * k) + ":(-column(" + std::to_string(6 + 5 * k) + "))"; },
                     false, true) +
         ", $circle_" + kModels[model] + " using 1:2 with lines lw 1.5 dt 4 lc rgb 'black' " + title(circle) +
         ", '-' using 1:2 with points pt 1 ps 3 lw 2 lc rgb 'black' title 'critical point -1'\n-1 0\ne\n";
  }
  return s + "unset multiplot\n";
}

namespace {

std::string matlab_matrix(const Eigen::MatrixXd& m) {
  if (m.cols() == 0 || m.rows() == 0)
    return "zeros(" + std::to_string(m.rows()) + ", " + std::to_string(m.cols()) + ")";
  std::string s = "[";
  for (int i = 0; i < m.rows(); ++i) {
    if (i > 0) s += ";\n   ";
    for (int j = 0; j < m.cols(); ++j) s += (j ? " " : "") + number(m(i, j));
  }
  return s + "]";
}

std::string cell(const std::vector<std::string>& names) {
  std::string s = "{";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", '" : "'") + names[i] + "'";
  return s + "}";
}

std::string ss_call(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                    const Eigen::MatrixXd& D, double sample_time, const std::vector<std::string>& states,
                    const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  std::string s = "ss(" + matlab_matrix(A) + ", ...\n  " + matlab_matrix(B) + ", ...\n  " + matlab_matrix(C) +
                  ", ...\n  " + matlab_matrix(D);
  if (sample_time > 0.0) s += ", " + number(sample_time);
  return s + ", ...\n  'StateName', " + cell(states) + ", 'InputName', " + cell(inputs) + ", 'OutputName', " +
         cell(outputs) + ")";
}

}  // namespace

std::string matlab_script(const lin::LinearizationReport& r) {
  const lin::LinearModels& m = r.models;
  const bool all_states = r.options.keep_neutral_states;
  const lin::StateSpaceModel pc = lin::plant_model(m, lin::ModelKind::kContinuous, all_states);
  const lin::StateSpaceModel ps = lin::plant_model(m, lin::ModelKind::kSampled, all_states);
  std::string units;
  for (std::size_t i = 0; i < pc.state_names.size(); ++i)
    units += (i ? ", " : "") + pc.state_names[i] + " " + pc.state_units[i];
  std::string s =
      "% AMCD linear models at " + plot_title_conditions(r) + " (amcd linearize --rpm " + plot_number(r.options.rpm) +
      "; integrator " + integrator_name(m.integrator) + " x" + std::to_string(m.substeps) +
      ").\n"
      "% Runs in MATLAB (Control System Toolbox) and GNU Octave (pkg load control).\n"
      "% Units: the listing's, as amcd's --json: states " + units +
      ";\n"
      "% inputs the coil currents IAA..IRC in A (deviations from the operating currents), outputs the gaps\n"
      "% GAA..GRC in ft (1 ft = 12 in).\n"
      "% plant_continuous: x' = A x + B u, y = C x + D u.  plant_sampled: the plant held over the controller\n"
      "% period (zero-order hold), sample time amcd_dt.\n"
      "% L_continuous.<loop>, L_sampled.<loop> (axial_A .. radial_C): each station loop broken at its current\n"
      "% command with the other five closed, from the command (A) to the current the loop feeds back, in\n"
      "% negative feedback: margin(L), nyquist(L), feedback(L, 1) as for any loop gain; S = 1/(1 + L).\n" +
      std::string(m.controller_blocks
                      ? "% States of the loops: the plant's without the neutral spin states H3, TH3, and the controller\n"
                        "% blocks' states (GROUP.STATION.BLOCK.xI, .sp; the sampled loops' in the step's coordinates).\n"
                      : "% States of the loops: the plant's without the neutral spin states H3, TH3, and for the sampled\n"
                        "% loops the controller's previous-sample errors *_prev (ft).\n") +
      "amcd_rpm = " + number(r.options.rpm) + ";\namcd_dt = " + number(m.dt) + ";  % s\n";
  s += "plant_continuous = " + ss_call(pc.A, pc.B, pc.C, pc.D, 0.0, pc.state_names, pc.input_names, pc.output_names) +
       ";\n";
  s += "plant_sampled = " + ss_call(ps.A, ps.B, ps.C, ps.D, m.dt, ps.state_names, ps.input_names, ps.output_names) +
       ";\n";
  for (lin::ModelKind kind : {lin::ModelKind::kContinuous, lin::ModelKind::kSampled}) {
    const std::string set = kind == lin::ModelKind::kContinuous ? "L_continuous" : "L_sampled";
    s += set + " = struct();\n";
    for (int j = 0; j < 6; ++j) {
      const lin::LoopModel l = lin::loop_model(m, kind, j);
      const std::string current = lin::input_names()[j];
      s += "% " + l.loop + ": broken at " + current + "\n";
      s += set + "." + identifier(l.loop) + " = " +
           ss_call(l.A, l.B, l.C, Eigen::MatrixXd::Constant(1, 1, l.D), l.discrete ? l.dt : 0.0, l.state_names,
                   {current + "_command"}, {current + "_fed_back"}) +
           ";\n";
    }
  }
  return s;
}

}  // namespace amcd::apps
