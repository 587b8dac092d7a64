// `amcd sweep`: identical results however the work is split (threads, MPI ranks), resume
// after a kill, bad study files, and the files are the study library's results.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include "amcd/apps/sweep_command.hpp"
#include "amcd/model/case_parameters.hpp"
#include "amcd/apps/plot.hpp"
#include "test_support.hpp"

namespace amcd {
namespace {

using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const char* kGrid = R"([case]
dt = 0.001
print_interval = 2
rpm_final = 30
axial_warp = 0.005

[grid]
kaa = [4000, 6000, 8000]
kar = { from = 10, to = 40, step = 15 }
)";

const char* kMonteCarlo = R"([case]
dt = 0.001
print_interval = 2
rpm_final = 30

[monte_carlo]
count = COUNT
seed = 11
mass = { normal = [1.54, 0.077] }
axial_warp = { uniform = [0.004, 0.006] }
)";

std::string monte_carlo(int count) {
  std::string s = kMonteCarlo;
  s.replace(s.find("COUNT"), 5, std::to_string(count));
  return s;
}

TEST(SweepCommand, SameResultsWithOneThreadTwoThreadsAndTwoMpiRanks) {
  const std::string study = temp_path("grid.toml"), a = temp_path("a.csv"), b = temp_path("b.csv"), c = temp_path("c.csv");
  write(study, kGrid);
  const auto one = run_amcd("sweep --study " + study + " --out " + a + " --threads 1 --no-plot");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(run_amcd("sweep --study " + study + " --out " + b + " --threads 2 --no-plot").status, 0);
  EXPECT_EQ(slurp(a), slurp(b));
  const auto t = testing::read_csv_lenient(a);
  ASSERT_EQ(t.rows.size(), 9u);  // 3 x 3
  EXPECT_EQ(t.header[0], "case");
  for (const char* col : {"kaa", "kar", "gprms", "gppp", "saturation_pct", "crbar", "cru", "touchdown"})
    EXPECT_NO_THROW(t.column(col)) << col;
  // Row-major, the first parameter slowest: case 4 is kaa 6000, kar 25.
  EXPECT_EQ(t.rows[4][t.column("kaa")], 6000.0);
  EXPECT_EQ(t.rows[4][t.column("kar")], 25.0);
  const bool mpi = one.err.find("built without MPI") == std::string::npos && std::system("command -v mpirun >/dev/null 2>&1") == 0;
  if (!mpi) GTEST_SKIP() << "amcd built without MPI or no mpirun: the MPI leg is skipped";
  // The ranks' stderr (and mpirun's own messages) kept, to be shown if the run fails.
  const std::string mpi_err = temp_path("mpi.err");
  const std::string cmd = std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 --oversubscribe ") +
                          AMCD_BINARY + " sweep --study " + study + " --out " + c + " --threads 1 --no-plot >/dev/null 2>" + mpi_err;
  const int raw = std::system(cmd.c_str());
  const std::string err_text = slurp(mpi_err);
  std::remove(mpi_err.c_str());
  ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0)
      << "mpirun -np 2 failed (wait status " << raw << "); its stderr:\n" << err_text;
  EXPECT_EQ(slurp(a), slurp(c));
  EXPECT_NE(err_text.find("on 2 rank(s)"), std::string::npos) << "mpirun -np 2 should split the cases:\n" << err_text;
  for (const auto& p : {study, a, b, c}) std::remove(p.c_str());
}

// No MPI launcher, no MPI: a sweep started from a shell never calls MPI_Init. An Open MPI
// setting that makes MPI_Init fail (a point-to-point layer that does not exist) shows it: the
// sweep still succeeds, and with --mpi on (MPI asked for) the same setting makes it fail.
TEST(SweepCommand, WithoutAnMpiLauncherMpiIsNeverStarted) {
  const std::string study = temp_path("no_mpi.toml"), out = temp_path("no_mpi.csv");
  write(study, "[case]\ndt = 0.001\nprint_interval = 0.01\nduration = 0.01\n\n[grid]\nkaa = [5000, 6000]\n");
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MV2_COMM_WORLD_SIZE"})
    ASSERT_EQ(std::getenv(name), nullptr) << name << " is set: this test must run outside an MPI launcher";
  ::setenv("OMPI_MCA_pml", "no_such_point_to_point_layer", 1);
  const auto plain = run_amcd("sweep --study " + study + " --out " + out + " --no-plot");
  std::remove(out.c_str());
  const auto asked = run_amcd("sweep --study " + study + " --out " + out + " --no-plot --mpi on");
  ::unsetenv("OMPI_MCA_pml");
  EXPECT_EQ(plain.status, 0) << plain.err;
  const bool built_with_mpi = plain.err.find("built without MPI") == std::string::npos;
  if (built_with_mpi) {
    EXPECT_NE(plain.err.find("1 rank(s) (no MPI launcher: MPI not started)"), std::string::npos) << plain.err;
    EXPECT_NE(asked.status, 0) << "--mpi on did not start MPI:\n" << asked.err;
  } else {
    EXPECT_EQ(asked.status, 2) << asked.err;
    EXPECT_NE(asked.err.find("--mpi on"), std::string::npos) << asked.err;
  }
  const auto bad = run_amcd("sweep --study " + study + " --out " + out + " --no-plot --mpi sometimes");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--mpi"), std::string::npos) << bad.err;
  for (const auto& p : {study, out, out + ".summary.json", out + ".lock"}) std::remove(p.c_str());
}

TEST(SweepCommand, SameBytesWhateverTheBatchWidth) {
  // 9 grid cases: widths that divide the count and widths that do not, against one at a time.
  const std::string study = temp_path("batch_grid.toml"), single = temp_path("batch1.csv");
  write(study, kGrid);
  const auto one = run_amcd("sweep --study " + study + " --out " + single + " --threads 1 --batch 1 --no-plot");
  ASSERT_EQ(one.status, 0) << one.err;
  for (const char* width : {"0", "2", "4", "8", "16"}) {
    const std::string out = temp_path(std::string("batch") + width + ".csv");
    const auto r = run_amcd("sweep --study " + study + " --out " + out + " --threads 2 --batch " + width + " --no-plot");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(slurp(out), slurp(single)) << "--batch " << width;
    EXPECT_EQ(slurp(out + ".summary.json"), slurp(single + ".summary.json")) << "--batch " << width;
    for (const auto& p : {out, out + ".summary.json"}) std::remove(p.c_str());
  }
  const auto bad = run_amcd("sweep --study " + study + " --out " + single + " --batch 3 --no-plot");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--batch"), std::string::npos) << bad.err;
  for (const auto& p : {study, single, single + ".summary.json"}) std::remove(p.c_str());
}

// With the polynomial sin/cos (the default) the batch computes the warp in vector registers:
// the bytes are the same for every batch width and thread count, and differ from the library's
// run (trig = "library") only in the last digits.
TEST(SweepCommand, PolynomialTrigGivesTheSameBytesWhateverTheBatchWidth) {
  std::string grid = kGrid;
  grid.replace(grid.find("axial_warp"), 0, "trig = \"polynomial\"\n");
  const std::string study = temp_path("poly_grid.toml"), single = temp_path("poly1.csv");
  write(study, grid);
  const auto one = run_amcd("sweep --study " + study + " --out " + single + " --threads 1 --batch 1 --no-plot");
  ASSERT_EQ(one.status, 0) << one.err;
  for (const char* width : {"0", "8"}) {
    const std::string out = temp_path(std::string("poly") + width + ".csv");
    const auto r = run_amcd("sweep --study " + study + " --out " + out + " --threads 2 --batch " + width + " --no-plot");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(slurp(out), slurp(single)) << "--batch " << width;
    for (const auto& p : {out, out + ".summary.json"}) std::remove(p.c_str());
  }
  const std::string library_study = temp_path("library_grid.toml"), library = temp_path("library.csv");
  std::string library_grid = kGrid;
  library_grid.replace(library_grid.find("axial_warp"), 0, "trig = \"library\"\n");
  write(library_study, library_grid);
  ASSERT_EQ(run_amcd("sweep --study " + library_study + " --out " + library + " --threads 2 --no-plot").status, 0);
  const auto a = testing::read_csv_lenient(single), b = testing::read_csv_lenient(library);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    const double x = a.rows[i][a.column("gppp")], y = b.rows[i][b.column("gppp")];
    EXPECT_NEAR(x, y, 1e-11 * std::abs(y)) << "case " << i;
  }
  for (const auto& p : {study, single, single + ".summary.json", library_study, library, library + ".summary.json"})
    std::remove(p.c_str());
}

// One default: a sweep row and `amcd simulate` of the same case, both with their default
// settings (batched lanes, polynomial sin/cos), give the same bits; with the library's sin/cos
// the same case differs in the last digits, so the comparison can tell them apart.
TEST(SweepCommand, ADefaultSweepRowIsTheDefaultSimulateOfItsCase) {
  const char* case_text = "dt = 0.002\nprint_interval = 5\nrpm_final = 150\naxial_warp = 0.005\n";
  const std::string study = temp_path("one_default.toml"), out = temp_path("one_default.csv");
  const std::string case_file = temp_path("one_default_case.toml"), csv = temp_path("one_default_simulate.csv");
  write(study, std::string("[case]\n") + case_text + "\n[grid]\nkaa = [4000, 6000]\nkar = [25, 40]\n");
  write(case_file, case_text);
  const auto sweep = run_amcd("sweep --study " + study + " --out " + out + " --threads 2 --no-plot");
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  const auto rows = testing::read_csv_lenient(out);
  ASSERT_EQ(rows.rows.size(), 4u);
  auto simulated_maxima = [&](const std::string& extra) {
    const auto r = run_amcd("simulate --config " + case_file + " --kaa 6000 --kar 25 --report none --csv " + csv + extra);
    EXPECT_EQ(r.status, 0) << r.err;
    const testing::Table t = testing::read_csv(csv);
    std::array<double, 3> m{0.0, 0.0, 0.0};  // GPPP, GPRMS (in), CRU (A): the sweep's maxima
    for (const auto& row : t.rows) {
      m[0] = std::max(m[0], row[t.column("GPPP")]);
      m[1] = std::max(m[1], row[t.column("GPRMS")]);
      m[2] = std::max(m[2], row[t.column("CRU")]);
    }
    return m;
  };
  const std::vector<double>& row = rows.rows[2];  // kaa 6000, kar 25
  ASSERT_EQ(row[rows.column("kaa")], 6000.0);
  ASSERT_EQ(row[rows.column("kar")], 25.0);
  const std::array<double, 3> by_default = simulated_maxima("");
  EXPECT_EQ(row[rows.column("gppp")], by_default[0]);
  EXPECT_EQ(row[rows.column("gprms")], by_default[1]);
  EXPECT_EQ(row[rows.column("cru")], by_default[2]);
  const std::array<double, 3> library = simulated_maxima(" --trig library");
  EXPECT_NE(row[rows.column("gppp")], library[0]);
  EXPECT_NEAR(row[rows.column("gppp")], library[0], 1e-12 * library[0]);
  for (const auto& p : {study, out, out + ".summary.json", case_file, csv}) std::remove(p.c_str());
}

TEST(SweepCommand, MonteCarloCasesDoNotDependOnTheCount) {
  const std::string s10 = temp_path("mc10.toml"), s20 = temp_path("mc20.toml"), a = temp_path("mc10.csv"), b = temp_path("mc20.csv");
  write(s10, monte_carlo(10));
  write(s20, monte_carlo(20));
  ASSERT_EQ(run_amcd("sweep --study " + s10 + " --out " + a + " --no-plot").status, 0);
  ASSERT_EQ(run_amcd("sweep --study " + s20 + " --out " + b + " --no-plot").status, 0);
  const std::string x = slurp(a), y = slurp(b);
  EXPECT_EQ(y.substr(0, x.size()), x);  // the first ten cases, bit for bit
  const auto t = testing::read_csv_lenient(b);
  EXPECT_EQ(t.rows.size(), 20u);
  double lo = 1e9, hi = -1e9;
  for (const auto& r : t.rows) lo = std::min(lo, r[t.column("axial_warp")]), hi = std::max(hi, r[t.column("axial_warp")]);
  EXPECT_GE(lo, 0.004);
  EXPECT_LE(hi, 0.006);
  EXPECT_NE(slurp(b + ".summary.json").find("\"yield\""), std::string::npos);
  for (const auto& p : {s10, s20, a, b}) std::remove(p.c_str());
}

TEST(SweepCommand, KilledSweepResumedEndsWithTheSameOutput) {
  const std::string study = temp_path("resume.toml"), full = temp_path("full.csv"), part = temp_path("part.csv");
  write(study, monte_carlo(24));
  ASSERT_EQ(run_amcd("sweep --study " + study + " --out " + full + " --no-plot").status, 0);
  // Kill a single-threaded run once it has written a few rows.
  const pid_t pid = testing::start_sweep(study, part);
  testing::wait_for_lines(part, 4, 2000);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  // Whatever the kill left (possibly a partial last line), --resume completes it.
  const auto r = run_amcd("sweep --study " + study + " --out " + part + " --resume --no-plot");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(part), slurp(full));
  // And a file cut in the middle of a line resumes too.
  const std::string text = slurp(full);
  write(part, text.substr(0, text.size() / 2));
  ASSERT_EQ(run_amcd("sweep --study " + study + " --out " + part + " --resume --no-plot").status, 0);
  EXPECT_EQ(slurp(part), text);
  for (const auto& p : {study, full, part}) std::remove(p.c_str());
}

// The command and the library are two doors onto one engine: the CSV and the summary the
// command writes are the library's results for the spec read_study() reads.
TEST(SweepCommand, CsvAndSummaryAreTheLibrarysResults) {
  const std::string study = temp_path("door.toml"), out = temp_path("door.csv");
  write(study, R"([case]
dt = 0.002
print_interval = 1
rpm_final = 30

[monte_carlo]
count = 8
seed = 3
kaa = { normal = [3000, 3000] }
axial_warp = { uniform = [0.0, 0.12] }

[metrics]
linear = true
linear_rpm_step = 15
)");
  const auto r = run_amcd("sweep --study " + study + " --out " + out + " --threads 2 --no-plot");
  ASSERT_EQ(r.status, 0) << r.err;
  const files::Study spec = files::read_study(study);
  EXPECT_EQ(spec.path, study);
  const optimize::StudyResult run = optimize::run_study(spec.spec);
  ASSERT_EQ(run.cases.size(), 8u);

  std::ifstream in(out);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto columns = optimize::study_columns(spec.spec);
  std::string header;
  for (const auto& c : columns) header += (header.empty() ? "" : ",") + c;
  EXPECT_EQ(line, header + ",row_check");  // the library's columns, then the file's row check
  std::set<std::string> statuses;
  for (const optimize::CaseResult& c : run.cases) {
    ASSERT_TRUE(std::getline(in, line));
    const auto cells = testing::split(line);  // the status word, then the row check, end every row
    const auto values = optimize::study_values(spec.spec, c);
    ASSERT_EQ(cells.size(), values.size() + 1) << line;
    EXPECT_EQ(cells.back().size(), 16u) << line;
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (const auto* word = std::get_if<std::string>(&values[k])) {
        EXPECT_EQ(cells[k], *word);
        statuses.insert(*word);
      } else if (std::isnan(std::get<double>(values[k]))) {
        EXPECT_EQ(cells[k], "") << columns[k] << " of case " << c.index;
      } else {
        EXPECT_EQ(std::stod(cells[k]), std::get<double>(values[k])) << columns[k] << " of case " << c.index;
      }
    }
  }
  EXPECT_GE(statuses.size(), 2u) << "the draw should mix statuses";
  optimize::StudySummary summary = optimize::summarize(spec.spec, run.cases);
  summary.study = study;
  EXPECT_EQ(nlohmann::json::parse(slurp(out + ".summary.json")), optimize::to_json(summary));
  for (const auto& p : {study, out, out + ".summary.json"}) std::remove(p.c_str());
}

TEST(SweepCommand, BadStudyFilesAreRefusedWithExitTwo) {
  const std::string study = temp_path("bad.toml"), out = temp_path("bad.csv");
  struct Case {
    std::string text;
    const char* expect;
  };
  const Case cases[] = {
      {"[case]\ndt = 0.001\n[grid]\nkaq = [1, 2]\n", ":4:"},                                      // unknown parameter
      {"[case]\n[grid]\nkaa = { from = 5, to = 1, step = 1 }\n", "empty range"},                  // empty range
      {"[case]\n[grid]\nkaa = []\n", "empty"},                                                      // empty list
      {"[case]\n[monte_carlo]\ncount = -5\nkaa = { normal = [5965, 300] }\n", "count"},            // negative count
      {"[case]\n[monte_carlo]\ncount = 5\nkaa = { gamma = [1, 2] }\n", "normal"},                   // unknown distribution
      {"[case]\n[monte_carlo]\ncount = 5\nkaa = { normal = [5965, -3] }\n", "standard deviation"}, // negative sd
      {"[case]\ndt = 0.001\n", "nothing is varied"},                                                // nothing varied
      {"[case]\n[grid]\nkaa = [1]\n[monte_carlo]\ncount = 1\n", "not both"},                      // both
      {"[case]\nbogus = 1\n[grid]\nkaa = [5000]\n", ":2:"},                                        // unknown case key
      {"[case\n", "malformed"},                                                                      // TOML syntax
      {"[case]\n[grid]\nkaa = [-100]\n", "kaa"},                                                    // out-of-range value
  };
  for (const Case& c : cases) {
    write(study, c.text);
    const auto r = run_amcd("sweep --study " + study + " --out " + out + " --no-plot");
    EXPECT_EQ(r.status, 2) << c.text << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.text << "\n" << r.err;
  }
  EXPECT_EQ(run_amcd("sweep --study /nonexistent/study.toml --out " + out).status, 2);
  write(study, kGrid);
  EXPECT_EQ(run_amcd("sweep --study " + study + " --out /nonexistent/dir/x.csv").status, 2);
  // --resume on another study's output.
  write(out, "case,x,y\n0,1,2\n");
  const auto r = run_amcd("sweep --study " + study + " --out " + out + " --resume --no-plot");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("header"), std::string::npos) << r.err;
  for (const auto& p : {study, out}) std::remove(p.c_str());
}

// The pictures: a grid's heat maps are filled cells on the grid nodes with the parameters'
// names and units and the nodes' values as ticks; a failed case is crossed out and named in
// the legend. gnuplot writes nothing on stderr (no warnings), and --quiet leaves stderr empty.
TEST(SweepCommand, GridHeatMapsAreFilledCellsWithNamedAxesAndNoGnuplotWarnings) {
  const std::string study = temp_path("heat.toml"), out = temp_path("heat.csv"), png = temp_path("heat_heatmaps.png");
  write(study, kGrid);
  const auto r = run_amcd("sweep --study " + study + " --csv " + out + " --threads 2 --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no progress (--quiet) and no gnuplot warning
  EXPECT_EQ(slurp(png).substr(0, 8), "\x89PNG\r\n\x1a\n");

  const files::Study s = files::read_study(study);
  const optimize::StudyResult result = optimize::run_study(s.spec);
  const optimize::StudySummary summary = optimize::summarize(s.spec, result.cases);
  const apps::SweepPlot plot = apps::sweep_plot(s, png, result.cases, summary);
  EXPECT_EQ(plot.panels, (std::vector<std::string>{"GPRMS, largest (in)", "GPPP, largest (in)",
                                                   "driver saturation CNG + CPS, mean (%)", "CRBAR, mean supply current (A)",
                                                   "CRU, largest supply current (A)"}));
  EXPECT_TRUE(plot.legend.empty());  // every case ok: nothing to mark
  EXPECT_TRUE(apps::gnuplot_legend(plot.script).empty());
  EXPECT_NE(plot.script.find("with image"), std::string::npos);
  EXPECT_NE(plot.script.find("set xlabel 'kaa (A/ft)'"), std::string::npos) << plot.script;
  EXPECT_NE(plot.script.find("set ylabel 'kar (A*s/ft)'"), std::string::npos);
  EXPECT_NE(plot.script.find("set xtics (\"4000\" 0, \"6000\" 1, \"8000\" 2)"), std::string::npos);
  EXPECT_NE(plot.script.find("set ytics (\"10\" 0, \"25\" 1, \"40\" 2)"), std::string::npos);
  EXPECT_NE(plot.script.find("set xrange [-0.5:2.5"), std::string::npos);  // cells centred on the nodes

  std::vector<optimize::CaseResult> rows = result.cases;
  rows[4].status = optimize::CaseStatus::kTouchdown;
  const apps::SweepPlot marked = apps::sweep_plot(s, png, rows, optimize::summarize(s.spec, rows));
  EXPECT_EQ(marked.legend, std::vector<std::string>{"touchdown or failed case"});
  EXPECT_EQ(apps::gnuplot_legend(marked.script), marked.legend);  // what the script draws
  EXPECT_NE(marked.script.find("$failed << EOD\n1 1\nEOD"), std::string::npos);  // case 4 = kaa 6000, kar 25
  for (const auto& p : {study, out, out + ".summary.json", png}) std::remove(p.c_str());
}

// Monte Carlo histograms: the metric with its unit on x, cases on y, the pass/fail limits
// drawn and named (saturation: only 0 % passes; CRU: the supply limit CRLIM).
TEST(SweepCommand, MonteCarloHistogramsHaveAxisLabelsAndTheLimitsInTheLegend) {
  const std::string study = temp_path("hist.toml"), out = temp_path("hist.csv"), png = temp_path("hist.png");
  write(study, monte_carlo(8));
  const auto r = run_amcd("sweep --study " + study + " --out " + out + " --plot " + png + " --json " + out + ".json --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(slurp(png).substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_TRUE(nlohmann::json::parse(slurp(out + ".json")).contains("yield"));  // --json: the summary

  const files::Study s = files::read_study(study);
  const optimize::StudyResult result = optimize::run_study(s.spec);
  const optimize::StudySummary summary = optimize::summarize(s.spec, result.cases);
  const apps::SweepPlot plot = apps::sweep_plot(s, png, result.cases, summary);
  long unsaturated = 0, below_crlim = 0;
  const double crlim = get_case_parameter(s.spec.base, "crlim");
  for (const auto& c : result.cases) {
    unsaturated += c.metrics->saturation_pct == 0.0;
    below_crlim += c.metrics->cru < crlim;
  }
  char saturation[96], supply[96];
  std::snprintf(saturation, sizeof saturation, "pass: 0 %% (%.1f%% of cases)", 100.0 * unsaturated / 8);
  std::snprintf(supply, sizeof supply, "CRLIM %g A: %.1f%% of cases below", crlim, 100.0 * below_crlim / 8);
  // Panels in order: GPRMS, GPPP, saturation (with its limit), CRBAR, CRU (with CRLIM).
  EXPECT_EQ(plot.legend, (std::vector<std::string>{"8 cases", "8 cases", "8 cases", saturation, "8 cases", "8 cases", supply}));
  EXPECT_EQ(plot.panels.size(), 6u);
  EXPECT_EQ(apps::gnuplot_legend(plot.script), plot.legend);  // what the script draws
  EXPECT_EQ(plot.panels.back(), "yield: cases that pass (%)");
  EXPECT_NE(plot.script.find("set xlabel 'CRU, largest supply current (A)'"), std::string::npos);
  EXPECT_NE(plot.script.find("set ylabel 'cases'"), std::string::npos);
  for (const auto& p : {study, out, out + ".json", png}) std::remove(p.c_str());
}

}  // namespace
}  // namespace amcd
