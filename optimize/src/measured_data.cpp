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

namespace {

// Where a file's columns are: its header, TIME, RPM (-1: none) and the fitted columns.
struct DataLayout {
  std::vector<std::string> header;
  int time_col = -1, rpm_col = -1;
  std::vector<int> value_cols;  // in r.columns order
  int header_line = 0;
};

// The header line `text` (line `line_number`): the file's kind (a per-interval table or a time
// history) and the columns to fit (all it has of that kind, or `only`).
DataLayout read_header(const std::string& text, int line_number, const std::vector<std::string>& only,
                       const std::string& where, MeasuredRun& r) {
  DataLayout d;
  d.header = split_cells(text);
  d.header_line = line_number;
  for (std::size_t i = 0; i < d.header.size(); ++i) {
    if (d.header[i] == "TIME") d.time_col = static_cast<int>(i);
    if (d.header[i] == "RPM") d.rpm_col = static_cast<int>(i);
  }
  if (d.time_col < 0) throw DataError(where + "the header has no TIME column (header: " + text + ")");
  bool has_interval = false, has_history = false;
  for (const auto& h : d.header) {
    has_interval = has_interval || contains(interval_columns(), h);
    has_history = has_history || contains(history_columns(), h);
  }
  if (has_interval && has_history)
    throw DataError(where + "the header mixes per-interval columns (GPPP ..) and sensor columns (GAA ..): give one kind per file");
  if (!has_interval && !has_history)
    throw DataError(where + "no column to fit: need any of GPPP, GPRMS, GPBAR, GPL, GPU, CRBAR (per-interval table) or GAA, GAB, GAC, GRA, GRB, GRC (time history)");
  r.kind = has_interval ? DataKind::kIntervals : DataKind::kHistory;
  if (r.kind == DataKind::kIntervals && d.rpm_col < 0) throw DataError(where + "a per-interval table needs an RPM column");
  const auto& known = r.kind == DataKind::kIntervals ? interval_columns() : history_columns();
  for (std::size_t i = 0; i < d.header.size(); ++i)
    if (contains(known, d.header[i]) && (only.empty() || contains(only, d.header[i]))) {
      r.columns.push_back(d.header[i]);
      d.value_cols.push_back(static_cast<int>(i));
    }
  for (const auto& want : only)
    if (!contains(d.header, want)) throw DataError(where + "columns names " + want + ", which this file does not have");
  if (r.columns.empty()) throw DataError(where + "none of the requested columns is in this file");
  r.values.assign(r.columns.size(), {});
  return d;
}

// One data row `text`: TIME (increasing), RPM and the fitted columns, each a finite number
// within kMaxDataMagnitude.
void read_row(const std::string& text, int line_number, const DataLayout& d, const std::string& where, MeasuredRun& r) {
  const std::vector<std::string> cells = split_cells(text);
  if (cells.size() < d.header.size())
    throw DataError(where + "has " + std::to_string(cells.size()) + " cells, the header " + std::to_string(d.header.size()));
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
      throw DataError(where + "column " + d.header[col] + ": '" + cell + "' is not a number");
    if (!std::isfinite(v)) throw DataError(where + "column " + d.header[col] + ": value is not finite");
    if (!(std::abs(v) <= kMaxDataMagnitude))
      throw DataError(where + "column " + d.header[col] + ": " + cell_text(v) + " is beyond +-" +
                      cell_text(kMaxDataMagnitude) + " (gaps in in, currents in A, TIME in s, RPM in rev/min)");
    return v;
  };
  const double t = number(d.time_col);
  if (!r.time.empty() && !(t > r.time.back()))
    throw DataError(where + "TIME " + cell_text(t) + " does not increase (previous row " + cell_text(r.time.back()) + ")");
  r.time.push_back(t);
  if (d.rpm_col >= 0) r.rpm.push_back(number(d.rpm_col));
  for (std::size_t k = 0; k < d.value_cols.size(); ++k) r.values[k].push_back(number(d.value_cols[k]));
  r.line.push_back(line_number);
}

}  // namespace

MeasuredRun read_measured(const std::string& path, const std::vector<std::string>& only) {
  InputFileRead file = read_regular_file(path, kMaxDataFileBytes);
  if (!file.text) throw DataError("--data " + path + ": " + file.error);
  const std::string content = std::move(*file.text);
  MeasuredRun r;
  r.path = path;
  DataLayout layout;
  std::string text;
  int line_number = 0;
  auto where = [&](int line) { return path + ":" + std::to_string(line) + ": "; };
  for (std::size_t at = 0; at < content.size();) {
    const std::size_t end = std::min(content.find('\n', at), content.size());
    ++line_number;
    if (end - at > kMaxDataLineBytes)
      throw DataError(where(line_number) + "the line is longer than the limit of " + std::to_string(kMaxDataLineBytes) +
                      " bytes");
    text.assign(content, at, end - at);
    at = end + 1;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty() || text[0] == '#') continue;
    if (layout.header.empty()) layout = read_header(text, line_number, only, where(line_number), r);
    else read_row(text, line_number, layout, where(line_number), r);
  }
  if (layout.header.empty()) throw DataError(path + ": no header line (the file is empty or only comments)");
  if (r.time.size() < 3)
    throw DataError(path + ": " + std::to_string(r.time.size()) + " data row(s) after the header at line " +
                    std::to_string(layout.header_line) + ": a fit needs at least 3");
  return r;
}

}  // namespace amcd::optimize
