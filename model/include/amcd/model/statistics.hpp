/// \file
/// Print-interval statistics (listing block 6000), sampled once per controller sample.
///  - station A centre gap GAA: sum, sum of squares, min, max
///  - supply current CR: sum, min, max;  RB = (GAA+GAB+GAC)/3: sum, min, max
///  - GPRMS = sqrt((sum GAA^2 - NP*GPBAR^2)/(NP-1))  (the listing's one-pass form)
///  - GPPP  = |GPU - GPL|;  CNG, CPS in percent of the interval's samples.
///
/// After each print the extremes restart from the interval's means, as the listing does.
///
/// Beside the listing's, every station's statistics (StationStatistics): each axial and radial
/// gap's mean, RMS about the mean, true extremes and peak to peak; each coil current's and the
/// supply current's RMS and peak. Their extremes start afresh each interval (the interval's own
/// samples alone), and their sums are taken about a shift (the previous interval's mean), so
/// the RMS keeps its digits when the motion is small beside the gap.
#pragma once

#include <array>
#include <cmath>
#include <limits>

#include "amcd/model/controller.hpp"
#include "amcd/model/gaps.hpp"
#include "amcd/model/pack.hpp"

namespace amcd {

/// One gap's statistics over a print interval, in.
struct GapStatistics {
  double mean = 0.0;  ///< mean, in
  double rms = 0.0;   ///< RMS about the mean, in: sqrt(sum (g - mean)^2 / (NP - 1)), as GPRMS; 0 for NP = 1
  double min = 0.0;   ///< smallest, in
  double max = 0.0;   ///< largest, in
  double pp = 0.0;    ///< peak to peak, in: max - min
};

/// One current's statistics over a print interval, A.
struct CurrentStatistics {
  double rms = 0.0;   ///< root mean square of the current itself, A: sqrt(sum I^2 / NP)
  double peak = 0.0;  ///< largest |I|, A
};

/// Every station's statistics over a print interval (report units: in, A).
struct StationStatistics {
  std::array<GapStatistics, 3> axial_gap;         ///< GAA, GAB, GAC (stations A, B, C)
  std::array<GapStatistics, 3> radial_gap;        ///< GRA, GRB, GRC
  std::array<CurrentStatistics, 6> coil_current;  ///< IAA, IAB, IAC, IRA, IRB, IRC
  CurrentStatistics supply_current;               ///< CR
};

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
  StationStatistics stations;  ///< every station's gaps and currents (not printed by the listing)
};

/// The accumulators of StationStatistics, in ft and A, about a shift per gap. T: double or a Pack.
template <class T>
struct StationAccumulators {
  static constexpr int kGaps = 6;      ///< GAA, GAB, GAC, GRA, GRB, GRC
  static constexpr int kCurrents = 7;  ///< IAA .. IRC, CR
  /// Per gap, ft: the shift, the sums of (g - shift) and (g - shift)^2, the extremes.
  ///@{
  std::array<T, kGaps> shift{}, sum{}, square_sum{}, min{}, max{};
  ///@}
  /// Per current: the sum of I^2 (A^2) and the largest |I| (A).
  ///@{
  std::array<T, kCurrents> current_square_sum{}, current_peak{};
  ///@}

  /// Cleared sums, extremes at +-infinity, `shift` the gaps' new shifts (ft).
  void reset(const std::array<T, kGaps>& new_shift) {
    shift = new_shift;
    for (int i = 0; i < kGaps; ++i) {
      sum[i] = square_sum[i] = T(0.0);
      min[i] = T(std::numeric_limits<double>::infinity());
      max[i] = T(-std::numeric_limits<double>::infinity());
    }
    for (int i = 0; i < kCurrents; ++i) current_square_sum[i] = current_peak[i] = T(0.0);
  }

  /// Adds one sample: the six gaps (ft) and the seven currents (A).
  AMCD_PHYSICS void collect(const std::array<T, kGaps>& gap, const std::array<T, kCurrents>& current) {
    using std::abs;
    for (int i = 0; i < kGaps; ++i) {
      const T d = gap[i] - shift[i];
      sum[i] += d;
      square_sum[i] += d * d;
      min[i] = select(gap[i] < min[i], gap[i], min[i]);  // branch-free: vectorizes for double too
      max[i] = select(gap[i] > max[i], gap[i], max[i]);
    }
    for (int i = 0; i < kCurrents; ++i) {
      current_square_sum[i] += current[i] * current[i];
      const T magnitude = abs(current[i]);
      current_peak[i] = select(magnitude > current_peak[i], magnitude, current_peak[i]);
    }
  }

  /// The statistics of `samples` samples (a run's accumulators: T = double), report units.
  StationStatistics statistics(long samples) const {
    StationStatistics s;
    const double n = static_cast<double>(samples);
    for (int i = 0; i < kGaps; ++i) {
      GapStatistics& g = i < 3 ? s.axial_gap[i] : s.radial_gap[i - 3];
      const double mean_offset = samples > 0 ? sum[i] / n : 0.0;
      // Clamped at zero: rounding can leave the variance a hair negative.
      const double variance = samples > 1 ? (square_sum[i] - sum[i] * mean_offset) / (n - 1.0) : 0.0;
      g.mean = 12.0 * (shift[i] + mean_offset);
      g.rms = variance > 0.0 ? 12.0 * std::sqrt(variance) : 0.0;
      g.min = samples > 0 ? 12.0 * min[i] : g.mean;
      g.max = samples > 0 ? 12.0 * max[i] : g.mean;
      g.pp = g.max - g.min;
    }
    for (int i = 0; i < kCurrents; ++i) {
      CurrentStatistics& c = i < 6 ? s.coil_current[i] : s.supply_current;
      c.rms = samples > 0 ? std::sqrt(current_square_sum[i] / n) : 0.0;
      c.peak = current_peak[i];
    }
    return s;
  }

  /// Lane `lane` as a run's accumulators (T a Pack).
  StationAccumulators<double> lane(int lane) const {
    StationAccumulators<double> a;
    for (int i = 0; i < kGaps; ++i) {
      a.shift[i] = shift[i][lane], a.sum[i] = sum[i][lane], a.square_sum[i] = square_sum[i][lane];
      a.min[i] = min[i][lane], a.max[i] = max[i][lane];
    }
    for (int i = 0; i < kCurrents; ++i)
      a.current_square_sum[i] = current_square_sum[i][lane], a.current_peak[i] = current_peak[i][lane];
    return a;
  }
  /// Lane `lane` set to a run's accumulators (T a Pack).
  void set_lane(int lane, const StationAccumulators<double>& a) {
    for (int i = 0; i < kGaps; ++i) {
      shift[i].set(lane, a.shift[i]), sum[i].set(lane, a.sum[i]), square_sum[i].set(lane, a.square_sum[i]);
      min[i].set(lane, a.min[i]), max[i].set(lane, a.max[i]);
    }
    for (int i = 0; i < kCurrents; ++i)
      current_square_sum[i].set(lane, a.current_square_sum[i]), current_peak[i].set(lane, a.current_peak[i]);
  }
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

  /// The station statistics' first shifts: each gap's value near the run's start (ft).
  void reset_stations(const std::array<T, 6>& gap_shift) { stations_.reset(gap_shift); }

  /// Adds one controller sample: its gaps (ft) and the currents after the limits (A).
  AMCD_PHYSICS void collect(const Gaps<T>& gaps, const BasicControllerOutput<T>& command) {
    collect(gaps.axial[0], command.supply_current, gaps.axial[1], gaps.axial[2], command.station_a_negative_limit,
            command.station_a_positive_limit);
    const auto& i = command.current;
    stations_.collect({gaps.axial[0], gaps.axial[1], gaps.axial[2], gaps.radial[0], gaps.radial[1], gaps.radial[2]},
                      {i[0], i[1], i[2], i[3], i[4], i[5], command.supply_current});
  }

  /// Adds one controller sample to the listing's accumulators alone: station A's centre gap GAA
  /// (ft), the supply current CR (A), the centre gaps GAB and GAC (ft), and whether station A's
  /// driver was at NILIM or PILIM.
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
    s.stations_ = stations_.lane(lane);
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
    stations_.set_lane(lane, s.stations_);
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
    r.stations = stations_.statistics(samples_);
    reset(r.gpbar / 12.0, r.crbar, r.rbbar / 12.0);
    std::array<double, 6> mean;
    for (int k = 0; k < 6; ++k) mean[k] = (k < 3 ? r.stations.axial_gap[k] : r.stations.radial_gap[k - 3]).mean / 12.0;
    stations_.reset(mean);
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
  StationAccumulators<T> stations_;                                          // every station's gaps and currents
};
/// The statistics of one run.
using IntervalStatistics = BasicIntervalStatistics<double>;

}  // namespace amcd
