// Hostile inputs (the input side): FIFOs, directories and devices as input files,
// deep TOML, huge and non-finite data, the work bound, grid overflow, errors that must exit 2,
// and damaged rows of a resumed sweep. Every run has a timeout so a regression fails instead
// of hanging.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_support.hpp"

namespace amcd {
namespace {

using testing::slurp;
using testing::temp_path;

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// `amcd ARGS` under `timeout 20` (or AMCD_TEST_HANG_SECONDS, for slow builds: under
/// AddressSanitizer one amcd sweep spends about 15 s in the leak check at exit): status 124
/// if it hung.
testing::CommandResult run_bounded(const std::string& args) {
  static int counter = 0;
  const std::string tag = std::to_string(++counter);
  const std::string out = temp_path("lim_out" + tag), err = temp_path("lim_err" + tag);
  const char* hang = std::getenv("AMCD_TEST_HANG_SECONDS");
  const int seconds = hang && std::atoi(hang) > 0 ? std::atoi(hang) : 20;
  const std::string command = "timeout " + std::to_string(seconds) + " " + std::string(AMCD_BINARY) + " " + args +
                              " >" + out + " 2>" + err + " </dev/null";
  const int raw = std::system(command.c_str());
  testing::CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const char* kStudy = R"([case]
dt = 0.001
print_interval = 2
rpm_final = 30
axial_warp = 0.005

[grid]
kaa = [4000, 6000, 8000]
kar = [10, 25]
)";

TEST(InputFiles, FifoAsAnyInputIsRefusedAtOnce) {
  const std::string fifo = temp_path("input.fifo"), study = temp_path("fifo_study.toml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  write(study, kStudy);
  struct Case {
    std::string args, names;
  };
  const Case cases[] = {
      {"simulate --config " + fifo, "--config"},
      {"sweep --no-plot --study " + fifo + " --out " + temp_path("fifo_out.csv"), "--study"},
      {"fit-warp --dt 0.001 --data " + fifo, "--data"},
      {"sweep --no-plot --study " + study + " --resume --out " + fifo, "--resume"},
  };
  for (const Case& c : cases) {
    const auto r = run_bounded(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(has(r.err, "FIFO")) << r.err;
    EXPECT_TRUE(has(r.err, c.names)) << r.err;
    EXPECT_TRUE(has(r.err, fifo)) << r.err;
  }
  std::remove(fifo.c_str());
  std::remove(study.c_str());
}

TEST(InputFiles, DirectoryDeviceAndMissingConfigAreRefused) {
  const std::string dir = temp_path("config_dir");
  ::mkdir(dir.c_str(), 0700);
  for (const std::string& path : {dir, std::string("/dev/zero"), std::string("/dev/urandom")}) {
    const auto r = run_bounded("simulate --config " + path);
    EXPECT_EQ(r.status, 2) << path << "\n" << r.err;
    EXPECT_TRUE(has(r.err, "--config " + path)) << r.err;
    EXPECT_TRUE(has(r.err, "not a regular file")) << r.err;
  }
  const auto missing = run_bounded("simulate --config " + dir + "/none.toml");
  EXPECT_EQ(missing.status, 2);
  EXPECT_TRUE(has(missing.err, "no such file")) << missing.err;
  EXPECT_FALSE(has(missing.err, "malformed")) << missing.err;
  const auto dev = run_bounded("fit-warp --dt 0.001 --data /dev/zero");
  EXPECT_EQ(dev.status, 2) << dev.err;
  EXPECT_TRUE(has(dev.err, "a device")) << dev.err;
  const std::string study = temp_path("dir_study.toml");
  write(study, kStudy);
  const auto resume_dir = run_bounded("sweep --no-plot --study " + study + " --resume --out " + dir);
  EXPECT_EQ(resume_dir.status, 2) << resume_dir.err;
  EXPECT_TRUE(has(resume_dir.err, dir + ": is a directory")) << resume_dir.err;
  std::remove(study.c_str());
  ::rmdir(dir.c_str());
}

TEST(InputFiles, DeepTomlIsRefusedWithFileAndLine) {
  const std::string f = temp_path("deep.toml");
  std::string dotted = "dt = 0.001\n", header = "dt = 0.001\n[", inline_tables = "dt = 0.001\nx = ", arrays = "x = ";
  for (int i = 0; i < 35000; ++i) dotted += i ? ".a" : "a";
  dotted += " = 1\n";
  for (int i = 0; i < 35000; ++i) header += i ? ".a" : "a";
  header += "]\n";
  for (int i = 0; i < 35000; ++i) inline_tables += "{a = ";
  inline_tables += "1" + std::string(35000, '}') + "\n";
  arrays += std::string(35000, '[') + std::string(35000, ']') + "\n";
  const struct {
    std::string text, line;
  } cases[] = {{dotted, ":2:"}, {header, ":2:"}, {inline_tables, ":2:"}, {arrays, ":1:"}};
  for (const auto& c : cases) {
    write(f, c.text);
    const auto r = run_bounded("simulate --config " + f);
    EXPECT_EQ(r.status, 2) << r.err.substr(0, 300);
    EXPECT_TRUE(has(r.err, f + c.line)) << r.err.substr(0, 300);
    EXPECT_TRUE(has(r.err, "nested more than 64")) << r.err.substr(0, 300);
    write(f, "[case]\n" + c.text + "[grid]\nkaa = [1, 2]\n");
    const auto s = run_bounded("sweep --no-plot --study " + f + " --out " + temp_path("deep.csv"));
    EXPECT_EQ(s.status, 2) << s.err.substr(0, 300);
    EXPECT_TRUE(has(s.err, "nested more than 64")) << s.err.substr(0, 300);
  }
  // Strings and comments do not count; a normal file still runs.
  write(f, "# [[[[{{{{ a.b.c.d\nintegrator = \"rk4\"  # ]]]] {{{{ [[[[\ndt = 0.001\nduration = 0.01\nprint_interval = 0.005\n");
  EXPECT_EQ(run_bounded("simulate --config " + f).status, 0);
  std::remove(f.c_str());
}

TEST(InputFiles, HugeAndNonFiniteDataAreRefusedWithFileAndLine) {
  const std::string f = temp_path("huge.csv");
  const struct {
    const char* text;
    const char* expect;
  } cases[] = {
      {"TIME,RPM,GPPP\n0,300,0.001\n10,310,1e300\n20,320,0.001\n", ":3:"},
      {"TIME,RPM,GPPP\n0,300,0.001\n10,310,-1e300\n20,320,0.001\n", ":3:"},
      {"TIME,RPM,GPPP\n0,300,0.001\n10,310,0.001\n20,320,inf\n", ":4:"},
      {"TIME,RPM,GPPP\n0,300,0.001\n10,310,0.001\n20,320,1e999\n", ":4:"},
      {"TIME,RPM,GPPP\n0,300,0.001\n10,2e6,0.001\n20,320,0.001\n", ":3:"},
  };
  for (const auto& c : cases) {
    write(f, c.text);
    const auto r = run_bounded("fit-warp --dt 0.001 --data " + f);
    EXPECT_EQ(r.status, 2) << c.text << r.err;
    EXPECT_TRUE(has(r.err, f + c.expect)) << c.text << r.err;
  }
  // One line longer than 1 MiB.
  write(f, "TIME,RPM,GPPP\n0,300," + std::string(2 << 20, '1') + "\n");
  const auto r = run_bounded("fit-warp --dt 0.001 --data " + f);
  EXPECT_EQ(r.status, 2) << r.err.substr(0, 300);
  EXPECT_TRUE(has(r.err, f + ":2:")) << r.err.substr(0, 300);
  EXPECT_TRUE(has(r.err, "longer than the limit")) << r.err.substr(0, 300);
  std::remove(f.c_str());
}

TEST(WorkBound, RunsAboveTheLimitAreRefusedWithTheFigure) {
  const std::string f = temp_path("bound.toml");
  const auto tiny = run_bounded("simulate --dt 1e-300 --print-interval 1e-300");
  EXPECT_EQ(tiny.status, 2) << tiny.err;
  EXPECT_TRUE(has(tiny.err, "controller samples")) << tiny.err;
  write(f, "dt = 4.9e-324\n");
  const auto denormal = run_bounded("simulate --config " + f);
  EXPECT_EQ(denormal.status, 2) << denormal.err;
  EXPECT_TRUE(has(denormal.err, "controller samples")) << denormal.err;
  write(f, "print_interval = 1e100\n");
  const auto long_print = run_bounded("simulate --config " + f);
  EXPECT_EQ(long_print.status, 2) << long_print.err;
  EXPECT_TRUE(has(long_print.err, "max-samples")) << long_print.err;
  // 1 s at dt 1 ms: about 1001 samples; the figure is in the message and --max-samples raises the bound.
  const std::string run = "simulate --dt 0.001 --print-interval 0.5 --duration 1";
  const auto low = run_bounded(run + " --max-samples 500");
  EXPECT_EQ(low.status, 2) << low.err;
  EXPECT_TRUE(has(low.err, "1e+03 controller samples")) << low.err;
  EXPECT_TRUE(has(low.err, "limit of 500")) << low.err;
  EXPECT_EQ(run_bounded(run + " --max-samples 2000").status, 0);
  write(f, "max_samples = 500\n");
  EXPECT_EQ(run_bounded(run + " --config " + f).status, 2);
  // The spin-up's length counts: 0 -> 1000 rpm at 1e-6 lb ft takes about 1e9 s.
  const auto slow = run_bounded("simulate --spin-torque 1e-6");
  EXPECT_EQ(slow.status, 2) << slow.err;
  EXPECT_TRUE(has(slow.err, "controller samples")) << slow.err;
  // Rows: print_interval = dt over a long run.
  const auto rows = run_bounded("simulate --dt 0.001 --print-interval 0.001 --duration 20000 --max-samples 1e12");
  EXPECT_EQ(rows.status, 2) << rows.err;
  EXPECT_TRUE(has(rows.err, "rows")) << rows.err;
  std::remove(f.c_str());
}

TEST(WorkBound, GridCaseCountOverflowIsRefused) {
  const std::string f = temp_path("overflow.toml");
  write(f, "[case]\ndt = 0.001\n[grid]\nkaa = { from = 0, to = 65535, step = 1 }\nkar = { from = 0, to = 65535, step = 1 }\n"
           "kra = { from = 0, to = 65535, step = 1 }\nkrr = { from = 0, to = 65535, step = 1 }\n");
  const auto r = run_bounded("sweep --no-plot --study " + f + " --out " + temp_path("overflow.csv"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(has(r.err, "1.84467e+19 cases")) << r.err;
  write(f, "[case]\ndt = 0.001\n[grid]\nkaa = { from = 0, to = 1e300, step = 1e-300 }\n");
  const auto range = run_bounded("sweep --no-plot --study " + f + " --out " + temp_path("overflow.csv"));
  EXPECT_EQ(range.status, 2) << range.err;
  EXPECT_TRUE(has(range.err, "more than a million")) << range.err;
  std::remove(f.c_str());
}

TEST(ExitStatus, BadInputsExitTwoNotOne) {
  // No equilibrium: the same status as simulate's.
  const auto synth = run_bounded("synth-data --mass 1000 --out " + temp_path("synth.csv"));
  EXPECT_EQ(synth.status, 2) << synth.err;
  EXPECT_TRUE(has(synth.err, "equilibrium")) << synth.err;
  EXPECT_EQ(run_bounded("simulate --mass 1000").status, 2);
  const auto kra = run_bounded("linearize --rpm 500 --kra 1.7976931348623157e308");
  EXPECT_TRUE(has(kra.err, "gains")) << kra.err;
  EXPECT_EQ(kra.status, 2) << kra.err;
  EXPECT_FALSE(has(kra.err, "internal error")) << kra.err;
  // A diverged run: exit 3 and no text in the partial row's number cells.
  const std::string csv = temp_path("diverged.csv");
  const auto diverged = run_bounded("simulate --spin-torque 1e300 --csv " + csv);
  EXPECT_EQ(diverged.status, 3) << diverged.err;
  EXPECT_FALSE(has(slurp(csv), "nan")) << slurp(csv);
  std::remove(csv.c_str());
}

using testing::join_lines;
using testing::lines_of;

TEST(Resume, DamagedRowsAreReportedAndRecomputed) {
  const std::string study = temp_path("damaged.toml"), clean = temp_path("damaged_clean.csv"),
                    out = temp_path("damaged_out.csv");
  write(study, kStudy);
  ASSERT_EQ(run_bounded("sweep --no-plot --study " + study + " --out " + clean).status, 0);
  const std::string good = slurp(clean);
  const std::vector<std::string> rows = lines_of(good);  // header + 6 rows
  ASSERT_EQ(rows.size(), 7u);
  auto with_row = [&](std::size_t k, const std::string& row) {
    std::vector<std::string> l = rows;
    l[k] = row;
    return join_lines(l);
  };
  // Row 2 (case 1) damaged in several ways; the file's line 3.
  const std::vector<std::string> c = testing::split(rows[2]);
  std::string flipped = rows[2];
  const std::size_t digit = flipped.find_first_of("123456789", flipped.find(','));
  flipped[digit] = flipped[digit] == '9' ? '8' : flipped[digit] + 1;  // a parameter's digit
  std::string metric_nan = rows[2];
  const std::size_t metric = rows[2].find(',', rows[2].find(',', rows[2].find(',') + 1) + 1);  // after case,kaa,kar
  metric_nan = rows[2].substr(0, metric + 1) + "nan" + rows[2].substr(rows[2].find(',', metric + 1));
  std::string huge = rows[2].substr(0, metric + 1) + "1e999" + rows[2].substr(rows[2].find(',', metric + 1));
  const struct {
    std::string text, expect;
  } cases[] = {
      {with_row(2, flipped), ":3: kaa"},
      {with_row(2, metric_nan), ":3: gprms is 'nan'"},
      {with_row(2, huge), ":3: gprms is '1e999'"},
      {with_row(2, "2x" + rows[2].substr(1)), ":3: the case number '2x'"},
      {with_row(2, "abc"), ":3: has 1 cells"},
      {good + "99" + rows[2].substr(1) + "\n", ":8: case 99 is outside"},
      {good + rows[3] + "\n", ":8: case 2 appears again (first on line 4)"},
  };
  for (const auto& k : cases) {
    write(out, k.text);
    const auto r = run_bounded("sweep --no-plot --study " + study + " --out " + out + " --resume");
    EXPECT_EQ(r.status, 0) << k.expect << "\n" << r.err;
    EXPECT_TRUE(has(r.err, out + k.expect)) << k.expect << "\n" << r.err;
    EXPECT_EQ(slurp(out), good) << k.expect;
  }
  std::remove(study.c_str());
  std::remove(clean.c_str());
  std::remove(out.c_str());
  std::remove((clean + ".summary.json").c_str());
  std::remove((out + ".summary.json").c_str());
}

}  // namespace
}  // namespace amcd
