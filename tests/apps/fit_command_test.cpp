// `amcd fit-warp` and `amcd synth-data` end to end: the JSON contract and bad data.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace amcd {
namespace {

using nlohmann::json;
using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

TEST(FitWarpCommand, RecoversTheAxialWarpOfSyntheticDataWithTheJsonContract) {
  const std::string data = temp_path("synth.csv"), js = temp_path("fit.json"), csv = temp_path("fit.csv");
  const auto s = run_amcd("synth-data --dt 0.001 --print-interval 2 --rpm-initial 250 --rpm-final 600 --axial-warp 0.0045 "
                          "--noise-relative 0.02 --seed 21 --out " + data);
  ASSERT_EQ(s.status, 0) << s.err;
  const auto r = run_amcd("fit-warp --data " + data + " --dt 0.001 --columns GPPP,GPRMS --noise-relative 0.02 --json " + js +
                          " --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  ASSERT_TRUE(j["axial_warp"].is_number());
  ASSERT_TRUE(j["axial_warp_stddev"].is_number());
  EXPECT_NEAR(j["axial_warp"].get<double>(), 0.0045, 0.03 * 0.0045);
  EXPECT_LE(std::abs(j["axial_warp"].get<double>() - 0.0045), 5 * j["axial_warp_stddev"].get<double>());
  EXPECT_TRUE(j["residual_rms"].is_number());
  EXPECT_GT(j["evaluations"].get<int>(), 2);
  const std::string table = slurp(csv);
  EXPECT_NE(table.find("file,kind,line,TIME,RPM,column,measured,fitted,residual\n"), std::string::npos);
  EXPECT_NE(table.find(",GPRMS,"), std::string::npos);
  for (const auto& p : {data, js, csv}) std::remove(p.c_str());
}

TEST(FitWarpCommand, FitPhaseFlagFreesThePhases) {
  const std::string data = temp_path("synth_h.csv"), js = temp_path("fit_h.json");
  ASSERT_EQ(run_amcd("synth-data --kind history --dt 0.0005 --spin-torque 0 --rpm-initial 700 --duration 1 "
                     "--print-interval 0.5 --axial-warp 0.004 --axial-warp-phase 25 --noise 0.0001 --seed 3 "
                     "--history-every 4 --out " + data).status, 0);
  const auto r = run_amcd("fit-warp --data " + data + " --dt 0.0005 --spin-torque 0 --fit-phase --noise 0.0001 --json " + js);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  EXPECT_NEAR(j["axial_warp"].get<double>(), 0.004, 0.02 * 0.004);
  EXPECT_NEAR(j["axial_warp_phase"].get<double>(), 25.0, 0.5);
  EXPECT_TRUE(j["axial_warp_phase_stddev"].is_number());
  for (const auto& p : {data, js}) std::remove(p.c_str());
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(FitWarpCommand, BadDataNamesTheFileAndLineAndExitsTwo) {
  const std::string f = temp_path("bad.csv");
  struct Case {
    const char* text;
    const char* expect;  // in the message
  };
  const Case cases[] = {
      {"TIME,RPM,GPPP\n0,300,0\n10,310,0.001\n20,320,abc\n", ":4:"},                       // non-numeric cell
      {"TIME,RPM,GPPP\n0,300,0\n10,310,nan\n20,320,0.001\n", ":3:"},                       // NaN
      {"TIME,RPM,GPPP\n0,300,0\n10,310,0.001\n5,320,0.001\n", ":4:"},                      // time not increasing
      {"TIME,RPM,GPPP\n0,300,0\n10,310,0.001\n", "at least 3"},                            // too few rows
      {"RPM,GPPP\n300,0\n310,0.001\n320,0.001\n", "TIME"},                                 // missing TIME
      {"TIME,GPPP\n0,0\n10,0.001\n20,0.001\n", "RPM"},                                      // interval table without RPM
      {"TIME,RPM,IAA\n0,300,1\n10,310,1\n20,320,1\n", "no column to fit"},                 // nothing to fit
      {"TIME,RPM,GPPP\n0,300,0\n10,800,0.001\n20,1300,0.001\n", "spin"},                   // schedule the fit cannot simulate
      {"TIME,RPM,GPPP\n0,300,0\n10,310,0.001\n25,320,0.001\n", ":4:"},                     // uneven print interval
      {"TIME,GAA\n0,0.01\n0.0013,0.01\n0.0026,0.01\n", "whole number of --dt"},            // history off the sample grid
  };
  for (const Case& c : cases) {
    write(f, c.text);
    const auto r = run_amcd("fit-warp --data " + f + " --dt 0.001");
    EXPECT_EQ(r.status, 2) << c.text << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.text << "\n" << r.err;
    EXPECT_NE(r.err.find("bad.csv"), std::string::npos) << r.err;
  }
  const auto missing = run_amcd("fit-warp --data /nonexistent/data.csv --dt 0.001");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("/nonexistent/data.csv"), std::string::npos);
  for (const char* args : {"fit-warp --dt 0.001", "fit-warp --data x.csv --fit wobble", "fit-warp --data x.csv --harmonics 2",
                           "fit-warp --data x.csv --noise -1", "synth-data --out x.csv --kind table",
                           "synth-data --out x.csv --noise -0.1", "synth-data"}) {
    const auto r = run_amcd(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  }
  std::remove(f.c_str());
}

}  // namespace
}  // namespace amcd
