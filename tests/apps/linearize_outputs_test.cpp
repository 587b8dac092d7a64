// `amcd linearize`'s pictures and MATLAB script as text: every legend entry of every gnuplot
// script is a loop name (or a reference line that says what it is), and the script's ss
// calls carry the report's matrices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <regex>

#include "amcd/apps/linearize_outputs.hpp"

namespace amcd::apps {
namespace {

namespace lin = amcd::linearize;

const lin::LinearizationReport& report() {
  static const lin::LinearizationReport r = [] {
    SimulationCase c;
    c.run.time_step = 0.0005;
    lin::AnalysisOptions o;
    o.rpm = 500.0;
    o.points = 60;
    o.zones = {2.5, 3.5, 4.5};
    return lin::analyse(c, o);
  }();
  return r;
}

/// The legend entries of a gnuplot script: every `title '...'` of a plot command, in order.
std::vector<std::string> legend_entries(const std::string& script) {
  std::vector<std::string> out;
  const std::regex title(R"(title '((?:[^']|'')*)')");
  std::istringstream lines(script);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("plot ", 0) != 0) continue;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), title); it != std::sregex_iterator(); ++it)
      out.push_back((*it)[1]);
  }
  return out;
}

std::map<std::string, int> counts(const std::vector<std::string>& entries) {
  std::map<std::string, int> c;
  for (const auto& e : entries) ++c[e];
  return c;
}

void expect_loop_names_in_both_panels(const std::map<std::string, int>& c) {
  for (const std::string& loop : lin::loop_names()) EXPECT_EQ(c.count(loop) ? c.at(loop) : 0, 2) << loop;
}

TEST(LinearizePlots, BodeLegendsAreTheLoopNames) {
  const std::string s = bode_plot_script(report(), "bode.png");
  const auto c = counts(legend_entries(s));
  expect_loop_names_in_both_panels(c);  // the magnitude panels; the phase panels below share their styles
  EXPECT_EQ(c.at("0 dB"), 2);
  EXPECT_EQ(c.size(), 7u);
  EXPECT_NE(s.find("set ylabel '|L| (dB)'"), std::string::npos);
  EXPECT_NE(s.find("set ylabel 'phase of L (deg)'"), std::string::npos);
  EXPECT_NE(s.find("set xlabel 'frequency (Hz)'"), std::string::npos);
  EXPECT_NE(s.find("500 rpm, dt 0.5 ms"), std::string::npos);
  EXPECT_EQ(s.find("columnheader"), std::string::npos);  // titles are written, not read from a data row
}

TEST(LinearizePlots, SensitivityLegendsAreTheLoopNamesAndTheIsoLimitsOfTheOptions) {
  const std::string s = sensitivity_plot_script(report(), "s.png");
  const auto c = counts(legend_entries(s));
  expect_loop_names_in_both_panels(c);
  EXPECT_EQ(c.at("ISO 14839-3 A/B: |S| = 2.5 (8.0 dB)"), 2);
  EXPECT_EQ(c.at("ISO 14839-3 B/C: |S| = 3.5 (10.9 dB)"), 2);
  EXPECT_EQ(c.at("ISO 14839-3 C/D: |S| = 4.5 (13.1 dB)"), 2);
  EXPECT_EQ(c.size(), 9u);
  EXPECT_NE(s.find("set ylabel '|S| (dB)'"), std::string::npos);
  // The limits are drawn at their dB values.
  EXPECT_NE(s.find(std::to_string(20 * std::log10(2.5)).substr(0, 6)), std::string::npos);
}

TEST(LinearizePlots, NyquistLegendsAreTheLoopNamesTheCriticalPointAndThePeakCircle) {
  const std::string s = nyquist_plot_script(report(), "n.png");
  const auto entries = legend_entries(s);
  const auto c = counts(entries);
  expect_loop_names_in_both_panels(c);
  EXPECT_EQ(c.at("critical point -1"), 2);
  int circles = 0;
  for (const auto& [entry, n] : c)
    if (entry.rfind("1/max|S| = ", 0) == 0) circles += n;
  EXPECT_EQ(circles, 2);
  EXPECT_EQ(entries.size(), 16u);
  // The circle's radius is the worst loop's 1/max|S|.
  double worst = 0.0;
  for (const auto& l : report().loops_sampled) worst = std::max(worst, l.peak);
  char text[64];
  std::snprintf(text, sizeof text, "1/max|S| = %.3f", 1.0 / worst);
  EXPECT_NE(s.find(text), std::string::npos) << text;
  EXPECT_NE(s.find("set xlabel 'Re L'"), std::string::npos);
}

TEST(LinearizeMatlab, TheScriptBuildsEveryNamedModelWithTheSampleTime) {
  const std::string m = matlab_script(report());
  for (const char* name : {"plant_continuous = ss(", "plant_sampled = ss("}) EXPECT_NE(m.find(name), std::string::npos);
  for (const std::string& loop : lin::loop_names()) {
    std::string key = loop;
    key[key.find(' ')] = '_';
    EXPECT_NE(m.find("L_continuous." + key + " = ss("), std::string::npos) << key;
    EXPECT_NE(m.find("L_sampled." + key + " = ss("), std::string::npos) << key;
  }
  EXPECT_NE(m.find("amcd_dt = 0.0005;"), std::string::npos);
  EXPECT_NE(m.find("'InputName', {'IAA', 'IAB', 'IAC', 'IRA', 'IRB', 'IRC'}"), std::string::npos);
  EXPECT_NE(m.find("'OutputName', {'GAA', 'GAB', 'GAC', 'GRA', 'GRB', 'GRC'}"), std::string::npos);
  // Every entry of plant_continuous's A reads back as the model's (shortest round-trip digits).
  const std::size_t at = m.find("plant_continuous = ss([");
  ASSERT_NE(at, std::string::npos);
  const char* p = m.c_str() + at + std::string("plant_continuous = ss([").size();
  const Eigen::MatrixXd& A = report().models.A;
  for (int i = 0; i < A.rows(); ++i)
    for (int k = 0; k < A.cols(); ++k) {
      char* end = nullptr;
      EXPECT_EQ(std::strtod(p, &end), A(i, k)) << i << "," << k;
      p = end;
      while (*p == ' ' || *p == ';' || *p == '\n') ++p;
    }
  EXPECT_EQ(*p, ']');
}

// The sign of L(0) (where the Bode phase starts: -180 deg below zero, 0 deg above) follows the
// statics: every axial loop, opened, frees a tilt no other loop holds (L(0) < 0); of the radial
// loops only C with the listing's force resolution (F1 = (FRA - FRB) sin30 - FRC) is held by no
// other; with the consistent resolution every radial loop is held by the others. The picture's
// note names them so.
TEST(LinearizeOutputs, BodePhaseStartsWhereTheStaticLoopSaysItDoes) {
  auto starts = [](bool fix_radial) {
    SimulationCase c;
    if (fix_radial) c.plant.radial_resolution = RadialResolution::kConsistent;
    std::map<std::string, double> l0;
    for (const auto& l : lin::loop_responses(lin::linearize(c, 500.0), lin::ModelKind::kContinuous, 40))
      l0[l.loop] = l.loop_response.front().real();
    return l0;
  };
  const auto listing = starts(false), consistent = starts(true);
  for (const char* axial : {"axial A", "axial B", "axial C"}) {
    EXPECT_LT(listing.at(axial), 0.0) << axial;
    EXPECT_LT(consistent.at(axial), 0.0) << axial;
  }
  EXPECT_GT(listing.at("radial A"), 0.0);
  EXPECT_GT(listing.at("radial B"), 0.0);
  EXPECT_LT(listing.at("radial C"), 0.0);
  for (const char* radial : {"radial A", "radial B", "radial C"}) EXPECT_GT(consistent.at(radial), 0.0) << radial;
  const std::string script = bode_plot_script(report(), "b.png");
  EXPECT_NE(script.find("-180 deg where L(0) < 0 (axial A, axial B, axial C, radial C)"), std::string::npos) << script;
  EXPECT_NE(script.find("0 deg where L(0) > 0 (radial A, radial B)"), std::string::npos);
}

}  // namespace
}  // namespace amcd::apps
