// `amcd linearize` and `amcd campbell` end to end: the contract's options, files, exit statuses.
#include <gtest/gtest.h>

#include <utility>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace amcd {
namespace {

using nlohmann::json;
using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

TEST(CampbellCommand, JsonHasTheFirstUnstableRpmOfEachModel) {
  const std::string js = temp_path("campbell.json"), csv = temp_path("campbell.csv"), tr = temp_path("tr.csv");
  const auto r = run_amcd("campbell --dt 0.002 --rpm-min 900 --rpm-max 1100 --rpm-step 10 --json " + js + " --csv " + csv +
                          " --transmissibility " + tr);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  ASSERT_TRUE(j.contains("first_unstable_rpm"));
  const json& f = j["first_unstable_rpm"];
  EXPECT_TRUE(f["continuous"].is_null());
  EXPECT_TRUE(f["sampled"].is_null());
  ASSERT_TRUE(f["simulation"].is_number());
  EXPECT_EQ(f["simulation"].get<double>(), 1020.0);  // the first sweep point past the boundary
  EXPECT_NEAR(j["stability_boundary_rpm"]["simulation"].get<double>(), 1015.0, 10.15);
  EXPECT_TRUE(j["integration_artifact"].get<bool>());
  EXPECT_NE(r.out.find("artifact of the integration"), std::string::npos) << r.out;
  // CSV: header, one row per eigenvalue, model names, no NaN anywhere.
  const std::string text = slurp(csv);
  EXPECT_NE(text.find("model,rpm,mode,label,s_real,s_imag,z_real,z_imag,z_abs,frequency_hz,natural_frequency_hz,"
                      "damping_ratio,unstable\n"),
            std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  for (const char* model : {"\ncontinuous,", "\nsampled,", "\nsimulation,"}) EXPECT_NE(text.find(model), std::string::npos);
  EXPECT_NE(text.find("simulation,1100,"), std::string::npos);
  const auto t = testing::read_csv(tr);
  EXPECT_EQ(t.rows.size(), 21u);
  EXPECT_GT(t.rows[0][t.column("gppp_predicted_in")], 0.0);
  for (const auto& p : {js, csv, tr}) std::remove(p.c_str());
}

TEST(CampbellCommand, BadSweepsAreRefusedWithExitTwo) {
  for (const char* args : {"campbell --rpm-min 0 --rpm-max 100 --rpm-step 0",
                           "campbell --rpm-min 100 --rpm-max 0 --rpm-step 5",
                           "campbell --rpm-min 0 --rpm-max 100 --rpm-step -1",
                           "campbell --rpm-min 0 --rpm-max 100",
                           "campbell --rpm-min 0 --rpm-max 100 --rpm-step 5 --dt 0",
                           "campbell --rpm-min 0 --rpm-max 100 --rpm-step 5 --threads -1",
                           "campbell --rpm-min 0 --rpm-max 1e12 --rpm-step 1e-3",
                           "campbell --rpm-min 0 --rpm-max 100 --rpm-step 5 --json /nonexistent/dir/x.json",
                           "campbell --rpm-min 0 --rpm-max 100 --rpm-step 5 --plot x.png",
                           "campbell --rpm-min nan --rpm-max 100 --rpm-step 5",
                           "campbell --rpm-min 0 --rpm-max 100 --rpm-step 5 --mass 500"}) {
    const auto r = run_amcd(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
    // No computed NaN in the message; the refused input may be quoted back ('nan').
    std::string err = r.err;
    for (std::size_t at = err.find("'nan'"); at != std::string::npos; at = err.find("'nan'")) err.erase(at, 5);
    EXPECT_EQ(err.find("nan"), std::string::npos) << args << r.err;
  }
  const auto r = run_amcd("campbell --rpm-min 0 --rpm-max 100 --rpm-step 0");
  EXPECT_NE(r.err.find("--rpm-step"), std::string::npos) << r.err;
  const auto m = run_amcd("campbell --rpm-min 0 --rpm-max 100 --rpm-step 5 --mass 500");
  EXPECT_NE(m.err.find("equilibrium"), std::string::npos) << m.err;
}

TEST(LinearizeCommand, JsonHasTheOperatingPointStiffnessesMatricesAndEigenvalues) {
  const std::string js = temp_path("lin.json"), sens = temp_path("sens.csv");
  const auto r = run_amcd("linearize --rpm 800 --dt 0.001 --json " + js + " --sensitivity " + sens);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(slurp(js));
  EXPECT_EQ(j["rpm"].get<double>(), 800.0);
  EXPECT_NEAR(j["operating_point"]["equilibrium_gap_in"][0].get<double>(), 1.671501e-2, 1e-8);
  EXPECT_EQ(j["continuous"]["A"].size(), 12u);
  EXPECT_EQ(j["continuous"]["A"][0].size(), 12u);
  EXPECT_EQ(j["continuous"]["B"][0].size(), 6u);
  EXPECT_EQ(j["continuous"]["C"].size(), 6u);
  EXPECT_EQ(j["continuous"]["D"].size(), 6u);
  EXPECT_EQ(j["sampled"]["Phi"].size(), 18u);
  EXPECT_EQ(j["simulation"]["Phi"].size(), 30u);
  EXPECT_EQ(j["eigenvalues"]["continuous"].size(), 10u);
  EXPECT_EQ(j["eigenvalues"]["sampled"].size(), 16u);
  EXPECT_EQ(j["eigenvalues"]["simulation"].size(), 26u);  // 30 states less H3, TH3 and their AB2 memory
  EXPECT_TRUE(j["stable"]["sampled"].get<bool>());
  EXPECT_GT(j["stiffness"]["axial_stations"][0]["position_stiffness_lb_per_in"].get<double>(), 0.0);
  EXPECT_EQ(j["sensitivity"]["sampled"].size(), 6u);
  const std::string zone = j["sensitivity"]["sampled"][0]["iso_zone"];
  EXPECT_TRUE(zone == "A" || zone == "B" || zone == "C" || zone == "D");
  EXPECT_GT(j["transmissibility"]["gppp_predicted_in"].get<double>(), 0.0);
  const auto s = testing::read_csv(sens);
  EXPECT_EQ(s.header[0], "frequency_hz");
  EXPECT_EQ(s.header.size(), 1u + 2 * 6 * 2 + 2 * 6 * 8);  // |S|, |L|; then dB, phase, re, im of L and S
  EXPECT_EQ(s.header[1], "S_sampled_axial_A");
  EXPECT_EQ(s.header[25], "L_db_sampled_axial_A");
  EXPECT_EQ(s.header.back(), "S_im_continuous_radial_C");
  ASSERT_EQ(s.rows.size(), 1200u);              // --points, as the help says
  EXPECT_NEAR(s.rows.front()[0], 0.01, 1e-15);  // from 0.01 Hz
  EXPECT_NEAR(s.rows.back()[0], 500.0, 1e-9);   // up to the Nyquist frequency 1/(2 dt)
  // Each row's complex L agrees with its magnitude and phase columns, and S = 1/(1 + L).
  for (std::size_t i = 0; i < s.rows.size(); i += 97) {
    const auto& row = s.rows[i];
    const double re = row[s.column("L_re_sampled_radial_B")], im = row[s.column("L_im_sampled_radial_B")];
    EXPECT_NEAR(std::hypot(re, im), row[s.column("L_sampled_radial_B")], 1e-12 * std::hypot(re, im));
    EXPECT_NEAR(20 * std::log10(std::hypot(re, im)), row[s.column("L_db_sampled_radial_B")], 1e-9);
    EXPECT_NEAR(std::atan2(im, re) * 180 / M_PI, row[s.column("L_phase_deg_sampled_radial_B")], 1e-9);
    const double sre = row[s.column("S_re_sampled_radial_B")], sim = row[s.column("S_im_sampled_radial_B")];
    EXPECT_NEAR(sre, (1 + re) / ((1 + re) * (1 + re) + im * im), 1e-12);
    EXPECT_NEAR(sim, -im / ((1 + re) * (1 + re) + im * im), 1e-12);
    EXPECT_NEAR(std::hypot(sre, sim), row[s.column("S_sampled_radial_B")], 1e-12);
  }
  for (const auto& p : {js, sens}) std::remove(p.c_str());
}

TEST(LinearizeCommand, OffersOnlyTheCaseOptionsItUses) {
  const auto help = run_amcd("linearize --help");
  ASSERT_EQ(help.status, 0) << help.err;
  // An offered option is listed at the start of a help line ("  --dt FLOAT ..."), not only named in a description.
  auto listed = [&](const std::string& option) { return help.out.find("\n  " + option + " ") != std::string::npos; };
  for (const char* used : {"--dt", "--kaa", "--integrator", "--substeps", "--axial-warp", "--config", "--iso-ab"})
    EXPECT_TRUE(listed(used)) << used << "\n" << help.out;
  for (const char* run_only : {"--duration", "--rpm-final", "--rpm-initial", "--print-interval", "--touchdown-gap",
                               "--max-samples", "--set-point-step-a", "--warp-harmonic"}) {
    EXPECT_FALSE(listed(run_only)) << run_only;
    const auto r = run_amcd(std::string("linearize --rpm 500 ") + run_only + " 1");
    EXPECT_EQ(r.status, 2) << run_only << "\n" << r.err;
    EXPECT_NE(r.err.find(run_only), std::string::npos) << r.err;
  }
  // The other commands keep them.
  const auto simulate = run_amcd("simulate --help");
  EXPECT_NE(simulate.out.find("\n  --duration "), std::string::npos);
  EXPECT_NE(simulate.out.find("\n  --warp-harmonic "), std::string::npos);
}

TEST(LinearizeCommand, PrintsBothModelsMarginsWithTheirCrossoversAndDrawsThePictures) {
  const std::string sens = temp_path("fr.png"), bode = temp_path("bode.png"), nyq = temp_path("nyq.png");
  const auto r = run_amcd("linearize --rpm 500 --points 300 --plot " + sens + " --bode " + bode + " --nyquist " + nyq);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no gnuplot warnings
  EXPECT_NE(r.out.find("station loops, sampled"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("station loops, continuous"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'-': no such crossing"), std::string::npos) << r.out;
  // The three gnuplots run side by side: each picture is the one a command drawing it alone makes.
  const std::string alone = temp_path("alone.png");
  for (const auto& [png, option] : {std::pair{sens, "--plot"}, std::pair{bode, "--bode"}, std::pair{nyq, "--nyquist"}}) {
    const std::string bytes = slurp(png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
    ASSERT_EQ(run_amcd(std::string("linearize --rpm 500 --points 300 ") + option + " " + alone).status, 0) << option;
    EXPECT_TRUE(slurp(alone) == bytes) << option << " drawn alone differs from the one drawn beside the others";
    std::remove(png.c_str());
  }
  std::remove(alone.c_str());
  // One destination that cannot be written: exit 2 naming its option, before any gnuplot runs.
  const auto bad = run_amcd("linearize --rpm 500 --points 300 --plot " + sens + " --bode /nonexistent-folder/b.png");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--bode"), std::string::npos) << bad.err;
  std::remove(sens.c_str());
}

TEST(LinearizeCommand, BadInputIsRefusedWithExitTwo) {
  for (const char* args : {"linearize", "linearize --rpm abc", "linearize --rpm nan", "linearize --rpm 100 --kaa -1",
                           "linearize --rpm 100 --iso-ab 5 --iso-bc 4", "linearize --rpm 100 --points 3",
                           "linearize --rpm 100 --set-point 0.2", "linearize --rpm 100 --json - --matlab -",
                           "linearize --rpm 100 --bode - --json -"}) {
    const auto r = run_amcd(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
}

}  // namespace
}  // namespace amcd
