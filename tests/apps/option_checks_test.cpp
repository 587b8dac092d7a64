// The checks every option shares (apps/option_checks.hpp): numbers are finite, whole numbers
// are decimal and fit, text is not empty; and every message is one line with the input's
// control characters escaped.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "amcd/apps/option_checks.hpp"
#include "test_support.hpp"

namespace amcd {
namespace {

using testing::run_amcd;
using testing::temp_path;

using testing::lines_of;

struct Refused {
  std::string args, option;
};

std::ostream& operator<<(std::ostream& os, const Refused& r) { return os << r.args; }

class RefusedOption : public ::testing::TestWithParam<Refused> {};

// Each is exit 2 with a one-line message naming the option (and the --help hint line), and
// nothing else is done.
TEST_P(RefusedOption, ExitsTwoNamingTheOption) {
  const auto r = run_amcd(GetParam().args);
  EXPECT_EQ(r.status, 2) << GetParam().args << "\n" << r.err;
  EXPECT_NE(r.err.find(GetParam().option), std::string::npos) << r.err;
  EXPECT_LE(lines_of(r.err).size(), 2u) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Values, RefusedOption,
    ::testing::Values(
        Refused{"campbell --speed-range-min nan", "--speed-range-min"},
        Refused{"campbell --rpm-max inf --rpm-step 10", "--rpm-max"},
        Refused{"campbell --rpm-max 100 --rpm-step -inf", "--rpm-step"},
        Refused{"simulate --kaa 1e999", "--kaa"},
        Refused{"simulate --dt NaN", "--dt"},
        Refused{"linearize --rpm nan", "--rpm"},
        Refused{"linearize --rpm 300 --iso-ab inf", "--iso-ab"},
        Refused{"fit-warp --data x.csv --noise nan", "--noise"},
        Refused{"synth-data --out x.csv --noise inf", "--noise"},
        Refused{"synth-data --out x.csv --seed -1", "--seed"},
        Refused{"synth-data --out x.csv --seed 18446744073709551616", "--seed"},
        Refused{"synth-data --out x.csv --seed 12x", "--seed"},
        Refused{"synth-data --out x.csv --seed 0x10", "--seed"},
        Refused{"linearize --rpm 300 --points 99999999999999999999", "--points"},
        Refused{"linearize --rpm 300 --points 1.5", "--points"},
        Refused{"simulate --substeps 4294967297", "--substeps"},
        Refused{"simulate --csv ''", "--csv"},
        Refused{"simulate --history ''", "--history"},
        Refused{"linearize --rpm 300 --json ''", "--json"},
        Refused{"campbell --plot ''", "--plot"},
        Refused{"tune --tune ''", "--tune"},
        Refused{"sweep --study x.toml --out ''", "--out"},
        Refused{"sweep --study ''", "--study"},
        Refused{"simulate --config ''", "--config"}),
    [](const ::testing::TestParamInfo<Refused>& info) { return testing::test_name(info.param.args); });

// CLI11 alone reads integers with base detection: "010" would be 8. Leading zeros are decimal.
TEST(OptionChecks, LeadingZerosAreDecimal) {
  const std::string a = temp_path("seed_010.csv"), b = temp_path("seed_10.csv");
  const char* run = "synth-data --dt 0.001 --print-interval 2 --rpm-final 30 --noise 1e-4 ";
  ASSERT_EQ(run_amcd(std::string(run) + "--seed 010 --out " + a).status, 0);
  ASSERT_EQ(run_amcd(std::string(run) + "--seed 10 --out " + b).status, 0);
  EXPECT_EQ(testing::slurp(a), testing::slurp(b));
  const std::string c = temp_path("seed_8.csv");
  ASSERT_EQ(run_amcd(std::string(run) + "--seed 8 --out " + c).status, 0);
  EXPECT_NE(testing::slurp(a), testing::slurp(c));
}

TEST(OptionChecks, PrintableEscapesControlCharactersAndKeepsUtf8) {
  EXPECT_EQ(apps::printable("a\nb\tc\rd\x1b[31m\x7f"), "a\\nb\\tc\\rd\\x1b[31m\\x7f");
  EXPECT_EQ(apps::printable("phase (\xc2\xb0) \xe2\x86\x92"), "phase (\xc2\xb0) \xe2\x86\x92");  // degree sign, arrow
  EXPECT_EQ(apps::printable("bad \xff\xc2 end"), "bad \\xff\\xc2 end");
}

// A value with a newline or an escape sequence in it is quoted back escaped, on one line.
TEST(OptionChecks, MessagesQuotingTheInputStayOnOneLine) {
  const auto r = run_amcd("simulate --kaa \"$(printf '12\\n34\\033[2J')\"");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("12\\n34\\x1b[2J"), std::string::npos) << r.err;
  EXPECT_EQ(lines_of(r.err).size(), 2u) << r.err;  // the message and the --help hint
  const std::string study = temp_path("control.toml");
  { std::FILE* f = std::fopen(study.c_str(), "w"); std::fputs("[case]\n\"k\x1b[2Jaa\" = 1\n[grid]\nkaa = [1]\n", f); std::fclose(f); }
  const auto s = run_amcd("sweep --study " + study + " --out " + temp_path("control.csv"));
  EXPECT_EQ(s.status, 2) << s.err;
  EXPECT_EQ(s.err.find('\x1b'), std::string::npos) << s.err;
  EXPECT_EQ(lines_of(s.err).size(), 1u) << s.err;
}

}  // namespace
}  // namespace amcd
