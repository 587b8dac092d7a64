#include "amcd/optimize/measured_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "amcd/model/input_file.hpp"

namespace amcd::optimize {

const std::vector<std::string>& interval_columns() {
  static const std::vector<std::string> c{"GPPP", "GPRMS", "GPBAR", "GPL", "GPU", "CRBAR"};
  return c;
}
const std::vector<std::string>& history_columns() {
  static const std::vector<std::string> c{"GAA", "GAB", "GAC", "GRA", "GRB", "GRC"};
  return c;
}

namespace {

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream s(line);
  while (std::getline(s, cell, ',')) {
    cell.erase(0, cell.find_first_not_of(" \t\r"));
    cell.erase(cell.find_last_not_of(" \t\r") + 1);
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::string cell_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

}  // namespace

MeasuredRun read_measured(const std::string& path, const std::vector<std::string>& only) {
  InputFileRead file = read_regular_file(path, kMaxDataFileBytes);
  if (!file.text) throw DataError("--data " + path + ": " + file.error);
  const std::string content = std::move(*file.text);
  std::size_t at = 0;
  MeasuredRun r;
  r.path = path;
  std::vector<std::string> header;
  std::string text;
  int line_number = 0, header_line = 0;
  int time_col = -1, rpm_col = -1;
  std::vector<int> value_cols;
  auto where = [&](int line) { return path + ":" + std::to_string(line) + ": "; };
  while (at < content.size()) {
    const std::size_t end = std::min(content.find('\n', at), content.size());
    ++line_number;
    if (end - at > kMaxDataLineBytes)
      throw DataError(where(line_number) + "the line is longer than the limit of " + std::to_string(kMaxDataLineBytes) +
                      " bytes");
    text.assign(content, at, end - at);
    at = end + 1;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty() || text[0] == '#') continue;
    if (header.empty()) {
      header = split_cells(text);
      header_line = line_number;
      for (std::size_t i = 0; i < header.size(); ++i) {
        if (header[i] == "TIME") time_col = static_cast<int>(i);
        if (header[i] == "RPM") rpm_col = static_cast<int>(i);
      }
      if (time_col < 0) throw DataError(where(line_number) + "the header has no TIME column (header: " + text + ")");
      bool has_interval = false, has_history = false;
      for (const auto& h : header) {
        has_interval = has_interval || contains(interval_columns(), h);
        has_history = has_history || contains(history_columns(), h);
      }
      if (has_interval && has_history)
        throw DataError(where(line_number) + "the header mixes per-interval columns (GPPP ..) and sensor columns (GAA ..): give one kind per file");
      if (!has_interval && !has_history)
        throw DataError(where(line_number) + "no column to fit: need any of GPPP, GPRMS, GPBAR, GPL, GPU, CRBAR (per-interval table) or GAA, GAB, GAC, GRA, GRB, GRC (time history)");
      r.kind = has_interval ? DataKind::kIntervals : DataKind::kHistory;
      if (r.kind == DataKind::kIntervals && rpm_col < 0)
        throw DataError(where(line_number) + "a per-interval table needs an RPM column");
      const auto& known = r.kind == DataKind::kIntervals ? interval_columns() : history_columns();
      for (std::size_t i = 0; i < header.size(); ++i)
        if (contains(known, header[i]) && (only.empty() || contains(only, header[i]))) {
          r.columns.push_back(header[i]);
          value_cols.push_back(static_cast<int>(i));
        }
      for (const auto& want : only)
        if (!contains(header, want))
          throw DataError(where(line_number) + "columns names " + want + ", which this file does not have");
      if (r.columns.empty()) throw DataError(where(line_number) + "none of the requested columns is in this file");
      r.values.assign(r.columns.size(), {});
      continue;
    }
    const std::vector<std::string> cells = split_cells(text);
    if (cells.size() < header.size())
      throw DataError(where(line_number) + "has " + std::to_string(cells.size()) + " cells, the header " +
                      std::to_string(header.size()));
    auto number = [&](int col) {
      const std::string& cell = cells[col];
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(cell, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (cell.empty() || used != cell.size())
        throw DataError(where(line_number) + "column " + header[col] + ": '" + cell + "' is not a number");
      if (!std::isfinite(v)) throw DataError(where(line_number) + "column " + header[col] + ": value is not finite");
      if (!(std::abs(v) <= kMaxDataMagnitude))
        throw DataError(where(line_number) + "column " + header[col] + ": " + cell_text(v) + " is beyond +-" +
                        cell_text(kMaxDataMagnitude) + " (gaps in in, currents in A, TIME in s, RPM in rev/min)");
      return v;
    };
    const double t = number(time_col);
    if (!r.time.empty() && !(t > r.time.back()))
      throw DataError(where(line_number) + "TIME " + cell_text(t) + " does not increase (previous row " +
                      cell_text(r.time.back()) + ")");
    r.time.push_back(t);
    if (rpm_col >= 0) r.rpm.push_back(number(rpm_col));
    for (std::size_t k = 0; k < value_cols.size(); ++k) r.values[k].push_back(number(value_cols[k]));
    r.line.push_back(line_number);
  }
  if (header.empty()) throw DataError(path + ": no header line (the file is empty or only comments)");
  if (r.time.size() < 3)
    throw DataError(path + ": " + std::to_string(r.time.size()) + " data row(s) after the header at line " +
                    std::to_string(header_line) + ": a fit needs at least 3");
  return r;
}

}  // namespace amcd::optimize
