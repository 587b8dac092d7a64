/// \file
/// Print-interval statistics (listing block 6000), sampled once per controller sample.
///  - station A centre gap GAA: sum, sum of squares, min, max
///  - supply current CR: sum, min, max;  RB = (GAA+GAB+GAC)/3: sum, min, max
///  - GPRMS = sqrt((sum GAA^2 - NP*GPBAR^2)/(NP-1))  (the listing's one-pass form)
///  - GPPP  = |GPU - GPL|;  CNG, CPS in percent of the interval's samples.
///
/// After each print the extremes restart from the interval's means, as the listing does.
#pragma once

#include <cmath>

#include "amcd/model/pack.hpp"

namespace amcd {

/// One printed row, in the report's units: s, rev/min, inches, amperes, percent.
struct IntervalRow {
  double time = 0.0;   ///< TIME, s: the time of the print
  double rpm = 0.0;    ///< RPM, rev/min
  double gpbar = 0.0;  ///< GPBAR, in: mean of station A's centre gap GAA
  double gprms = 0.0;  ///< GPRMS, in: RMS of GAA about its mean
  double gpl = 0.0;    ///< GPL, in: smallest GAA
  double gpu = 0.0;    ///< GPU, in: largest GAA
  double gppp = 0.0;   ///< GPPP, in: |GPU - GPL|
  double crbar = 0.0;  ///< CRBAR, A: mean supply current CR
  double crl = 0.0;    ///< CRL, A: smallest CR
  double cru = 0.0;    ///< CRU, A: largest CR
  double cng = 0.0;    ///< CNG, percent of the samples with IAA at NILIM
  double cps = 0.0;    ///< CPS, percent of the samples with IAA at PILIM
  double rbl = 0.0;    ///< RBL, in: smallest RB = (GAA + GAB + GAC)/3
  double rbu = 0.0;    ///< RBU, in: largest RB
  double rbbar = 0.0;  ///< RBBAR, in: mean RB (printed by the listing's data block, not its report)
  long samples = 0;    ///< NP: controller samples in the interval
};

/// The listing's accumulators, in feet and amperes. T: double for a run, Pack<N> for a batch
/// (one case per lane; the rows are printed from a lane's copy, lane() and set_lane()).
template <class T>
class BasicIntervalStatistics {
 public:
  /// Initial extremes as the listing sets them (GPL = GPU = X30, CRL = CRU, RBL = RBU).
  void reset(T gap_extreme, T current_extreme, T rb_extreme) {
    gap_sum_ = gap_square_sum_ = current_sum_ = rb_sum_ = 0.0;
    gap_min_ = gap_max_ = gap_extreme;
    current_min_ = current_max_ = current_extreme;
    rb_min_ = rb_max_ = rb_extreme;
    negative_hits_ = positive_hits_ = 0.0;
    samples_ = 0;
  }

  /// Adds one controller sample: station A's centre gap GAA (ft), the supply current CR (A),
  /// the centre gaps GAB and GAC (ft), and whether station A's driver was at NILIM or PILIM.
  void collect(const T& gap_a, const T& supply_current, const T& gap_b, const T& gap_c,
               const mask_t<T>& negative_hit, const mask_t<T>& positive_hit) {
    assign_where(negative_hit, negative_hits_, T(negative_hits_ + 1.0));
    assign_where(positive_hit, positive_hits_, T(positive_hits_ + 1.0));
    gap_sum_ += gap_a;
    gap_square_sum_ += gap_a * gap_a;
    assign_where(gap_a > gap_max_, gap_max_, gap_a);
    assign_where(gap_a < gap_min_, gap_min_, gap_a);
    current_sum_ += supply_current;
    assign_where(supply_current > current_max_, current_max_, supply_current);
    assign_where(supply_current < current_min_, current_min_, supply_current);
    const T rb = (gap_a + gap_b + gap_c) / 3.0;
    rb_sum_ += rb;
    assign_where(rb > rb_max_, rb_max_, rb);
    assign_where(rb < rb_min_, rb_min_, rb);
    ++samples_;
  }

  /// NP: the samples collected since the last print (for a batch, the same for every lane:
  /// a lane's own count is kept by its owner and given to set_lane).
  long samples() const { return samples_; }

  /// Lane `lane`'s accumulators as a run's (a batch only); `samples` its NP.
  BasicIntervalStatistics<double> lane(int lane, long samples) const {
    BasicIntervalStatistics<double> s;
    s.gap_sum_ = gap_sum_[lane], s.gap_square_sum_ = gap_square_sum_[lane];
    s.gap_min_ = gap_min_[lane], s.gap_max_ = gap_max_[lane];
    s.current_sum_ = current_sum_[lane], s.current_min_ = current_min_[lane], s.current_max_ = current_max_[lane];
    s.rb_sum_ = rb_sum_[lane], s.rb_min_ = rb_min_[lane], s.rb_max_ = rb_max_[lane];
    s.negative_hits_ = negative_hits_[lane], s.positive_hits_ = positive_hits_[lane];
    s.samples_ = samples;
    return s;
  }
  /// Lane `lane` set to a run's accumulators (a batch only).
  void set_lane(int lane, const BasicIntervalStatistics<double>& s) {
    gap_sum_.set(lane, s.gap_sum_), gap_square_sum_.set(lane, s.gap_square_sum_);
    gap_min_.set(lane, s.gap_min_), gap_max_.set(lane, s.gap_max_);
    current_sum_.set(lane, s.current_sum_), current_min_.set(lane, s.current_min_);
    current_max_.set(lane, s.current_max_);
    rb_sum_.set(lane, s.rb_sum_), rb_min_.set(lane, s.rb_min_), rb_max_.set(lane, s.rb_max_);
    negative_hits_.set(lane, s.negative_hits_), positive_hits_.set(lane, s.positive_hits_);
  }

  /// The row the listing prints now (report units: in, A, percent), at TIME `time` (s) and
  /// `rpm` (rev/min), then the restart it makes (GPL = GPU = GPBAR, ...).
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
  template <class>
  friend class BasicIntervalStatistics;
  T gap_sum_ = 0.0, gap_square_sum_ = 0.0, gap_min_ = 0.0, gap_max_ = 0.0;  // GPSM, GPSQSM, GPL, GPU, ft
  T current_sum_ = 0.0, current_min_ = 0.0, current_max_ = 0.0;            // CRSM, CRL, CRU, A
  T rb_sum_ = 0.0, rb_min_ = 0.0, rb_max_ = 0.0;                            // RBSM, RBL, RBU, ft
  T negative_hits_ = 0.0, positive_hits_ = 0.0;                             // CNG, CPS counts
  long samples_ = 0;                                                         // NP
};
/// The statistics of one run.
using IntervalStatistics = BasicIntervalStatistics<double>;

}  // namespace amcd
