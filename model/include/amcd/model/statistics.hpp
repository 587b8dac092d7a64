// Print-interval statistics (listing block 6000), sampled once per controller sample.
//   station A centre gap GAA: sum, sum of squares, min, max
//   supply current CR: sum, min, max;  RB = (GAA+GAB+GAC)/3: sum, min, max
//   GPRMS = sqrt((sum GAA^2 - NP*GPBAR^2)/(NP-1))  (the listing's one-pass form)
//   GPPP  = |GPU - GPL|;  CNG, CPS in percent of the interval's samples.
// After each print the extremes restart from the interval's means, as the listing does.
#pragma once

#include <cmath>

namespace amcd {

/// One printed row, in the report's units: s, rev/min, inches, amperes, percent.
struct IntervalRow {
  double time = 0.0;   // TIME, s
  double rpm = 0.0;    // RPM, rev/min
  double gpbar = 0.0;  // GPBAR, in
  double gprms = 0.0;  // GPRMS, in
  double gpl = 0.0;    // GPL, in
  double gpu = 0.0;    // GPU, in
  double gppp = 0.0;   // GPPP, in
  double crbar = 0.0;  // CRBAR, A
  double crl = 0.0;    // CRL, A
  double cru = 0.0;    // CRU, A
  double cng = 0.0;    // CNG, percent
  double cps = 0.0;    // CPS, percent
  double rbl = 0.0;    // RBL, in
  double rbu = 0.0;    // RBU, in
  double rbbar = 0.0;  // RBBAR, in (printed by the listing's data block, not its report)
  long samples = 0;    // NP
};

/// The listing's accumulators, in feet and amperes.
class IntervalStatistics {
 public:
  /// Initial extremes as the listing sets them (GPL = GPU = X30, CRL = CRU, RBL = RBU).
  void reset(double gap_extreme, double current_extreme, double rb_extreme) {
    gap_sum_ = gap_square_sum_ = current_sum_ = rb_sum_ = 0.0;
    gap_min_ = gap_max_ = gap_extreme;
    current_min_ = current_max_ = current_extreme;
    rb_min_ = rb_max_ = rb_extreme;
    negative_hits_ = positive_hits_ = 0.0;
    samples_ = 0;
  }

  void collect(double gap_a, double supply_current, double gap_b, double gap_c,
               bool negative_hit, bool positive_hit) {
    if (negative_hit) negative_hits_ += 1.0;
    if (positive_hit) positive_hits_ += 1.0;
    gap_sum_ += gap_a;
    gap_square_sum_ += gap_a * gap_a;
    if (gap_a > gap_max_) gap_max_ = gap_a;
    if (gap_a < gap_min_) gap_min_ = gap_a;
    current_sum_ += supply_current;
    if (supply_current > current_max_) current_max_ = supply_current;
    if (supply_current < current_min_) current_min_ = supply_current;
    const double rb = (gap_a + gap_b + gap_c) / 3.0;
    rb_sum_ += rb;
    if (rb > rb_max_) rb_max_ = rb;
    if (rb < rb_min_) rb_min_ = rb;
    ++samples_;
  }

  long samples() const { return samples_; }

  /// The row the listing prints now, then the restart it makes (GPL = GPU = GPBAR, ...).
  IntervalRow print_and_restart(double time, double rpm) {
    IntervalRow r;
    r.time = time;
    r.rpm = rpm;
    r.samples = samples_;
    const double div1 = samples_ > 0 ? 1.0 / static_cast<double>(samples_) : 0.0;
    double gpbar = gap_sum_ * div1;
    r.crbar = current_sum_ * div1;
    double rbbar = rb_sum_ * div1;
    const double div2 = samples_ > 1 ? 1.0 / static_cast<double>(samples_ - 1) : 0.0;
    // Clamped at zero: rounding can leave the one-pass variance a hair negative.
    const double variance = (gap_square_sum_ - static_cast<double>(samples_) * gpbar * gpbar) * div2;
    const double gprms = variance > 0.0 ? std::sqrt(variance) : 0.0;
    r.gpbar = 12.0 * gpbar;
    r.gprms = 12.0 * gprms;
    r.gpu = 12.0 * gap_max_;
    r.gpl = 12.0 * gap_min_;
    r.rbu = 12.0 * rb_max_;
    r.rbl = 12.0 * rb_min_;
    r.rbbar = 12.0 * rbbar;
    r.gppp = std::abs(r.gpu - r.gpl);
    r.crl = current_min_;
    r.cru = current_max_;
    r.cng = 100.0 * negative_hits_ * div1;
    r.cps = 100.0 * positive_hits_ * div1;
    reset(r.gpbar / 12.0, r.crbar, r.rbbar / 12.0);
    return r;
  }

 private:
  double gap_sum_ = 0.0, gap_square_sum_ = 0.0, gap_min_ = 0.0, gap_max_ = 0.0;  // GPSM, GPSQSM, GPL, GPU, ft
  double current_sum_ = 0.0, current_min_ = 0.0, current_max_ = 0.0;            // CRSM, CRL, CRU, A
  double rb_sum_ = 0.0, rb_min_ = 0.0, rb_max_ = 0.0;                            // RBSM, RBL, RBU, ft
  double negative_hits_ = 0.0, positive_hits_ = 0.0;                             // CNG, CPS counts
  long samples_ = 0;                                                              // NP
};

}  // namespace amcd
