// Output files (the output side): a write error is a message naming the file and
// exit 2, never exit 0; an existing output is left as it was when a run fails (bad input or a
// failed write); an output that is an input is refused; a second sweep on one --out is refused;
// the sweep's final sorted rewrite failing leaves the streamed rows. Full disks are a /dev/full
// device and, where mount(2) is allowed (root), a small tmpfs; those tests skip otherwise.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include "amcd/apps/output_files.hpp"
#include "amcd/optimize/warp_fit.hpp"
#include "test_support.hpp"

namespace amcd {
namespace {

namespace fs = std::filesystem;
using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const char* kShort = "--dt 0.001 --print-interval 2 --rpm-final 30 ";

const char* kGrid = R"([case]
dt = 0.001
print_interval = 2
rpm_final = 30
axial_warp = 0.005

[grid]
kaa = { from = 4000, to = 8000, step = 50 }
kar = { from = 10, to = 40, step = 10 }
)";

/// A fresh directory of its own for a test.
std::string fresh_dir(const std::string& name) {
  const std::string d = temp_path(name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// The names in a directory (temporary files left behind would show here).
std::set<std::string> names_in(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

bool have_dev_full() {
  struct stat st {};
  return ::stat("/dev/full", &st) == 0 && S_ISCHR(st.st_mode);
}

// ------------------------------------------------------------------ /dev/full, every command

struct FullCase {
  std::string name, args;  // OUT is replaced by /dev/full
};

std::ostream& operator<<(std::ostream& os, const FullCase& c) { return os << c.name; }

class WriteErrorOnDevFull : public ::testing::TestWithParam<FullCase> {};

TEST_P(WriteErrorOnDevFull, ExitsTwoNamingTheFileAndTheOsError) {
  if (!have_dev_full()) GTEST_SKIP() << "no /dev/full";
  std::string args = GetParam().args;
  if (args.find("DATA") != std::string::npos) {
    const std::string data = temp_path("full_data.csv");
    ASSERT_EQ(run_amcd("synth-data --dt 0.001 --print-interval 2 --rpm-initial 250 --rpm-final 300 --out " + data).status, 0);
    args.replace(args.find("DATA"), 4, data);
  }
  if (args.find("STUDY") != std::string::npos) {
    const std::string study = temp_path("full_study.toml");
    write(study, kGrid);
    args.replace(args.find("STUDY"), 5, study);
  }
  if (args.find("CSV") != std::string::npos) args.replace(args.find("CSV"), 3, temp_path("full_table.csv"));
  args.replace(args.find("OUT"), 3, "/dev/full");
  const auto r = run_amcd(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Commands, WriteErrorOnDevFull,
    ::testing::Values(
        FullCase{"simulate_csv", std::string("simulate --report none ") + kShort + "--csv OUT"},
        FullCase{"simulate_history", std::string("simulate --report none ") + kShort + "--history OUT"},
        FullCase{"linearize_json", "linearize --rpm 300 --json OUT"},
        FullCase{"linearize_sensitivity", "linearize --rpm 300 --sensitivity OUT"},
        FullCase{"campbell_csv", "campbell --rpm-min 0 --rpm-max 200 --rpm-step 100 --csv OUT"},
        FullCase{"campbell_json", "campbell --rpm-min 0 --rpm-max 200 --rpm-step 100 --json OUT"},
        FullCase{"campbell_transmissibility", "campbell --rpm-min 0 --rpm-max 200 --rpm-step 100 --transmissibility OUT"},
        FullCase{"tune_json", std::string("tune ") + kShort + "--tune kar --max-evaluations 3 --json OUT"},
        FullCase{"tune_csv", std::string("tune ") + kShort + "--tune kar --max-evaluations 3 --csv OUT"},
        FullCase{"tune_intervals", std::string("tune ") + kShort + "--tune kar --max-evaluations 3 --intervals OUT"},
        FullCase{"fit_json", "fit-warp --data DATA --dt 0.001 --max-iterations 2 --json OUT"},
        FullCase{"fit_csv", "fit-warp --data DATA --dt 0.001 --max-iterations 2 --csv OUT"},
        FullCase{"synth_data", std::string("synth-data ") + kShort + "--out OUT"},
        FullCase{"sweep_json", "sweep --study STUDY --no-plot --threads 1 --out CSV --json OUT"},
        // Pictures: gnuplot's own write is not checked by gnuplot (it exits 0 on a full device).
        FullCase{"simulate_plot", std::string("simulate --report none ") + kShort + "--plot OUT"},
        FullCase{"linearize_plot", "linearize --rpm 300 --points 50 --plot OUT"},
        FullCase{"linearize_bode", "linearize --rpm 300 --points 50 --bode OUT"},
        FullCase{"linearize_nyquist", "linearize --rpm 300 --points 50 --nyquist OUT"},
        FullCase{"campbell_plot", "campbell --rpm-min 0 --rpm-max 200 --rpm-step 100 --csv CSV --plot OUT"},
        FullCase{"tune_plot", std::string("tune ") + kShort + "--tune kar --max-evaluations 3 --intervals CSV --plot OUT"},
        FullCase{"fit_plot", "fit-warp --data DATA --dt 0.001 --max-iterations 2 --csv CSV --plot OUT"},
        FullCase{"sweep_plot", "sweep --study STUDY --threads 1 --out CSV --plot OUT"}),
    [](const ::testing::TestParamInfo<FullCase>& info) { return info.param.name; });

TEST(OutputFiles, SynthDataLibraryWriteToAFullDeviceThrowsNamingIt) {
  if (!have_dev_full()) GTEST_SKIP() << "no /dev/full";
  SimulationCase c;
  c.run.time_step = 0.001, c.run.print_interval = 2, c.run.rpm_final = 30;
  try {
    optimize::write_synthetic_data(c, optimize::SynthOptions{}, std::string("/dev/full"));
    FAIL() << "no exception";
  } catch (const optimize::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------ existing outputs kept

TEST(OutputFiles, ExistingOutputsAreLeftByteIdenticalWhenTheRunFailsOnBadInput) {
  const std::string dir = fresh_dir("keep");
  const std::string old_text = "the previous file\n1,2,3\n";
  const std::string out = dir + "/out.csv", js = dir + "/out.json", data = dir + "/data.csv";
  write(out, old_text);
  write(js, old_text);
  const std::vector<std::string> runs = {
      "simulate --report none --dt -1 --csv " + out,
      "simulate --report none --config " + dir + "/missing.toml --csv " + out,
      "fit-warp --data " + dir + "/missing.csv --dt 0.001 --json " + js + " --csv " + out,
      "fit-warp --data " + dir + "/missing.csv --dt 0.001 --json " + js + " --plot " + dir + "/p.png",
      "linearize --rpm 300 --mass 500 --json " + js + " --bode " + dir + "/p.png",  // no equilibrium
      "campbell --rpm-min 0 --rpm-max 100 --rpm-step 100 --json " + js + " --plot " + dir + "/p.png",
      "tune --tune nonsense --json " + js + " --csv " + out,
      "synth-data --dt -1 --out " + out,
  };
  for (const std::string& args : runs) {
    const auto r = run_amcd(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(slurp(out), old_text) << args;
    EXPECT_EQ(slurp(js), old_text) << args;
  }
  EXPECT_EQ(names_in(dir), (std::set<std::string>{"out.csv", "out.json"}));  // no temporary file left
  fs::remove_all(dir);
}

TEST(OutputFiles, ACompletedRunReplacesTheOldFileAndLeavesNoTemporaryFile) {
  const std::string dir = fresh_dir("replace");
  const std::string out = dir + "/out.csv";
  write(out, "old\n");
  ::chmod(out.c_str(), 0640);
  const auto r = run_amcd(std::string("simulate --report none ") + kShort + "--csv " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(out).find("TIME,RPM,GPBAR"), std::string::npos);
  struct stat st {};
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);  // the old file's permissions are kept
  EXPECT_EQ(names_in(dir), std::set<std::string>{"out.csv"});
  fs::remove_all(dir);
}

TEST(OutputFiles, TouchdownStillCommitsEveryCompletedInterval) {
  const std::string dir = fresh_dir("td");
  const std::string out = dir + "/td.csv";
  write(out, "old\n");
  const auto r = run_amcd("simulate --dt 0.001 --print-interval 1 --rpm-final 400 --axial-warp 0.05 --report none --csv " + out);
  EXPECT_EQ(r.status, 3) << r.err;
  const auto t = testing::read_csv_lenient(out);
  EXPECT_GE(t.rows.size(), 2u);
  EXPECT_EQ(names_in(dir), std::set<std::string>{"td.csv"});
  fs::remove_all(dir);
}

// ------------------------------------------------------------------ output == input, directories

TEST(OutputFiles, AnOutputThatIsAnInputIsRefusedAndTheInputIsUnchanged) {
  const std::string dir = fresh_dir("same");
  const std::string config = dir + "/c.toml", study = dir + "/s.toml", data = dir + "/d.csv", link = dir + "/l.toml";
  write(config, "rpm_final = 30\ndt = 0.001\nprint_interval = 2\n");
  write(study, kGrid);
  ASSERT_EQ(run_amcd("synth-data --dt 0.001 --print-interval 2 --rpm-initial 250 --rpm-final 300 --out " + data).status, 0);
  fs::create_symlink(config, link);
  const std::string config_text = slurp(config), study_text = slurp(study), data_text = slurp(data);
  struct Run {
    std::string args, output_option, input_option;
  };
  const std::vector<Run> runs = {
      {"simulate --report none --config " + config + " --csv " + config, "--csv", "--config"},
      {"simulate --report none --config " + config + " --history " + link, "--history", "--config"},
      {"sweep --study " + study + " --out " + study + " --no-plot", "--out", "--study"},
      {"fit-warp --data " + data + " --csv " + data + " --dt 0.001", "--csv", "--data"},
      {"fit-warp --data " + data + " --json " + data + " --dt 0.001", "--json", "--data"},
      {"linearize --rpm 300 --config " + config + " --json " + config, "--json", "--config"},
      {"synth-data --config " + config + " --out " + config, "--out", "--config"},
      {"simulate --report none --csv " + dir + "/x.csv --history " + dir + "/./x.csv", "--csv", "--history"},
  };
  for (const Run& run : runs) {
    const auto r = run_amcd(run.args);
    EXPECT_EQ(r.status, 2) << run.args << "\n" << r.err;
    EXPECT_NE(r.err.find("same file"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(run.output_option), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(run.input_option), std::string::npos) << r.err;
  }
  EXPECT_EQ(slurp(config), config_text);
  EXPECT_EQ(slurp(study), study_text);
  EXPECT_EQ(slurp(data), data_text);
  EXPECT_FALSE(fs::exists(dir + "/x.csv"));
  fs::remove_all(dir);
}

TEST(OutputFiles, ADirectoryAsAnOutputIsRefusedBeforeTheRun) {
  const std::string dir = fresh_dir("dirout");
  const std::string study = dir + "/s.toml", out = dir + "/r.csv";
  write(study, kGrid);
  fs::create_directories(out + ".summary.json");  // the sweep's summary path is a directory
  auto r = run_amcd("sweep --study " + study + " --out " + out + " --no-plot");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("r.csv.summary.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("cases/s"), std::string::npos) << "the sweep ran: " << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = run_amcd(std::string("simulate --report none ") + kShort + "--csv " + dir);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("directory"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

// ------------------------------------------------------------------ concurrent sweeps

TEST(OutputFiles, ASecondSweepOnTheSameOutIsRefusedAtOnce) {
  const std::string dir = fresh_dir("lock");
  const std::string study = dir + "/s.toml", out = dir + "/r.csv", reference = dir + "/ref.csv";
  std::string grid = kGrid;  // 1,604 cases: several seconds on one thread, longer than a second start-up
  grid.replace(grid.find("step = 50"), 9, "step = 10");
  write(study, grid);
  const pid_t pid = testing::start_sweep(study, out);
  testing::wait_for_lines(out, 3, 3000);  // the first sweep has written a few rows, so it holds the lock
  const auto second = run_amcd("sweep --study " + study + " --out " + out + " --threads 1 --no-plot");
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(second.status, 2) << second.err;
  EXPECT_NE(second.err.find("r.csv"), std::string::npos) << second.err;
  EXPECT_NE(second.err.find("lock"), std::string::npos) << second.err;
  EXPECT_EQ(second.err.find("already done"), std::string::npos) << "refused at once, before any case: " << second.err;
  // The first sweep's output is whole: the same as a sweep alone.
  ASSERT_EQ(run_amcd("sweep --study " + study + " --out " + reference + " --no-plot").status, 0);
  EXPECT_EQ(slurp(out), slurp(reference));
  fs::remove_all(dir);
}

// ------------------------------------------------------------------ a small full filesystem

/// A tmpfs of `kib` KiB mounted on a fresh directory, or empty if mounting is not allowed.
struct SmallFilesystem {
  std::string dir;
  explicit SmallFilesystem(const std::string& name, int kib) {
    const std::string d = fresh_dir(name);
    const std::string command = "mount -t tmpfs -o size=" + std::to_string(kib) + "k tmpfs " + d + " 2>/dev/null";
    if (std::system(command.c_str()) == 0) dir = d;
    else fs::remove_all(d);
  }
  ~SmallFilesystem() {
    if (dir.empty()) return;
    (void)std::system(("umount " + dir).c_str());
    fs::remove_all(dir);
  }
  /// Fills the filesystem so that `free_bytes` (rounded to pages) remain.
  void leave_free(long free_bytes) const {
    struct statvfs v {};
    ASSERT_EQ(::statvfs(dir.c_str(), &v), 0);
    const long available = static_cast<long>(v.f_bavail * v.f_frsize);
    const long fill = available - free_bytes;
    ASSERT_GT(fill, 0);
    std::ofstream(dir + "/fill") << std::string(static_cast<std::size_t>(fill), 'x');
  }
};

TEST(OutputFiles, AFullDiskLeavesTheExistingOutputAsItWas) {
  SmallFilesystem small("tmpfs_keep", 64);
  if (small.dir.empty()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const std::string out = small.dir + "/out.csv";
  const std::string old_text = "the previous results\n";
  write(out, old_text);
  small.leave_free(4096);  // one page: less than the run writes (about 11 kB)
  const auto r = run_amcd("simulate --report none --dt 0.0005 --print-interval 10 --rpm-final 300 --csv " + out);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out), old_text);
  EXPECT_EQ(names_in(small.dir), (std::set<std::string>{"fill", "out.csv"}));
}

TEST(OutputFiles, TheSweepsFinalRewriteFailingLeavesTheStreamedRows) {
  SmallFilesystem small("tmpfs_sweep", 256);
  if (small.dir.empty()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const std::string reference = temp_path("sweep_reference.csv"), study = temp_path("sweep_small.toml");
  write(study, kGrid);
  ASSERT_EQ(run_amcd("sweep --study " + study + " --out " + reference + " --no-plot").status, 0);
  const std::string complete = slurp(reference);
  // Room for the streamed file, not for a second copy of it (the sorted rewrite).
  const long size = static_cast<long>(complete.size());
  small.leave_free(size + size / 2);
  const std::string out = small.dir + "/r.csv";
  const auto r = run_amcd("sweep --study " + study + " --out " + out + " --threads 2 --no-plot");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("r.csv"), std::string::npos) << r.err;
  // Every row is there (in the order they finished), and --resume completes the file once there is room.
  std::multiset<std::string> streamed, expected;
  std::string line;
  for (std::istringstream in(slurp(out)); std::getline(in, line);) streamed.insert(line);
  for (std::istringstream in(complete); std::getline(in, line);) expected.insert(line);
  EXPECT_EQ(streamed, expected);
  std::remove((small.dir + "/fill").c_str());
  const auto resumed = run_amcd("sweep --study " + study + " --out " + out + " --resume --no-plot");
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(slurp(out), complete);
  std::remove(reference.c_str());
  std::remove((reference + ".summary.json").c_str());
  std::remove((reference + ".lock").c_str());
  std::remove(study.c_str());
}

}  // namespace
}  // namespace amcd

// ------------------------------------------------------------------ "-": standard output

namespace amcd {
namespace {

TEST(OutputFiles, DashWritesTheDocumentToStandardOutputAndTheReportToStandardError) {
  // linearize --json -: standard output is the JSON document alone.
  const auto j = run_amcd("linearize --rpm 500 --points 50 --json -");
  ASSERT_EQ(j.status, 0) << j.err;
  const nlohmann::json document = nlohmann::json::parse(j.out);  // throws if anything else is mixed in
  EXPECT_EQ(document["rpm"].get<double>(), 500.0);
  EXPECT_NE(j.err.find("AMCD linearization at 500"), std::string::npos) << j.err;
  EXPECT_FALSE(std::filesystem::exists("-"));  // no file named "-"
  // The same document as --json FILE writes.
  const std::string file = temp_path("dash.json");
  ASSERT_EQ(run_amcd("linearize --rpm 500 --points 50 --json " + file).status, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(file)), document);
  // simulate --csv -: the interval table on standard output, byte for byte the file's.
  const std::string csv = temp_path("dash.csv");
  const auto s = run_amcd(std::string("simulate ") + kShort + "--csv -");
  ASSERT_EQ(s.status, 0) << s.err;
  ASSERT_EQ(run_amcd(std::string("simulate ") + kShort + "--csv " + csv).status, 0);
  EXPECT_EQ(s.out, slurp(csv));
  EXPECT_NE(s.out.find(std::string("\n") + apps::kIntervalCsvHeader + "\n"), std::string::npos) << s.out.substr(0, 400);
  EXPECT_EQ(s.out.find("AMCD"), std::string::npos) << "the report went to standard output";
  // Two outputs on standard output: refused before anything is written.
  const auto two = run_amcd("linearize --rpm 500 --json - --sensitivity -");
  EXPECT_EQ(two.status, 2);
  EXPECT_NE(two.err.find("only one output can go to standard output"), std::string::npos) << two.err;
  EXPECT_EQ(two.out, "");
  for (const auto& p : {file, csv}) std::remove(p.c_str());
}

}  // namespace
}  // namespace amcd
