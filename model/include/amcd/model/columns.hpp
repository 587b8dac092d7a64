/// \file
/// The columns of the simulator's two tables, by name: the print-interval statistics
/// (IntervalRow) and the per-sample time history (SampleRecord). One table of names, units
/// and row -> values mapping, shared by the CSV writer (`amcd simulate --csv/--history`) and
/// the Python module, so a column cannot mean one thing in a file and another in numpy.
/// Values are in report units: s, rev/min, in, A, percent, rad; NP is a sample count.
#pragma once

#include <array>
#include <cstddef>
#include <deque>
#include <string>
#include <vector>

#include "amcd/model/simulator.hpp"
#include "amcd/model/statistics.hpp"

namespace amcd {

/// One column of a simulator table.
struct Column {
  const char* name;         ///< the CSV header name, the listing's symbol ("GPPP")
  const char* unit;         ///< "s", "rev/min", "in", "A", "percent", "rad", "" for a count
  const char* description;  ///< what it is
  bool count = false;       ///< a whole number (printed as an integer), else a real number
};

inline constexpr std::size_t kListingIntervalColumnCount = 16;  ///< the listing's columns, TIME .. NP
/// Station columns: 6 gaps x (mean, rms, min, max, pp), 7 currents x (rms, peak).
inline constexpr std::size_t kStationColumnCount = 6 * 5 + 7 * 2;
/// Columns of the interval table (IntervalRow): the listing's, then the stations'.
inline constexpr std::size_t kIntervalColumnCount = kListingIntervalColumnCount + kStationColumnCount;
inline constexpr std::size_t kHistoryColumnCount = 18;   ///< columns of the time history (SampleRecord)

namespace detail {
/// The listing's 16 interval columns, TIME .. NP.
inline std::vector<Column> listing_interval_columns() {
  return {
      {"TIME", "s", "time at the end of the print interval"},
      {"RPM", "rev/min", "spin speed"},
      {"GPBAR", "in", "mean axial gap of station A (centre)"},
      {"GPRMS", "in", "RMS of station A's axial gap about its mean"},
      {"GPL", "in", "smallest axial gap of station A"},
      {"GPU", "in", "largest axial gap of station A"},
      {"GPPP", "in", "peak-to-peak axial gap of station A (GPU - GPL)"},
      {"CRBAR", "A", "mean supply current"},
      {"CRL", "A", "smallest supply current"},
      {"CRU", "A", "largest supply current"},
      {"CNG", "percent", "samples with station A's driver at its negative limit NILIM"},
      {"CPS", "percent", "samples with station A's driver at its positive limit PILIM"},
      {"RBL", "in", "smallest RB = (GAA + GAB + GAC)/3, the mean of the three axial gaps"},
      {"RBU", "in", "largest RB"},
      {"RBBAR", "in", "mean RB"},
      {"NP", "", "controller samples in the interval", true},
  };
}
}  // namespace detail

/// The interval table's kIntervalColumnCount columns: the listing's TIME, RPM, GPBAR, GPRMS,
/// GPL, GPU, GPPP, CRBAR, CRL, CRU, CNG, CPS, RBL, RBU, RBBAR, NP, then every station's:
/// gap.axial.A.mean, .rms, .min, .max, .pp, the same for B, C and gap.radial.A..C, then
/// current.axial.A.rms, .peak, ..., current.radial.C.rms, .peak, current.supply.rms, .peak.
inline const std::vector<Column>& interval_columns() {
  static const std::vector<Column> columns = [] {
    std::vector<Column> c = detail::listing_interval_columns();
    // Static storage for the composed names and descriptions (the Column holds pointers; a
    // deque never moves its elements).
    static std::deque<std::string> text;
    auto add = [&](const std::string& name, const char* unit, const std::string& description) {
      text.push_back(name);
      const char* n = text.back().c_str();
      text.push_back(description);
      c.push_back({n, unit, text.back().c_str()});
    };
    const char* const stations[3] = {"A", "B", "C"};
    const char* const gap_statistics[5][2] = {{"mean", "mean"},
                                              {"rms", "RMS about the mean"},
                                              {"min", "smallest"},
                                              {"max", "largest"},
                                              {"pp", "peak to peak (max - min)"}};
    for (const char* axis : {"axial", "radial"})
      for (const char* st : stations)
        for (const auto& stat : gap_statistics)
          add(std::string("gap.") + axis + "." + st + "." + stat[0], "in",
              std::string(stat[1]) + " of station " + st + "'s " + axis + " gap in the interval");
    for (const char* axis : {"axial", "radial"})
      for (const char* st : stations) {
        add(std::string("current.") + axis + "." + st + ".rms", "A",
            std::string("RMS of station ") + st + "'s " + axis + " control current in the interval");
        add(std::string("current.") + axis + "." + st + ".peak", "A",
            std::string("largest |current| of station ") + st + "'s " + axis + " coil in the interval");
      }
    add("current.supply.rms", "A", "RMS of the supply current in the interval");
    add("current.supply.peak", "A", "largest supply current in the interval (CRU restarts from CRBAR; this does not)");
    return c;
  }();
  return columns;
}

/// One interval row's values in interval_columns() order (NP as a double: exact below 2^53).
inline std::array<double, kIntervalColumnCount> interval_values(const IntervalRow& r) {
  std::array<double, kIntervalColumnCount> v{r.time, r.rpm, r.gpbar, r.gprms, r.gpl,   r.gpu,   r.gppp,  r.crbar,
                                             r.crl,  r.cru, r.cng,   r.cps,   r.rbl,   r.rbu,   r.rbbar,
                                             static_cast<double>(r.samples)};
  std::size_t k = kListingIntervalColumnCount;
  for (const auto* gaps : {&r.stations.axial_gap, &r.stations.radial_gap})
    for (const GapStatistics& g : *gaps) {
      v[k++] = g.mean, v[k++] = g.rms, v[k++] = g.min, v[k++] = g.max, v[k++] = g.pp;
    }
  for (const CurrentStatistics& c : r.stations.coil_current) v[k++] = c.rms, v[k++] = c.peak;
  v[k++] = r.stations.supply_current.rms, v[k++] = r.stations.supply_current.peak;
  return v;
}

/// The time history's kHistoryColumnCount columns: TIME, RPM, GAA, GAB, GAC, GRA, GRB, GRC,
/// IAA, IAB, IAC, IRA, IRB, IRC, CR, X3, TH1, TH2.
inline const std::vector<Column>& history_columns() {
  static const std::vector<Column> columns = {
      {"TIME", "s", "time of the sample"},
      {"RPM", "rev/min", "spin speed"},
      {"GAA", "in", "axial gap, station A"},
      {"GAB", "in", "axial gap, station B"},
      {"GAC", "in", "axial gap, station C"},
      {"GRA", "in", "radial gap, station A"},
      {"GRB", "in", "radial gap, station B"},
      {"GRC", "in", "radial gap, station C"},
      {"IAA", "A", "axial control current, station A"},
      {"IAB", "A", "axial control current, station B"},
      {"IAC", "A", "axial control current, station C"},
      {"IRA", "A", "radial control current, station A"},
      {"IRB", "A", "radial control current, station B"},
      {"IRC", "A", "radial control current, station C"},
      {"CR", "A", "supply current"},
      {"X3", "in", "axial position of the rim"},
      {"TH1", "rad", "tilt about x"},
      {"TH2", "rad", "tilt about y"},
  };
  return columns;
}

/// One sample's values in history_columns() order.
inline std::array<double, kHistoryColumnCount> history_values(const SampleRecord& s) {
  return {s.time,          s.rpm,           s.axial_gap[0],  s.axial_gap[1],  s.axial_gap[2],  s.radial_gap[0],
          s.radial_gap[1], s.radial_gap[2], s.current[0],    s.current[1],    s.current[2],    s.current[3],
          s.current[4],    s.current[5],    s.supply_current, s.axial_position, s.tilt_x,         s.tilt_y};
}

}  // namespace amcd
