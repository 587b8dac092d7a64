// A real client of `amcd linearize --matlab`: GNU Octave with its control package loads the
// script, and its eig, pole(feedback(L, 1)) and margin agree with amcd's JSON. Skipped, with a
// message, when octave or its control package is not installed (a test-only dependency:
// Debian's octave, octave-control).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace amcd {
namespace {

using nlohmann::json;
using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

bool have_octave_control() {
  return std::system("command -v octave >/dev/null 2>&1 && octave --no-gui --quiet --eval 'pkg load control' "
                     ">/dev/null 2>&1") == 0 ||
         std::system("octave --no-gui --quiet --eval 'pkg load control; disp(42)' 2>/dev/null | grep -q 42") == 0;
}

/// Runs `code` in Octave; its standard output. (Octave may print a harmless message and a
/// non-zero status at exit; the test judges the script's own output, which ends with "done".)
std::string octave(const std::string& code) {
  const std::string script = temp_path("client.m"), out = temp_path("octave.out");
  std::ofstream(script) << code;
  const std::string command = "octave --no-gui --quiet " + script + " >" + out + " 2>/dev/null </dev/null";
  (void)std::system(command.c_str());
  std::string text = slurp(out);
  std::remove(script.c_str());
  std::remove(out.c_str());
  return text;
}

/// Lines "TAG v1 v2 ..." of Octave's output, by tag.
std::map<std::string, std::vector<double>> tagged(const std::string& text) {
  std::map<std::string, std::vector<double>> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    std::vector<double> values;
    for (std::string w; words >> w;) values.push_back(w == "Inf" ? INFINITY : w == "NaN" ? NAN : std::stod(w));
    out[tag] = values;
  }
  return out;
}

/// Each value of `expected` (complex, as re, im pairs) is within tol of one of `actual`.
void expect_same_set(const std::vector<std::complex<double>>& expected, const std::vector<double>& actual_pairs,
                     double tol, const std::string& what) {
  ASSERT_EQ(actual_pairs.size(), 2 * expected.size()) << what;
  for (const auto& e : expected) {
    double nearest = INFINITY;
    for (std::size_t i = 0; i < actual_pairs.size(); i += 2)
      nearest = std::min(nearest, std::abs(std::complex<double>(actual_pairs[i], actual_pairs[i + 1]) - e));
    EXPECT_LT(nearest, tol * std::max(1.0, std::abs(e))) << what << ": " << e;
  }
}

std::vector<std::complex<double>> eigenvalues(const json& modes, const char* key) {
  std::vector<std::complex<double>> out;
  for (const auto& m : modes) out.emplace_back(m[key][0].get<double>(), m[key][1].get<double>());
  return out;
}

TEST(LinearizeOctave, OctavesEigAndMarginAgreeWithAmcd) {
  if (!have_octave_control())
    GTEST_SKIP() << "GNU Octave with its control package is not installed (Debian: apt-get install octave "
                    "octave-control); the --matlab script is not checked against a real client";
  const std::string js = temp_path("octave.json"), m = temp_path("amcd_models.m");
  const auto r = run_amcd("linearize --rpm 500 --dt 0.0005 --no-neutral-states --json " + js + " --matlab " + m);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  const std::string loops[6] = {"axial_A", "axial_B", "axial_C", "radial_A", "radial_B", "radial_C"};
  std::string code = "pkg load control;\nsource('" + m + "');\n"
                     "function show(tag, v)\n  printf('%s', tag); printf(' %.17g %.17g', [real(v(:)) imag(v(:))].');"
                     " printf('\\n');\nend\n"
                     "show('eig_plant_continuous', eig(plant_continuous.a));\n"
                     "show('eig_plant_sampled', eig(plant_sampled.a));\n"
                     "printf('tsam %.17g\\n', plant_sampled.tsam);\n"
                     "printf('names %d\\n', strcmp(plant_sampled.inname{4}, 'IRA') && "
                     "strcmp(plant_continuous.outname{6}, 'GRC') && strcmp(plant_continuous.stname{1}, 'H1'));\n";
  for (std::size_t k = 0; k < 6; ++k)
    for (const char* set : {"continuous", "sampled"}) {
      const std::string name = std::string("L_") + set + "." + loops[k], tag = std::string("L_") + set + "_" + loops[k];
      code += "show('poles_" + tag + "', pole(feedback(" + name + ", 1)));\n";
      code += "[gm, pm, wgm, wpm] = margin(" + name + ");\nprintf('margin_" + tag +
              " %.17g %.17g %.17g %.17g\\n', gm, pm, wgm, wpm);\n";
      // Octave's own frequency response at amcd's gain crossover (rad/s).
      const double hz = j["sensitivity"][set][k]["gain_crossover_hz"].get<double>();
      char w[64];
      std::snprintf(w, sizeof w, "%.17g", 2 * std::acos(-1.0) * hz);
      code += "[mag, pha] = bode(" + name + ", " + w + ");\nprintf('bode_" + tag + " %.17g %.17g\\n', mag, pha);\n";
    }
  code += "printf('done\\n');\n";
  const std::string text = octave(code);
  ASSERT_NE(text.find("done"), std::string::npos) << "Octave did not run the script through:\n" << text;
  auto out = tagged(text);
  EXPECT_EQ(out["tsam"], std::vector<double>{0.0005});
  EXPECT_EQ(out["names"], std::vector<double>{1.0});
  const json& e = j["eigenvalues"];
  // The plant's open-loop modes (currents held): s; and z = e^{s dt} for the held plant.
  const auto open = eigenvalues(e["open_loop"], "s");
  expect_same_set(open, out["eig_plant_continuous"], 1e-8, "eig(plant_continuous.a)");
  std::vector<std::complex<double>> open_z;
  for (const auto& s : open) open_z.push_back(std::exp(s * 0.0005));
  expect_same_set(open_z, out["eig_plant_sampled"], 1e-8, "eig(plant_sampled.a)");
  const double pi = std::acos(-1.0);
  int octave_found = 0;
  for (std::size_t k = 0; k < 6; ++k)
    for (const char* set : {"continuous", "sampled"}) {
      const std::string tag = std::string("L_") + set + "_" + loops[k];
      // Each loop closed again is the whole closed loop.
      const bool discrete = std::string(set) == "sampled";
      expect_same_set(eigenvalues(e[set], discrete ? "z" : "s"), out["poles_" + tag], discrete ? 1e-6 : 1e-6,
                      "pole(feedback(" + tag + ", 1))");
      // Octave's margin (as MATLAB's): the smallest gain margin above 0 dB at a phase crossover
      // above 0 Hz if there is one, else the largest below; Inf if none. Frequencies in rad/s.
      const json& a = j["sensitivity"][set][k];
      const std::vector<double>& g = out["margin_" + tag];
      ASSERT_EQ(g.size(), 4u) << tag;
      auto above_0_hz = [&](const char* hz) { return a[hz].is_number() && a[hz].get<double>() > 0.0; };
      const char* which = above_0_hz("gain_margin_upper_hz") ? "upper" : above_0_hz("gain_margin_lower_hz") ? "lower" : "";
      if (*which) {
        const std::string db = std::string("gain_margin_") + which + "_db", hz = std::string("gain_margin_") + which + "_hz";
        EXPECT_NEAR(20 * std::log10(g[0]), a[db].get<double>(), 1e-4) << tag << " gain margin, dB";
        EXPECT_NEAR(g[2] / (2 * pi), a[hz].get<double>(), 1e-5 * a[hz].get<double>()) << tag << " phase crossover";
      } else {
        EXPECT_TRUE(std::isinf(g[0])) << tag << ": amcd finds no phase crossover above 0 Hz, Octave " << g[0];
      }
      // Phase margin 180 + arg L at the gain crossover. Octave's discrete margin looks for the roots
      // of a polynomial in z on |z| = 1 within sqrt(eps) and misses crossings near z = 1 (a gain
      // crossover at tens of Hz is z = e^{j 0.09} at a 0.5 ms sample): NaN there, so its bode at
      // amcd's crossover is the check, for every loop.
      ASSERT_TRUE(a["phase_margin_deg"].is_number()) << tag;
      const double pm = a["phase_margin_deg"].get<double>(), wc = a["gain_crossover_hz"].get<double>();
      if (!std::isnan(g[3])) {
        EXPECT_NEAR(g[1], pm, 1e-4) << tag << " phase margin, deg";
        EXPECT_NEAR(g[3] / (2 * pi), wc, 1e-5 * wc) << tag << " gain crossover";
        ++octave_found;
      } else {
        EXPECT_TRUE(discrete) << tag << ": Octave's continuous margin found no gain crossover";
      }
      const std::vector<double>& b = out["bode_" + tag];
      ASSERT_EQ(b.size(), 2u) << tag;
      EXPECT_NEAR(b[0], 1.0, 1e-7) << tag << " |L| at the gain crossover";
      EXPECT_NEAR(std::remainder(180.0 + b[1] - pm, 360.0), 0.0, 1e-5) << tag << " 180 + arg L at the gain crossover";
    }
  EXPECT_GE(octave_found, 6) << "Octave's margin found the gain crossover of every continuous loop at least";
  for (const auto& p : {js, m}) std::remove(p.c_str());
}

}  // namespace
}  // namespace amcd
