#include "amcd/apps/output_files.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>

#include "amcd/apps/case_options.hpp"

namespace amcd::apps {

OutputFile::OutputFile(const std::string& path, const std::string& option) : path_(path), option_(option) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw InputError(option + " " + path + ": cannot write the file (" + std::strerror(errno) + ")");
}

OutputFile::~OutputFile() {
  if (file_) std::fclose(file_);
}

void OutputFile::flush() {
  if (file_) std::fflush(file_);
}

std::string format_number(double v) {
  if (!std::isfinite(v)) return "nan-refused";  // never reached: runs stop before a non-finite value
  if (v == 0.0) v = 0.0;  // no "-0"
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.16E", v);
  return buffer;
}

const char* const kIntervalCsvHeader = "TIME,RPM,GPBAR,GPRMS,GPL,GPU,GPPP,CRBAR,CRL,CRU,CNG,CPS,RBL,RBU,RBBAR,NP";

void write_interval_row(std::FILE* f, const IntervalRow& r) {
  const double v[] = {r.time, r.rpm, r.gpbar, r.gprms, r.gpl, r.gpu, r.gppp, r.crbar,
                      r.crl,  r.cru, r.cng,   r.cps,   r.rbl, r.rbu, r.rbbar};
  for (double x : v) std::fprintf(f, "%s,", format_number(x).c_str());
  std::fprintf(f, "%ld\n", r.samples);
}

const char* const kHistoryCsvHeader = "TIME,RPM,GAA,GAB,GAC,GRA,GRB,GRC,IAA,IAB,IAC,IRA,IRB,IRC,CR,X3,TH1,TH2";

void write_history_row(std::FILE* f, const SampleRecord& s) {
  const double v[] = {s.time,          s.rpm,           s.axial_gap[0],  s.axial_gap[1],  s.axial_gap[2],
                      s.radial_gap[0], s.radial_gap[1], s.radial_gap[2], s.current[0],    s.current[1],
                      s.current[2],    s.current[3],    s.current[4],    s.current[5],    s.supply_current,
                      s.axial_position, s.tilt_x,       s.tilt_y};
  const int n = sizeof v / sizeof v[0];
  for (int i = 0; i < n; ++i) std::fprintf(f, "%s%c", format_number(v[i]).c_str(), i + 1 < n ? ',' : '\n');
}

}  // namespace amcd::apps
