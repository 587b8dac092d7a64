#include "amcd/optimize/measured_data.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "amcd/model/input_file.hpp"
#include "measured_binary.hpp"

namespace amcd::optimize {

const std::vector<std::string>& interval_columns() {
  static const std::vector<std::string> c{"GPPP", "GPRMS", "GPBAR", "GPL", "GPU", "CRBAR"};
  return c;
}
const std::vector<std::string>& history_columns() {
  static const std::vector<std::string> c{"GAA", "GAB", "GAC", "GRA", "GRB", "GRC"};
  return c;
}

const std::vector<std::string>& data_variable_names() {
  // The order `simulate --csv` and `--history` write them: a binary file's columns are put in
  // it, so its fit is that CSV's bit for bit (the residual sums run in column order).
  static const std::vector<std::string> n{"TIME", "RPM", "GPBAR", "GPRMS", "GPL", "GPU", "GPPP", "CRBAR",
                                          "GAA",  "GAB", "GAC",   "GRA",   "GRB", "GRC"};
  return n;
}

BinaryFormat binary_format(const std::string& path, const std::string& content) {
  static const std::string hdf5("\x89HDF\r\n\x1a\n", 8);  // the HDF5 signature
  if (content.compare(0, 19, "MATLAB 5.0 MAT-file") == 0 || content.compare(0, 19, "MATLAB 7.3 MAT-file") == 0)
    return BinaryFormat::kMat;
  if (content.compare(0, 8, hdf5) == 0 || (content.size() >= 520 && content.compare(512, 8, hdf5) == 0))
    return BinaryFormat::kHdf5;
  std::string ext = path.substr(std::min(path.size(), path.find_last_of('.')));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".mat" || ext == ".h5" || ext == ".hdf5")
    throw DataError(path + ": neither a MAT-file header (MATLAB 5.0 / 7.3) nor an HDF5 signature: save with "
                    "-v7 or -v7.3 (MATLAB v4 files are not read), or write CSV");
  return BinaryFormat::kText;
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

// The column names `names` (the header line `text`, line `line_number`; a binary file's
// variables): the file's kind (a per-interval table or a time history) and the columns to fit
// (all it has of that kind, or `only`).
DataLayout read_names(std::vector<std::string> names, const std::string& text, int line_number,
                      const std::vector<std::string>& only, const std::string& where, MeasuredRun& r) {
  DataLayout d;
  d.header = std::move(names);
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

// A value read as `what` ("column GPPP"): finite and within kMaxDataMagnitude.
double checked_value(double v, const std::string& what, const std::string& cell, const std::string& where) {
  if (!std::isfinite(v)) throw DataError(where + what + ": value is not finite");
  if (!(std::abs(v) <= kMaxDataMagnitude))
    throw DataError(where + what + ": " + cell + " is beyond +-" + cell_text(kMaxDataMagnitude) +
                    " (gaps in in, currents in A, TIME in s, RPM in rev/min)");
  return v;
}

// Appends TIME `t` (increasing) to r.time.
void push_time(double t, const std::string& where, MeasuredRun& r) {
  if (!r.time.empty() && !(t > r.time.back()))
    throw DataError(where + "TIME " + cell_text(t) + " does not increase (previous row " + cell_text(r.time.back()) + ")");
  r.time.push_back(t);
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
    return checked_value(v, "column " + d.header[col], cell_text(v), where);
  };
  push_time(number(d.time_col), where, r);
  if (d.rpm_col >= 0) r.rpm.push_back(number(d.rpm_col));
  for (std::size_t k = 0; k < d.value_cols.size(); ++k) r.values[k].push_back(number(d.value_cols[k]));
  r.line.push_back(line_number);
}

// A MAT-file's or HDF5 file's vectors, checked as the CSV's rows are, in data_variable_names()
// order; `line` is the row's element number (1-based).
MeasuredRun run_of_vectors(const std::string& path, std::vector<NamedVector> vectors, const std::vector<std::string>& only) {
  auto rank = [](const NamedVector& v) {
    return std::find(data_variable_names().begin(), data_variable_names().end(), v.name) - data_variable_names().begin();
  };
  std::stable_sort(vectors.begin(), vectors.end(), [&](const NamedVector& a, const NamedVector& b) { return rank(a) < rank(b); });
  MeasuredRun r;
  r.path = path;
  if (std::none_of(vectors.begin(), vectors.end(), [](const NamedVector& v) { return v.name == "TIME"; }))
    throw DataError(path + ": no variable TIME, at the top level or in a struct (group): name the vectors as the "
                    "CSV's columns (TIME, RPM, GPPP, ... or TIME, GAA, ...)");
  std::vector<std::string> names;
  for (const NamedVector& v : vectors) names.push_back(v.name);
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ",") + n;
  const DataLayout d = read_names(names, text, 0, only, path + ": ", r);
  const std::size_t rows = vectors[static_cast<std::size_t>(d.time_col)].values.size();
  for (const NamedVector& v : vectors)
    if (v.values.size() != rows)
      throw DataError(path + ": variable " + v.label + " has " + std::to_string(v.values.size()) + " elements, TIME " +
                      std::to_string(rows) + ": every vector needs one value per row");
  auto value = [&](int col, std::size_t i) {
    const NamedVector& v = vectors[static_cast<std::size_t>(col)];
    return checked_value(v.values[i], "variable " + v.label + " element " + std::to_string(i + 1), cell_text(v.values[i]),
                         path + ": ");
  };
  for (std::size_t i = 0; i < rows; ++i) {
    push_time(value(d.time_col, i), path + ": variable " + vectors[d.time_col].label + " element " + std::to_string(i + 1) + ": ", r);
    if (d.rpm_col >= 0) r.rpm.push_back(value(d.rpm_col, i));
    for (std::size_t k = 0; k < d.value_cols.size(); ++k) r.values[k].push_back(value(d.value_cols[k], i));
    r.line.push_back(static_cast<int>(i + 1));
  }
  if (r.time.size() < 3)
    throw DataError(path + ": " + std::to_string(r.time.size()) + " value(s) per variable: a fit needs at least 3");
  return r;
}

}  // namespace

MeasuredRun read_measured(const std::string& path, const std::vector<std::string>& only) {
  InputFileRead file = read_regular_file(path, kMaxDataFileBytes);
  if (!file.text) throw DataError("--data " + path + ": " + file.error);
  const std::string content = std::move(*file.text);
  switch (binary_format(path, content)) {
    case BinaryFormat::kMat:
      return run_of_vectors(path, read_isolated(path, [&] { return read_mat_vectors(path, content); }), only);
    case BinaryFormat::kHdf5:
      return run_of_vectors(path, read_isolated(path, [&] { return read_hdf5_vectors(path, content.size()); }), only);
    case BinaryFormat::kText: break;
  }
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
    if (layout.header.empty()) layout = read_names(split_cells(text), text, line_number, only, where(line_number), r);
    else read_row(text, line_number, layout, where(line_number), r);
  }
  if (layout.header.empty()) throw DataError(path + ": no header line (the file is empty or only comments)");
  if (r.time.size() < 3)
    throw DataError(path + ": " + std::to_string(r.time.size()) + " data row(s) after the header at line " +
                    std::to_string(layout.header_line) + ": a fit needs at least 3");
  return r;
}

}  // namespace amcd::optimize
