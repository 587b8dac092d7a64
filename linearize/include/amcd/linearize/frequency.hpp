/// \file
/// Frequency response of the closed loops at the operating point.
///
/// Station loops: loop j is broken at its current command with the other five loops closed;
///
///     continuous (ideal analog PD, u = -K x, K = Kp C + Kd C A):  L_j(s) = K_j (sI - A_j)^-1 B_j
///     sampled (ZOH plant, the listing's PD, u = G z):            L_j(z) = -G_j (zI - P_j)^-1 G_j'
///
/// where A_j, P_j have every loop but j closed (neutral spin states H3, TH3 left out). Sign
/// convention: negative feedback, the loop closes as u_j = -L_j u_j, so S_j = 1/(1 + L_j) and
/// the critical point is -1 (as MATLAB's `margin`, `nyquist`, `feedback(L, 1)` take it).
/// Frequency grid: `points` frequencies spaced logarithmically from 0.01 Hz to the Nyquist
/// frequency 1/(2 dt), both included; the margins and the |S| peak are searched on that grid
/// plus 0 Hz, and refined between grid points (bisection, golden section).
/// Margins (MATLAB's `margin`; python-control's `stability_margins`):
///  - phase crossovers: arg L = 180 deg with Re L < 0 (incl. L real negative at 0 Hz or at the
///    Nyquist frequency); the gain margin there is 1/|L| (in dB). Of several, the one nearest to
///    0 dB is `gain_margin_db`; the nearest above 0 dB (gain may rise by that) and below 0 dB
///    (gain may fall by that: the open loop is unstable) are kept apart.
///  - gain crossovers: |L| = 1; phase margin PM = mod(arg L, 360) - 180 deg, the smallest |PM|.
///  - stability margin: min |1 + L| = 1/max|S|, the radius of the |S|-peak circle around -1.
///
/// A margin with no crossing in 0 Hz .. Nyquist is std::nullopt (printed `-`, JSON null).
///
/// ISO 14839-3:2006 (Vibration of rotating machinery equipped with active magnetic bearings,
/// part 3: evaluation of stability) grades the peak sensitivity; the zone limits as widely
/// quoted from it: A/B 3 (9.5 dB), B/C 4 (12 dB), C/D 5 (14 dB).
///
/// Warp transmissibility: the steady response of the sensor gaps to the rim warp at spin rate
/// OMG3, the 2/rev axial warp (frequency 2 OMG3) and the 3/rev radial warp (3 OMG3):
/// |gap| / warp amplitude, and the peak-to-peak gap 2 |GAA| it predicts for station A.
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "amcd/linearize/linear_model.hpp"
#include "amcd/linearize/modes.hpp"

namespace amcd::linearize {

/// ISO 14839-3's zone limits of the peak sensitivity max |S| (ratios, not dB).
struct IsoZoneLimits {
  double ab = 3.0;  ///< A/B, |S| peak ratio (9.5 dB)
  double bc = 4.0;  ///< B/C (12 dB)
  double cd = 5.0;  ///< C/D (14 dB)
};
/// 'A' .. 'D' for a peak sensitivity (ratio).
char iso_zone(double peak, const IsoZoneLimits& limits = {});

/// Station loop names, in loop order: "axial A", "axial B", "axial C", "radial A", "radial B", "radial C".
const std::vector<std::string>& loop_names();

/// Loop j (0..5) as a single-input single-output state-space model, L(lambda) = C (lambda I - A)^-1 B + D:
/// the input is loop j's current command (A), the output the current the loop feeds back with
/// the sign of negative feedback (u_j = -y closes it). Continuous: lambda = s; sampled: lambda = z,
/// sample time dt. States: the plant's without H3, TH3 (ft, slug ft/s, rad), and for the sampled
/// loop the controller's previous-sample errors (ft).
struct LoopModel {
  std::string loop;                      ///< "axial A" .. "radial C"
  /// A n x n, B n x 1, C 1 x n.
  ///@{
  Eigen::MatrixXd A, B, C;
  ///@}
  double D = 0.0;                        ///< feedthrough, A per A
  bool discrete = false;                 ///< sampled loop (lambda = z), else continuous (lambda = s)
  double dt = 0.0;                       ///< sample time, s (discrete)
  std::vector<std::string> state_names;  ///< n
  /// L at `hz` (lambda = j 2 pi hz, or e^{j 2 pi hz dt}).
  std::complex<double> evaluate(double hz) const;
  /// Reduces A to Hessenberg form once, so evaluate() costs O(n^2) per frequency; loop_model()
  /// calls it. Call it again after changing A, B or C (without it, evaluate() solves by LU).
  void prepare();

 private:
  bool prepared_ = false;
  Eigen::MatrixXd hessenberg_;       // H = Q^T A Q
  Eigen::VectorXd rotated_input_;    // Q^T B
  Eigen::RowVectorXd rotated_output_;  // C Q
};
/// Loop `loop` (0..5) of model `kind` as a LoopModel (prepared).
/// kSimulation is taken as kSampled (the loop the hardware has).
LoopModel loop_model(const LinearModels& m, ModelKind kind, int loop);

/// The frequency grid: `points` frequencies log-spaced from 0.01 Hz to nyquist_hz, both included.
std::vector<double> frequency_grid(double nyquist_hz, int points);
inline constexpr double kLowestFrequencyHz = 0.01;  ///< the frequency grid's first point, Hz

/// Margins of a loop (see the top of this file); nullopt where there is no crossing.
struct LoopMargins {
  std::optional<double> gain_margin_db;        ///< phase crossover nearest 0 dB (signed), dB
  std::optional<double> phase_crossover_hz;    ///< its frequency, Hz
  std::optional<double> gain_margin_upper_db;  ///< gain increase to instability (> 0 dB)
  std::optional<double> gain_margin_upper_hz;  ///< its phase crossover's frequency, Hz
  std::optional<double> gain_margin_lower_db;  ///< gain decrease to instability (< 0 dB)
  std::optional<double> gain_margin_lower_hz;  ///< its phase crossover's frequency, Hz
  std::optional<double> phase_margin_deg;      ///< mod(arg L, 360) - 180 at the gain crossover, smallest |PM|, deg
  std::optional<double> gain_crossover_hz;     ///< that gain crossover's frequency, Hz
};
/// The margins of `loop` from its response on `grid` (Hz, ascending; L on it), refined by bisection.
LoopMargins loop_margins(const LoopModel& loop, const std::vector<double>& grid,
                         const std::vector<std::complex<double>>& response);

/// One station loop's frequency response on the grid, its sensitivity peak, ISO zone and margins.
struct LoopResponse {
  std::string loop;                  ///< "axial A" .. "radial C"
  double peak = 0.0;                 ///< max |S| over 0 Hz .. Nyquist
  double peak_frequency_hz = 0.0;    ///< where it is, Hz
  double stability_margin = 0.0;     ///< min |1 + L| = 1/peak
  char zone = 'A';                   ///< ISO 14839-3 zone of the peak, 'A' .. 'D'
  std::optional<double> gain_margin_upper_db;  ///< gain increase to instability, dB
  std::optional<double> gain_margin_lower_db;  ///< gain decrease to instability (negative dB)
  std::optional<double> phase_margin_deg;      ///< phase margin, deg
  std::optional<double> gain_crossover_hz;     ///< the phase margin's gain crossover, Hz
  LoopMargins margins;               ///< all margins with their crossover frequencies
  std::vector<double> frequency_hz;  ///< the grid (frequency_grid), Hz
  std::vector<double> sensitivity;   ///< |S| on the grid
  std::vector<double> loop_gain;     ///< |L| on the grid
  std::vector<double> loop_phase_deg;  ///< arg L on the grid, deg in (-180, 180]
  std::vector<std::complex<double>> loop_response;  ///< L on the grid
  std::vector<std::complex<double>> sensitivity_response;  ///< S = 1/(1 + L) on the grid
};

/// The station loops of the continuous or sampled model: all six (axial A, B, C, radial A, B, C),
/// or those `which` selects, in that order; each on a grid of `points` frequencies, graded by
/// `limits`.
std::vector<LoopResponse> loop_responses(const LinearModels& m, ModelKind kind, int points = 1200,
                                         const IsoZoneLimits& limits = {},
                                         const std::array<bool, 6>& which = {true, true, true, true, true, true});

/// The warp transmissibility at one spin rate, continuous and sampled models.
struct Transmissibility {
  double rpm = 0.0;  ///< spin speed, rev/min
  /// |GA station| / WAL at 2/rev, stations A, B, C (continuous, sampled).
  ///@{
  std::array<double, 3> axial_continuous{}, axial_sampled{};
  ///@}
  /// |GR station| / WRL at 3/rev, stations A, B, C (continuous, sampled).
  ///@{
  std::array<double, 3> radial_continuous{}, radial_sampled{};
  ///@}
  double gppp_continuous = 0.0;  ///< predicted peak-to-peak GAA, ft, for the case's WAL
  double gppp_sampled = 0.0;     ///< the same from the sampled model, ft
};
/// The transmissibility of `m` at its operating point's spin rate, for the case's warp.
Transmissibility transmissibility(const LinearModels& m, const SimulationCase& c);

}  // namespace amcd::linearize
