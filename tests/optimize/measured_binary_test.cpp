// fit-warp's measured data from MAT-files (v5, v7, v7.3) and HDF5 files: written here with
// matio and the HDF5 C API (and by GNU Octave where installed), read as the same MeasuredRun
// as the CSV of the same numbers, the fit bit for bit the CSV's; hostile files refused with
// one line naming the file and the variable, exit status 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <hdf5.h>
#include <matio.h>
#include <nlohmann/json.hpp>

#include "amcd/optimize/measured_data.hpp"
#include "test_support.hpp"

namespace amcd {
namespace {

using nlohmann::json;
using optimize::MeasuredRun;
using optimize::read_measured;
using testing::run_amcd;
using testing::slurp;
using testing::temp_path;

struct Var {
  std::string name;
  std::vector<double> values;
  std::size_t rows = 0, cols = 1;  // rows 0: a column of values.size()
};

// TIME, RPM and the fitted columns of a run read from CSV.
std::vector<Var> vars_of(const MeasuredRun& r) {
  std::vector<Var> v{{"TIME", r.time}, {"RPM", r.rpm}};
  for (std::size_t k = 0; k < r.columns.size(); ++k) v.push_back({r.columns[k], r.values[k]});
  return v;
}

matvar_t* mat_var(Var& v) {
  std::size_t dims[2] = {v.rows ? v.rows : v.values.size(), v.rows ? v.cols : 1};
  return Mat_VarCreate(v.name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, v.values.data(), MAT_F_DONT_COPY_DATA);
}

// A MAT-file of `vars` (version MAT_FT_MAT5 or MAT_FT_MAT73), at the top level or as the fields
// of the struct `in_struct`.
void write_mat(const std::string& path, mat_ft version, std::vector<Var> vars, const std::string& in_struct = "",
               matio_compression compress = MAT_COMPRESSION_ZLIB) {
  std::remove(path.c_str());
  mat_t* m = Mat_CreateVer(path.c_str(), nullptr, version);
  ASSERT_NE(m, nullptr);
  if (in_struct.empty()) {
    for (Var& v : vars) {
      matvar_t* mv = mat_var(v);
      ASSERT_EQ(Mat_VarWrite(m, mv, compress), 0) << v.name;
      Mat_VarFree(mv);
    }
  } else {
    std::vector<matvar_t*> fields;
    for (Var& v : vars) fields.push_back(mat_var(v));
    fields.push_back(nullptr);
    std::size_t one[2] = {1, 1};
    matvar_t* s = Mat_VarCreate(in_struct.c_str(), MAT_C_STRUCT, MAT_T_STRUCT, 2, one, fields.data(), 0);
    ASSERT_EQ(Mat_VarWrite(m, s, compress), 0);
    Mat_VarFree(s);
  }
  Mat_Close(m);
}

// A plain HDF5 file of `vars`: datasets at the root or in the group `group`.
void write_h5(const std::string& path, const std::vector<Var>& vars, const std::string& group = "") {
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t g = group.empty() ? f : H5Gcreate2(f, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const Var& v : vars) {
    const hsize_t dims[2] = {v.rows ? v.rows : v.values.size(), v.rows ? v.cols : 1};
    const hid_t space = H5Screate_simple(v.rows ? 2 : 1, dims, nullptr);
    const hid_t d = H5Dcreate2(g, v.name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.values.data()), 0);
    H5Dclose(d);
    H5Sclose(space);
  }
  if (g != f) H5Gclose(g);
  H5Fclose(f);
}

// A short per-interval table from synth-data, read back from its CSV.
MeasuredRun synth_csv(const std::string& csv) {
  const auto s = run_amcd("synth-data --dt 0.002 --print-interval 2 --rpm-initial 300 --rpm-final 400 --axial-warp 0.004 "
                          "--noise-relative 0.01 --seed 4 --out " + csv);
  EXPECT_EQ(s.status, 0) << s.err;
  return read_measured(csv);
}

void expect_same_run(const MeasuredRun& a, const MeasuredRun& b, const std::string& what) {
  EXPECT_EQ(a.kind, b.kind) << what;
  EXPECT_EQ(a.columns, b.columns) << what;
  EXPECT_EQ(a.time, b.time) << what;  // exact: the same doubles
  EXPECT_EQ(a.rpm, b.rpm) << what;
  EXPECT_EQ(a.values, b.values) << what;
  ASSERT_EQ(a.line.size(), a.time.size()) << what;
}

TEST(MeasuredBinary, MatAndHdf5FilesReadAsTheCsvOfTheSameNumbers) {
  const std::string csv = temp_path("bin_src.csv");
  const MeasuredRun ref = synth_csv(csv);
  ASSERT_GE(ref.time.size(), 3u);
  ASSERT_GE(ref.columns.size(), 2u);
  struct File {
    std::string name;
    std::function<void(const std::string&)> write;
  };
  const std::vector<Var> v = vars_of(ref);
  const std::vector<File> files{
      {"v5.mat", [&](const std::string& p) { write_mat(p, MAT_FT_MAT5, v, "", MAT_COMPRESSION_NONE); }},
      {"v7.mat", [&](const std::string& p) { write_mat(p, MAT_FT_MAT5, v); }},
      {"v73.mat", [&](const std::string& p) { write_mat(p, MAT_FT_MAT73, v); }},
      {"struct_v7.mat", [&](const std::string& p) { write_mat(p, MAT_FT_MAT5, v, "run"); }},
      {"struct_v73.mat", [&](const std::string& p) { write_mat(p, MAT_FT_MAT73, v, "run"); }},
      {"plain.h5", [&](const std::string& p) { write_h5(p, v); }},
      {"reversed.mat", [&](const std::string& p) { write_mat(p, MAT_FT_MAT5, {v.rbegin(), v.rend()}); }},  // any order
      {"group.hdf5", [&](const std::string& p) { write_h5(p, v, "run"); }},
      {"no_extension", [&](const std::string& p) { write_mat(p, MAT_FT_MAT5, v); }},  // chosen by magic bytes
  };
  for (const File& f : files) {
    const std::string p = temp_path("bin_" + f.name);
    f.write(p);
    const MeasuredRun r = read_measured(p);
    expect_same_run(r, ref, f.name);
    EXPECT_EQ(r.path, p);
    EXPECT_EQ(r.line.back(), static_cast<int>(r.time.size()));  // element numbers
    const MeasuredRun only = read_measured(p, {"GPRMS"});
    EXPECT_EQ(only.columns, std::vector<std::string>{"GPRMS"}) << f.name;
    std::remove(p.c_str());
  }
  std::remove(csv.c_str());
}

// `fit-warp --json` of a run, its file names left out.
json fit_json(const std::string& data) {
  const std::string js = temp_path("bin_fit.json");
  const auto r = run_amcd("fit-warp --data " + data + " --dt 0.002 --threads 1 --json " + js);
  EXPECT_EQ(r.status, 0) << r.err;
  json j = json::parse(slurp(js));
  for (auto& run : j["runs"]) run.erase("file");
  j["request"].erase("data");
  json noise;  // keyed FILE:COLUMN
  for (const auto& [key, value] : j["noise"].items()) noise[key.substr(key.rfind(':') + 1)] = value;
  j["noise"] = noise;
  std::remove(js.c_str());
  return j;
}

TEST(MeasuredBinary, TheFitFromAMatOrHdf5FileIsTheCsvsBitForBit) {
  const std::string csv = temp_path("fit_src.csv"), mat = temp_path("fit_src.mat"), h5 = temp_path("fit_src.h5");
  const MeasuredRun ref = synth_csv(csv);
  write_mat(mat, MAT_FT_MAT73, vars_of(ref));
  write_h5(h5, vars_of(ref), "lab");
  const json want = fit_json(csv);
  ASSERT_TRUE(want["axial_warp"].is_number());
  EXPECT_EQ(fit_json(mat).dump(), want.dump());
  EXPECT_EQ(fit_json(h5).dump(), want.dump());
  for (const auto& p : {csv, mat, h5}) std::remove(p.c_str());
}

// `fit-warp --data FILE` refuses: status 2, one line naming the file and `part`, no NaN.
void expect_refused(const std::string& file, const std::string& part) {
  const auto r = run_amcd("fit-warp --data " + file + " --dt 0.002");
  EXPECT_EQ(r.status, 2) << file << ": " << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << part << " | " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.find("nan"), std::string::npos) << r.err;
}

std::vector<Var> three_rows() {
  return {{"TIME", {0, 2, 4}}, {"RPM", {300, 320, 340}}, {"GPPP", {0.001, 0.002, 0.003}}};
}

TEST(MeasuredBinary, HostileMatFilesAreRefusedNamingTheVariable) {
  const std::string p = temp_path("hostile.mat");
  // A string, a complex vector, a cell, a 2-D matrix, mismatched lengths, a NaN.
  write_mat(p, MAT_FT_MAT5, {{"TIME", {0, 2, 4}}, {"RPM", {300, 320, 340}}});
  {
    mat_t* m = Mat_Open(p.c_str(), MAT_ACC_RDWR);
    char text[] = "abc";
    std::size_t dims[2] = {1, 3};
    matvar_t* s = Mat_VarCreate("GPPP", MAT_C_CHAR, MAT_T_UINT8, 2, dims, text, 0);
    Mat_VarWrite(m, s, MAT_COMPRESSION_NONE);
    Mat_VarFree(s);
    Mat_Close(m);
  }
  expect_refused(p, "variable GPPP is text");
  {
    write_mat(p, MAT_FT_MAT5, {{"TIME", {0, 2, 4}}, {"RPM", {300, 320, 340}}});
    mat_t* m = Mat_Open(p.c_str(), MAT_ACC_RDWR);
    double re[3] = {1e-3, 2e-3, 3e-3}, im[3] = {0, 1, 0};
    mat_complex_split_t z{re, im};
    std::size_t dims[2] = {3, 1};
    matvar_t* c = Mat_VarCreate("GPPP", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &z, MAT_F_COMPLEX);
    Mat_VarWrite(m, c, MAT_COMPRESSION_ZLIB);
    Mat_VarFree(c);
    std::size_t one[2] = {1, 1};
    matvar_t* cells[2] = {Mat_VarCreate("", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, re, 0), nullptr};
    matvar_t* cell = Mat_VarCreate("GPRMS", MAT_C_CELL, MAT_T_CELL, 2, one, cells, 0);
    Mat_VarWrite(m, cell, MAT_COMPRESSION_NONE);
    Mat_VarFree(cell);
    Mat_Close(m);
  }
  expect_refused(p, "variable GPPP is complex");
  auto v = three_rows();
  v.push_back({"GPRMS", {1, 2, 3, 4, 5, 6}, 2, 3});
  write_mat(p, MAT_FT_MAT73, v);
  expect_refused(p, "variable GPRMS is a 2x3 matrix");
  v = three_rows();
  v[2].values.pop_back();
  write_mat(p, MAT_FT_MAT5, v, "lab");
  expect_refused(p, "variable lab.GPPP has 2 elements, TIME 3");
  v = three_rows();
  v[1].values[1] = std::nan("");
  write_mat(p, MAT_FT_MAT5, v);
  expect_refused(p, "variable RPM element 2: value is not finite");
  v = three_rows();
  v[0].values[2] = 1;
  write_mat(p, MAT_FT_MAT73, v);
  expect_refused(p, "TIME 1 does not increase");
  testing::write_file(p, "TIME,RPM,GPPP\n0,1,2\n");  // a .mat name without a MAT-file header
  expect_refused(p, "neither a MAT-file header");
  std::remove(p.c_str());
}

TEST(MeasuredBinary, TruncatedAndOversizedFilesAreRefusedBeforeReading) {
  std::vector<Var> v = three_rows();
  for (double& x : v[2].values) x += 1e-3;
  v[2].values.resize(400, 0.001);  // long enough to cut inside its data
  v[0].values.resize(400);
  v[1].values.resize(400, 300);
  for (std::size_t i = 0; i < 400; ++i) v[0].values[i] = 2.0 * static_cast<double>(i);
  const std::string good = temp_path("good.mat"), cut = temp_path("cut.mat");
  for (const bool compressed : {false, true}) {
    write_mat(good, MAT_FT_MAT5, v, "", compressed ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE);
    const std::string bytes = slurp(good);
    ASSERT_NO_THROW(read_measured(good));
    for (const std::size_t keep : {bytes.size() - 9, bytes.size() / 2, std::size_t{130}, std::size_t{60}}) {
      testing::write_file(cut, bytes.substr(0, keep));
      expect_refused(cut, "truncated");
    }
    if (!compressed) {  // GPPP's dims patched to 10^8 x 1: refused from its header
      std::string big = bytes;
      const std::size_t at = big.rfind(std::string("GPPP"));
      ASSERT_NE(at, std::string::npos);
      const std::uint32_t rows = 100000000;
      const std::size_t dims = at - 4 - 8;  // the rows: 8 bytes before the name's 4-byte small tag
      std::memcpy(big.data() + dims, &rows, 4);
      testing::write_file(cut, big);
      expect_refused(cut, "variable GPPP declares 100000000 values");
    }
  }
  const std::string h5 = temp_path("good.h5"), h5cut = temp_path("cut.h5");
  write_h5(h5, v);
  const std::string bytes = slurp(h5);
  for (const std::size_t keep : {bytes.size() - 100, bytes.size() / 2, std::size_t{600}}) {
    testing::write_file(h5cut, bytes.substr(0, keep));
    expect_refused(h5cut, "truncated");
  }
  for (const auto& p : {good, cut, h5, h5cut}) std::remove(p.c_str());
}

TEST(MeasuredBinary, HostileHdf5FilesAreRefusedNamingTheVariable) {
  const std::string p = temp_path("hostile.h5");
  auto v = three_rows();
  v.push_back({"GPRMS", {1, 2, 3, 4, 5, 6}, 3, 2});
  write_h5(p, v);
  expect_refused(p, "variable GPRMS is a 2x3 matrix");
  v = three_rows();
  v[1].values.push_back(360);
  write_h5(p, v, "lab");
  expect_refused(p, "variable lab.RPM has 4 elements, TIME 3");
  write_h5(p, three_rows());
  {
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 3);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t d = H5Dcreate2(f, "GPRMS", t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, "abc");
    H5Dclose(d);
    H5Sclose(space);
    H5Tclose(t);
    H5Fclose(f);
  }
  expect_refused(p, "variable GPRMS is text");
  write_h5(p, {{"RPM", {1, 2, 3}}, {"GPPP", {1, 2, 3}}});
  expect_refused(p, "no variable TIME");
  std::remove(p.c_str());
}

// A file on which the library itself faults (libhdf5 1.10.8: a damaged global heap) is a
// refusal, not a crash: the readers run in a child process.
TEST(MeasuredBinary, AFileThatCrashesTheLibraryIsRefused) {
  const std::string damaged = testing::data_path("measured/damaged_heap_v73.mat");
  ASSERT_EQ(slurp(damaged).substr(0, 19), "MATLAB 7.3 MAT-file");
  const auto r = run_amcd("fit-warp --data " + damaged + " --dt 0.002");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(damaged), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THROW(read_measured(damaged), optimize::DataError);
}

// GNU Octave is a test-only dependency (Debian: octave); without it this test is skipped.
bool have_octave() {
  return std::system("command -v octave >/dev/null 2>&1 && octave --no-gui --quiet --eval 'disp(42)' 2>/dev/null | grep -q 42") == 0;
}

TEST(MeasuredBinary, FilesSavedByOctaveFitAsTheCsv) {
  if (!have_octave()) GTEST_SKIP() << "GNU Octave is not installed (Debian: apt-get install octave); its files are not checked";
  const std::string csv = temp_path("oct_src.csv"), txt = temp_path("oct_src.txt"), dir = temp_path("oct");
  const MeasuredRun ref = synth_csv(csv);
  std::filesystem::create_directories(dir);
  {
    std::ofstream o(txt);  // the same doubles, one row per line, for Octave's load -ascii
    char b[64];
    for (std::size_t i = 0; i < ref.time.size(); ++i) {
      std::snprintf(b, sizeof b, "%.17g %.17g", ref.time[i], ref.rpm[i]);
      o << b;
      for (const auto& c : ref.values) std::snprintf(b, sizeof b, " %.17g", c[i]), o << b;
      o << "\n";
    }
  }
  std::string assign = "x = load('-ascii', '" + txt + "'); TIME = x(:,1); RPM = x(:,2);";
  std::string names = "'TIME', 'RPM'";
  for (std::size_t k = 0; k < ref.columns.size(); ++k) {
    assign += " " + ref.columns[k] + " = x(:," + std::to_string(k + 3) + "); s." + ref.columns[k] + " = " + ref.columns[k] + ";";
    names += ", '" + ref.columns[k] + "'";
  }
  assign += " s.TIME = TIME; s.RPM = RPM; bad = TIME; GPPP = 'text';";
  const std::string code = "cd('" + dir + "'); " + assign.substr(0, assign.find(" bad =")) +
                           " save('-v7', 'v7.mat', " + names + "); save('-v6', 'v6.mat', " + names + "); save('-hdf5', 'o.h5', " +
                           names + "); save('-v7', 'struct.mat', 's'); save('-hdf5', 'struct.h5', 's'); GPPP = 'text';" +
                           " save('-v7', 'text.mat', 'TIME', 'RPM', 'GPPP'); save('-hdf5', 'text.h5', 'TIME', 'RPM', 'GPPP');";
  const std::string script = temp_path("oct_write.m");  // not save.m: that would shadow save
  testing::write_file(script, code + "\n");
  ASSERT_EQ(std::system(("octave --no-gui --quiet " + script + " >/dev/null 2>&1 </dev/null").c_str()), 0) << code;
  for (const char* f : {"v7.mat", "v6.mat", "o.h5", "struct.mat", "struct.h5"}) expect_same_run(read_measured(dir + "/" + f), ref, f);
  const json want = fit_json(csv);
  EXPECT_EQ(fit_json(dir + "/v7.mat").dump(), want.dump());
  EXPECT_EQ(fit_json(dir + "/struct.h5").dump(), want.dump());
  expect_refused(dir + "/text.mat", "variable GPPP is text");
  expect_refused(dir + "/text.h5", "variable GPPP is an Octave 'sq_string'");
  std::filesystem::remove_all(dir);
  for (const auto& p : {csv, txt, script}) std::remove(p.c_str());
}

}  // namespace
}  // namespace amcd
