// Outputs that mean what they say: a resumed sweep keeps a row only when it is provably the row
// this study wrote for that case; a linear check that cannot be made is a status, never blank
// cells that read as stable; work that would exhaust the machine is refused with its estimate;
// ties and constants are said as such; standard output, empty names and the lock file are
// handled before a run starts; synthetic data holds finite numbers only; a picture that
// cannot be drawn is exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "amcd/apps/plot.hpp"
#include "amcd/apps/sweep_command.hpp"
#include "amcd/optimize/study.hpp"
#include "test_support.hpp"

namespace amcd {
namespace {

using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

using testing::has;
using testing::lines_of;
void write(const std::string& path, const std::string& text) { testing::write_file(path, text); }

const char* kStudy = R"([case]
dt = 0.001
print_interval = 2
rpm_final = 30
axial_warp = 0.005

[grid]
kaa = [4000, 6000, 8000]
kar = [10, 25]
)";

/// Cells of a CSV row (empty ones kept) and the row put back together.
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> c;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = row.find(',', start);
    c.push_back(row.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return c;
    start = end + 1;
  }
}

/// A CSV as text cells: the header and the rows.
struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};
TextTable read_text_csv(const std::string& path) {
  TextTable t;
  for (const std::string& line : lines_of(slurp(path))) {
    if (line.empty() || line[0] == '#') continue;
    if (t.header.empty()) t.header = cells(line);
    else t.rows.push_back(cells(line));
  }
  return t;
}
std::string row_of(const std::vector<std::string>& c) {
  std::string r;
  for (std::size_t k = 0; k < c.size(); ++k) r += (k ? "," : "") + c[k];
  return r;
}

// Rows that look well formed but are not what the study wrote: each is named with its line,
// recomputed, and the final file equals a clean run's, byte for byte.
TEST(ResumeRows, WellFormedButAlteredRowsAreRecomputed) {
  const std::string study = temp_path("altered.toml"), clean = temp_path("altered_clean.csv"),
                    out = temp_path("altered_out.csv");
  write(study, kStudy);
  ASSERT_EQ(run_amcd("sweep --no-plot --quiet --study " + study + " --out " + clean).status, 0);
  const std::string good = slurp(clean);
  const std::vector<std::string> rows = lines_of(good);
  ASSERT_EQ(rows.size(), 7u);
  const std::vector<std::string> header = cells(rows[0]);
  auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t gprms = column("gprms"), gppp = column("gppp"), saturation = column("saturation_pct"),
                    touchdown = column("touchdown"), status = column("status");
  ASSERT_LT(status, header.size());
  auto altered = [&](auto change) {
    std::vector<std::string> c = cells(rows[2]);  // case 1, the file's line 3
    change(c);
    std::vector<std::string> l = rows;
    l[2] = row_of(c);
    return testing::join_lines(l);
  };
  const struct {
    std::string name, text, expect;
  } damaged[] = {
      {"gprms and gppp swapped", altered([&](auto& c) { std::swap(c[gprms], c[gppp]); }), ":3: its row_check"},
      {"status ok -> touchdown, flag 0", altered([&](auto& c) { c[status] = "touchdown"; }), ":3: status touchdown with touchdown '0'"},
      {"flag flipped, status ok", altered([&](auto& c) { c[touchdown] = "1"; }), ":3: status ok with touchdown '1'"},
      {"saturation emptied on an ok row", altered([&](auto& c) { c[saturation] = ""; }), ":3: status ok with an empty metric cell"},
      {"a digit of a metric changed", altered([&](auto& c) { c[gppp][2] = c[gppp][2] == '9' ? '1' : '9'; }), ":3: its row_check"},
      {"the check cell changed", altered([&](auto& c) { c.back()[0] = c.back()[0] == 'a' ? 'b' : 'a'; }), ":3: its row_check"},
      {"status ok -> invalid", altered([&](auto& c) { c[status] = "invalid"; }), ":3: status invalid with a result"},
  };
  for (const auto& d : damaged) {
    write(out, d.text);
    const auto r = run_amcd("sweep --no-plot --quiet --study " + study + " --out " + out + " --resume");
    EXPECT_EQ(r.status, 0) << d.name << "\n" << r.err;
    EXPECT_TRUE(has(r.err, out + d.expect)) << d.name << "\n" << r.err;
    EXPECT_TRUE(has(r.err, "its case is recomputed")) << d.name << "\n" << r.err;
    EXPECT_EQ(slurp(out), good) << d.name;
  }
  // An undamaged file resumes with nothing recomputed and no message.
  write(out, good);
  const auto same = run_amcd("sweep --no-plot --quiet --study " + study + " --out " + out + " --resume");
  EXPECT_EQ(same.status, 0);
  EXPECT_EQ(same.err, "");
  EXPECT_EQ(slurp(out), good);
  for (const auto& p : {study, clean, out, clean + ".summary.json", out + ".summary.json"}) std::remove(p.c_str());
}

// A row written under another [case] (same parameters, other results) is not kept; rows of a
// Monte Carlo study whose count grew are the same cases and are kept.
TEST(ResumeRows, RowsOfAnotherCaseAreRecomputedAndAGrownCountKeepsItsRows) {
  const std::string study = temp_path("identity.toml"), out = temp_path("identity.csv");
  write(study, kStudy);
  ASSERT_EQ(run_amcd("sweep --no-plot --quiet --study " + study + " --out " + out).status, 0);
  const std::string first = slurp(out);
  std::string other = kStudy;
  other.replace(other.find("axial_warp = 0.005"), 18, "axial_warp = 0.006");
  write(study, other);
  const auto r = run_amcd("sweep --no-plot --quiet --study " + study + " --out " + out + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lines_of(r.err).size(), 6u) << r.err;  // every row: another [case]
  EXPECT_TRUE(has(r.err, "row_check")) << r.err;
  EXPECT_NE(slurp(out), first);
  const std::string clean = temp_path("identity_clean.csv");
  ASSERT_EQ(run_amcd("sweep --no-plot --quiet --study " + study + " --out " + clean).status, 0);
  EXPECT_EQ(slurp(out), slurp(clean));

  const char* mc = "[case]\ndt = 0.001\nprint_interval = 2\nrpm_final = 30\n[monte_carlo]\ncount = COUNT\nseed = 5\n"
                   "kaa = { normal = [6000, 300] }\n";
  auto with_count = [&](int n) {
    std::string s = mc;
    s.replace(s.find("COUNT"), 5, std::to_string(n));
    return s;
  };
  write(study, with_count(3));
  ASSERT_EQ(run_amcd("sweep --no-plot --quiet --study " + study + " --out " + out).status, 0);
  write(study, with_count(5));
  const auto grown = run_amcd("sweep --no-plot --study " + study + " --out " + out + " --resume");
  ASSERT_EQ(grown.status, 0) << grown.err;
  EXPECT_TRUE(has(grown.err, "5 cases, 3 already done")) << grown.err;
  ASSERT_EQ(run_amcd("sweep --no-plot --quiet --study " + study + " --out " + clean).status, 0);
  EXPECT_EQ(slurp(out), slurp(clean));
  for (const auto& p : {study, out, clean, out + ".summary.json", clean + ".summary.json"}) std::remove(p.c_str());
}

// The row check and the consistency rules accept every row the writer makes: each status.
TEST(ResumeRows, EveryStatusTheLibraryWritesIsKept) {
  const std::string study = temp_path("statuses.toml");
  write(study, "[case]\ndt = 0.001\nprint_interval = 2\nrpm_final = 30\n[grid]\nkra = [30000, 1.7976931348623157e308]\n"
               "[metrics]\nlinear = true\nlinear_rpm_step = 15\n");
  const files::Study s = files::read_study(study);
  const optimize::StudyResult run = optimize::run_study(s.spec);
  ASSERT_EQ(run.cases.size(), 2u);
  EXPECT_EQ(run.cases[1].status, optimize::CaseStatus::kLinearFailed);
  const std::string out = temp_path("statuses.csv");
  ASSERT_EQ(run_amcd("sweep --no-plot --quiet --study " + study + " --out " + out).status, 0);
  const std::vector<std::string> rows = lines_of(slurp(out));
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    optimize::CaseResult r;
    bool out_of_range = false;
    EXPECT_EQ(apps::check_kept_row(s.spec, rows[k], &r, &out_of_range), "") << rows[k];
  }
  for (const auto& p : {study, out, out + ".summary.json"}) std::remove(p.c_str());
}

// A linear check that fails for a case is its status (linear_failed), with empty linear cells,
// counted as not stable, its reason in the summary and the report.
TEST(LinearChecks, AFailedLinearCheckIsAStatusWithItsReasonNeverABlankThatReadsStable) {
  const std::string study = temp_path("linear_failed.toml"), out = temp_path("linear_failed.csv");
  write(study, "[case]\ndt = 0.001\nprint_interval = 2\nrpm_final = 30\n[monte_carlo]\ncount = 2\n"
               "kra = { uniform = [1.7e308, 1.79e308] }\n[metrics]\nlinear = true\nlinear_rpm_step = 15\n");
  const auto r = run_amcd("sweep --no-plot --study " + study + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.out, "linear check failed for 2 case(s)")) << r.out;
  EXPECT_TRUE(has(r.out, "stable (sampled loop) 0.0%")) << r.out;
  const TextTable t = read_text_csv(out);
  ASSERT_EQ(t.rows.size(), 2u);
  for (const auto& row : t.rows) {
    EXPECT_EQ(row[t.column("status")], "linear_failed");
    EXPECT_EQ(row[t.column("first_unstable_sampled")], "");
    EXPECT_EQ(row[t.column("sensitivity_peak")], "");
  }
  const nlohmann::json j = nlohmann::json::parse(slurp(out + ".summary.json"));
  EXPECT_EQ(j["linear_failed"], 2);
  ASSERT_EQ(j["linear_failures"].size(), 2u);
  EXPECT_TRUE(has(j["linear_failures"][0]["reason"].get<std::string>(), "not finite")) << j.dump();
  EXPECT_EQ(j["yield"]["stable"], 0.0);
  // Resumed, the linear_failed rows are recomputed (their reasons are not in the file) and the
  // summary is the same.
  const auto resumed = run_amcd("sweep --no-plot --study " + study + " --out " + out + " --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_TRUE(has(resumed.err, "is linear_failed: recomputed")) << resumed.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(out + ".summary.json")), j);
  for (const auto& p : {study, out, out + ".summary.json"}) std::remove(p.c_str());
}

// Work bounds: refused before anything is written, with the estimate and the option that raises it.
TEST(WorkBounds, StudiesAndCampbellSweepsOverTheMemoryBoundAreRefusedWithTheFigure) {
  const std::string study = temp_path("bound.toml"), out = temp_path("bound.csv");
  write(study, "[case]\ndt = 0.001\nprint_interval = 2\nrpm_final = 1000\n[grid]\nkaa = [6000]\n"
               "[metrics]\nlinear = true\nlinear_rpm_step = 1e-7\n");
  const auto r = run_amcd("sweep --no-plot --study " + study + " --out " + out);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(has(r.err, "MB of memory")) << r.err;
  EXPECT_TRUE(has(r.err, "--max-memory-mb")) << r.err;
  EXPECT_TRUE(has(r.err, "linear_rpm_step")) << r.err;
  EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_FALSE(std::ifstream(out).good()) << "nothing is written";

  write(study, "[case]\ndt = 0.001\nprint_interval = 2\nrpm_final = 30\n[monte_carlo]\ncount = 100000000\n"
               "kaa = { normal = [6000, 300] }\n");
  const auto mc = run_amcd("sweep --no-plot --study " + study + " --out " + out);
  EXPECT_EQ(mc.status, 2) << mc.err;
  EXPECT_TRUE(has(mc.err, "1e+08 cases")) << mc.err;
  // Raised, the same bound lets a study through; lowered, it refuses a small one.
  write(study, "[case]\ndt = 0.001\nprint_interval = 2\nrpm_final = 30\n[grid]\nkaa = [6000, 7000]\n");
  EXPECT_EQ(run_amcd("sweep --no-plot --quiet --study " + study + " --out " + out + " --max-memory-mb 1e-6").status, 2);
  EXPECT_EQ(run_amcd("sweep --no-plot --quiet --study " + study + " --out " + out + " --max-memory-mb 10").status, 0);

  const auto c = run_amcd("campbell --rpm-min 0 --rpm-max 1000000 --rpm-step 1");
  EXPECT_EQ(c.status, 2) << c.err;
  EXPECT_TRUE(has(c.err, "1e+06 points")) << c.err;
  EXPECT_TRUE(has(c.err, "--max-memory-mb")) << c.err;
  const auto small = run_amcd("campbell --rpm-min 0 --rpm-max 100 --rpm-step 10 --max-memory-mb 0.05 --quiet");
  EXPECT_EQ(small.status, 2) << small.err;
  EXPECT_EQ(run_amcd("campbell --rpm-min 0 --rpm-max 100 --rpm-step 10 --max-memory-mb 1 --quiet").status, 0);
  for (const auto& p : {study, out, out + ".summary.json"}) std::remove(p.c_str());
}

// A grid whose cases all give the same numbers: the summary says it is a tie, and the pictures
// draw a constant with its value in the title.
TEST(Summaries, TiesAreSaidAsTiesAndConstantsDrawnAsConstants) {
  const std::string study = temp_path("tie.toml"), out = temp_path("tie.csv");
  write(study, "[case]\ndt = 0.001\nprint_interval = 2\nrpm_final = 30\n[grid]\ntouchdown_gap = [0.12, 0.13]\n"
               "max_samples = [1e8, 2e8]\n");
  const auto r = run_amcd("sweep --quiet --study " + study + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.out, "a tie, every one of the 4 cases has it")) << r.out;
  EXPECT_FALSE(has(r.out, "at case 0")) << r.out;
  const nlohmann::json j = nlohmann::json::parse(slurp(out + ".summary.json"));
  EXPECT_EQ(j["best"]["gppp"]["tied_cases"], 4);
  EXPECT_EQ(j["best"]["gppp"]["all_tie"], true);

  // Values that differ by rounding only (1e-12 relative): constant panels, not magnified noise.
  const files::Study s = files::read_study(study);
  const optimize::StudyResult run = optimize::run_study(s.spec);
  std::vector<optimize::CaseResult> rows = run.cases;
  rows[1].metrics->gppp *= 1 + 1e-12;
  const optimize::StudySummary summary = optimize::summarize(s.spec, rows);
  EXPECT_EQ(summary.best.at("gppp").tied, 4);
  const apps::SweepPlot plot = apps::sweep_plot(s, out + ".png", rows, summary);
  EXPECT_TRUE(has(plot.script, "every case: ")) << plot.script;
  EXPECT_TRUE(has(plot.script, "(constant)"));

  // A Monte Carlo of one value: one bar, the axis +-5 % of it (not +-1e-11), constant in the title.
  write(study, "[case]\ndt = 0.001\nprint_interval = 2\nrpm_final = 30\n[monte_carlo]\ncount = 6\n"
               "kaa = { normal = [6000, 1e-9] }\n");
  const files::Study m = files::read_study(study);
  const optimize::StudyResult mc = optimize::run_study(m.spec);
  const apps::SweepPlot histograms = apps::sweep_plot(m, out + ".png", mc.cases, optimize::summarize(m.spec, mc.cases));
  bool constant_saturation = false;
  for (const std::string& panel : histograms.panels)
    constant_saturation = constant_saturation || panel == "driver saturation CNG + CPS, mean (%): every case 0 (constant)";
  EXPECT_TRUE(constant_saturation);
  EXPECT_FALSE(has(histograms.script, "E-11")) << "a range at rounding level";
  for (const auto& p : {study, out, out + ".summary.json", out + ".png"}) std::remove(p.c_str());
}

// A grid over a controller block's field labels its axis with the field's unit.
TEST(Summaries, BlockFieldAxesCarryTheirUnits) {
  const std::string study = temp_path("notch_axes.toml"), out = temp_path("notch_axes.csv");
  std::string text = slurp(std::string(AMCD_EXPERIMENTS_DIR) + "/controllers/pd_notch.toml");
  text = "[case]\n" + text;
  // The case's own keys and tables under [case]: its tables become [case.controller...].
  std::string nested;
  for (const std::string& line : lines_of(text)) {
    if (line.rfind("[[controller", 0) == 0) nested += "[[case." + line.substr(2) + "\n";
    else if (line.rfind("[controller", 0) == 0) nested += "[case." + line.substr(1) + "\n";
    else nested += line + "\n";
  }
  nested += "\n[grid]\n\"axial.notch.frequency\" = [70, 80]\n\"axial.notch.width\" = [10, 12]\n";
  write(study, nested);
  const files::Study s = files::read_study(study);
  std::vector<optimize::CaseResult> rows;
  const apps::SweepPlot plot = apps::sweep_plot(s, out + ".png", rows, optimize::summarize(s.spec, rows));
  EXPECT_TRUE(has(plot.script, "set xlabel 'axial.notch.frequency (Hz)'")) << plot.script;
  EXPECT_TRUE(has(plot.script, "set ylabel 'axial.notch.width (Hz)'")) << plot.script;
  std::remove(study.c_str());
}

// Standard output and names that cannot be outputs are settled before the run starts.
TEST(OutputNames, StandardOutputEmptyNamesAndTheLockFileAreHandledUpFront) {
  const std::string study = temp_path("names.toml"), out = temp_path("names.csv");
  write(study, kStudy);
  for (const std::string& args : {std::string("--out -"), std::string("--out /dev/stdout"), std::string("--out /dev/null"),
                                  "--out " + out + " --json " + out + ".lock", std::string("--out ''")}) {
    const auto r = run_amcd("sweep --no-plot --study " + study + " " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_FALSE(has(r.err, "already done")) << "refused before the run: " << args << "\n" << r.err;
    EXPECT_FALSE(has(r.out, "case,")) << args;
    EXPECT_LE(lines_of(r.err).size(), 2u) << r.err;
  }
  // The summary can go to standard output: then it is the only thing there.
  const auto summary = run_amcd("sweep --no-plot --quiet --study " + study + " --out " + out + " --json -");
  ASSERT_EQ(summary.status, 0) << summary.err;
  EXPECT_EQ(nlohmann::json::parse(summary.out)["cases"], 6);
  // A study's unknown or empty sections and outs.
  for (const std::string& text : {std::string("[output]\nfile = \"x.csv\"\n") + kStudy, std::string("out = \"\"\n") + kStudy,
                                  std::string("out = 3\n") + kStudy}) {
    write(study, text);
    const auto r = run_amcd("sweep --no-plot --study " + study + " --out " + out);
    EXPECT_EQ(r.status, 2) << text << "\n" << r.err;
    EXPECT_TRUE(has(r.err, study + ":1:")) << r.err;
  }
  // A picture to standard output is the PNG alone.
  const auto png = run_amcd("linearize --rpm 300 --points 50 --plot -");
  ASSERT_EQ(png.status, 0) << png.err;
  EXPECT_EQ(png.out.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_TRUE(has(png.err, "AMCD linearization")) << "the report moves to standard error";
  // tune --plot reads its --intervals back: standard output cannot be.
  const auto tune = run_amcd("tune --dt 0.001 --print-interval 2 --rpm-final 30 --tune kar --max-evaluations 2 "
                             "--intervals - --plot " + out + ".png");
  EXPECT_EQ(tune.status, 2) << tune.err;
  EXPECT_TRUE(has(tune.err, "--intervals")) << tune.err;
  for (const auto& p : {study, out, out + ".summary.json", out + ".lock"}) std::remove(p.c_str());
}

// A picture that cannot be drawn (gnuplot missing, a bad destination) is exit 2 naming the option.
TEST(Pictures, APictureThatCannotBeDrawnIsExitTwo) {
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  ::setenv("PATH", "/nonexistent", 1);  // no gnuplot (the shell and amcd are run by absolute path)
  const auto r = run_amcd("linearize --rpm 300 --points 50 --bode " + temp_path("no_gnuplot.png"));
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(has(r.err, "--bode")) << r.err;
  EXPECT_TRUE(has(r.err, "gnuplot is not installed")) << r.err;
  const auto bad = run_amcd("linearize --rpm 300 --points 50 --nyquist /nonexistent/dir/n.png");
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(has(bad.err, "--nyquist /nonexistent/dir/n.png")) << bad.err;
}

// Synthetic data never holds a cell that is not a finite number within the data limit.
TEST(SyntheticData, NoiseBeyondWhatDataCanHoldIsRefused) {
  const std::string out = temp_path("synth_noise.csv");
  const auto r = run_amcd("synth-data --dt 0.001 --print-interval 2 --rpm-final 30 --noise 1.7e308 --out " + out);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(has(r.err, "--noise")) << r.err;
  EXPECT_TRUE(has(r.err, "0..1 in")) << r.err;
  ASSERT_EQ(run_amcd("synth-data --dt 0.001 --print-interval 2 --rpm-final 30 --noise 1 --noise-current 100 "
                     "--noise-relative 10 --out " + out).status, 0);
  const TextTable t = read_text_csv(out);
  ASSERT_FALSE(t.rows.empty());
  for (const auto& row : t.rows)
    for (const std::string& cell : row) {
      const double v = std::stod(cell);
      EXPECT_TRUE(std::isfinite(v) && std::abs(v) <= 1e6) << cell;
    }
  std::remove(out.c_str());
}

// fit-warp's printed figures keep at least three significant digits (a standard deviation of
// a few micro-inches is not "0.000004").
TEST(Figures, FitWarpPrintsStandardDeviationsWithFourSignificantDigits) {
  const std::string data = temp_path("sd_data.csv");
  ASSERT_EQ(run_amcd("synth-data --dt 0.001 --print-interval 2 --rpm-initial 250 --rpm-final 400 --noise 1e-5 "
                     "--seed 3 --out " + data).status, 0);
  const auto r = run_amcd("fit-warp --dt 0.001 --data " + data);
  ASSERT_EQ(r.status, 0) << r.err;
  bool seen = false;
  for (const std::string& line : lines_of(r.out)) {
    if (line.find(" axial_warp ") == std::string::npos) continue;
    std::vector<std::string> words;
    std::istringstream in(line);
    for (std::string w; in >> w;) words.push_back(w);
    ASSERT_GE(words.size(), 4u) << line;
    const std::string& sd = words[3];
    std::string digits;
    for (char ch : sd.substr(0, sd.find_first_of("eE")))
      if (std::isdigit(static_cast<unsigned char>(ch))) digits += ch;
    digits.erase(0, digits.find_first_not_of('0'));
    EXPECT_GE(digits.size(), 3u) << line;
    seen = true;
  }
  EXPECT_TRUE(seen) << r.out;
  std::remove(data.c_str());
}

}  // namespace
}  // namespace amcd
