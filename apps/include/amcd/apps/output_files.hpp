// Output files: opened before the run (an unwritable path is bad input), written
// and flushed as results are produced, so an interrupted run keeps its rows.
#pragma once

#include <cstdio>
#include <string>

#include "amcd/model/simulator.hpp"

namespace amcd::apps {

/// A file opened for writing; throws InputError naming the option if it cannot be.
class OutputFile {
 public:
  OutputFile() = default;
  OutputFile(const std::string& path, const std::string& option);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  bool is_open() const { return file_ != nullptr; }
  std::FILE* get() const { return file_; }
  void flush();
  const std::string& path() const { return path_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_, option_;
};

/// The interval CSV header (the first columns are the contract): the names of
/// amcd::interval_columns() (amcd/model/columns.hpp), joined by commas.
extern const char* const kIntervalCsvHeader;
void write_interval_row(std::FILE* f, const IntervalRow& row);

/// The history CSV header: the names of amcd::history_columns().
extern const char* const kHistoryCsvHeader;
void write_history_row(std::FILE* f, const SampleRecord& s);

/// "%.16E" with -0 printed as 0 and, defensively, non-finite values refused.
std::string format_number(double v);

}  // namespace amcd::apps
