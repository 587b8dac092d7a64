#include "amcd/apps/output_files.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <vector>

#include "amcd/apps/case_options.hpp"
#include "amcd/model/columns.hpp"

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

namespace {

std::string csv_header(const std::vector<Column>& columns) {
  std::string header;
  for (const Column& c : columns) header += (header.empty() ? "" : ",") + std::string(c.name);
  return header;
}

const std::string& interval_header() {
  static const std::string header = csv_header(interval_columns());
  return header;
}

const std::string& history_header() {
  static const std::string header = csv_header(history_columns());
  return header;
}

/// One row of `values`, count columns as whole numbers, the rest as format_number.
template <std::size_t N>
void write_row(std::FILE* f, const std::vector<Column>& columns, const std::array<double, N>& values) {
  for (std::size_t i = 0; i < N; ++i) {
    const char separator = i + 1 < N ? ',' : '\n';
    if (columns[i].count)
      std::fprintf(f, "%ld%c", static_cast<long>(values[i]), separator);
    else
      std::fprintf(f, "%s%c", format_number(values[i]).c_str(), separator);
  }
}

}  // namespace

const char* const kIntervalCsvHeader = interval_header().c_str();

void write_interval_row(std::FILE* f, const IntervalRow& r) { write_row(f, interval_columns(), interval_values(r)); }

const char* const kHistoryCsvHeader = history_header().c_str();

void write_history_row(std::FILE* f, const SampleRecord& s) { write_row(f, history_columns(), history_values(s)); }

}  // namespace amcd::apps
