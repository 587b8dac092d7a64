/// \file
/// Fitting rim-warp amplitudes (and optionally phases, extra axial harmonics and per-sensor
/// offsets) to measured data with Ceres: every residual comes from the full nonlinear
/// simulation of the run's conditions (dt, print interval and spin schedule from the data),
/// weighted by the measurement noise (given, or estimated from the residuals).
///
///     residual = (model + offset - measured) / sigma
///
/// Derivatives: central differences through the simulation (the 2p perturbed runs in
/// parallel), step 1e-4 of the value (at least 1e-7 in) for amplitudes and 0.01 deg for phases.
/// Several runs share the warp parameters; per-run offsets make the problem sparse, solved by
/// SPARSE_NORMAL_CHOLESKY (SuiteSparse). Standard deviations from Ceres' covariance, scaled by
/// the residual variance when the noise was estimated.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "amcd/model/parameters.hpp"
#include "amcd/optimize/measured_data.hpp"

namespace amcd::optimize {

/// What a warp fit fits and how (validated: make_fit_options).
struct WarpFitOptions {
  /// Fit the axial amplitude WAL, the radial amplitude WRL, their phases, per-sensor offsets.
  ///@{
  bool fit_axial = true, fit_radial = false, fit_phase = false, fit_offsets = false;
  ///@}
  std::vector<int> harmonics;             ///< extra axial orders, amplitude and phase fitted
  std::optional<double> noise;            ///< sigma of the gap columns, in
  std::optional<double> noise_current;    ///< sigma of CRBAR, A
  std::optional<double> noise_relative;   ///< sigma = this * |measured|
  bool rpm_initial_given = false;         ///< the case's rpm-initial, not the data's first RPM
  int threads = 0;                        ///< 0: all cores
  int max_iterations = 50;                ///< Ceres iterations at most
  /// True if fit_warp() can run these options; else false and *why (if given) names the field:
  /// something to fit; fit_phase with axial or radial; at most 4 harmonics, each an order 1..8
  /// other than 2; each noise given finite and > 0; threads 0..1024; max_iterations 1..10000.
  bool IsValid(std::string* why) const;
};

/// One fitted parameter: its start, its estimate and standard deviation.
struct FittedParameter {
  std::string name;   ///< axial_warp, axial_warp_phase, radial_warp, ..., axial_warp_h3, offset_GAA
  std::string unit;   ///< "in" or "deg"
  /// The starting value and the estimate, in `unit`.
  ///@{
  double start = 0.0, value = 0.0;
  ///@}
  std::optional<double> stddev;  ///< standard deviation, in `unit` (absent without a covariance)
};

/// One measured run's fit: its schedule, residual, offsets and the model at the estimate.
struct RunFit {
  std::string path;                         ///< the data file
  DataKind kind = DataKind::kIntervals;     ///< interval table or time history
  std::vector<std::string> columns;         ///< the fitted columns
  /// The spin schedule simulated, rev/min.
  ///@{
  double rpm_initial = 0.0, rpm_final = 0.0;
  ///@}
  double residual_rms = 0.0;                ///< raw residuals, data units
  std::vector<FittedParameter> offsets;     ///< per sensor, when fitted
  std::vector<std::vector<double>> fitted;  ///< [column][row], the model at the estimate
  std::vector<double> model_rpm;            ///< the model's RPM at each row
};

/// A warp fit's outcome.
struct WarpFitResult {
  std::vector<FittedParameter> parameters;  ///< the shared (warp) parameters
  std::vector<std::string> correlation_names;  ///< the free shared parameters, correlation's order
  Eigen::MatrixXd correlation;              ///< between the free shared parameters (k x k)
  bool covariance_ok = false;               ///< Ceres computed the covariance
  std::string covariance_note;              ///< why there is no covariance ("" when covariance_ok)
  double residual_rms = 0.0;                ///< normalized residuals (1 when the noise model is right)
  double residual_rms_raw = 0.0;            ///< raw residuals over all columns (in; A for CRBAR)
  int evaluations = 0;                      ///< nonlinear simulations run
  int iterations = 0;                       ///< Ceres iterations
  bool converged = false;                   ///< Ceres reports convergence
  std::string termination;                  ///< Ceres' termination message
  bool noise_estimated = false;             ///< sigma estimated from the residuals (no noise given)
  std::vector<std::pair<std::string, double>> noise;  ///< sigma per column (relative noise: "relative")
  std::vector<RunFit> runs;                 ///< per measured run, in the order given
  std::string linear_solver;                ///< Ceres' linear solver used
};

/// Throws DataError for data the fit cannot use (schedule mismatch, touchdown at the start).
WarpFitResult fit_warp(const SimulationCase& base, const std::vector<MeasuredRun>& runs, const WarpFitOptions& options);

/// Synthetic data: the simulated per-interval table or history with seeded Gaussian noise
/// of sigma = absolute + relative*|value| added to the gap columns (and current_sigma to
/// the current columns). Written in simulate's formats; returns the rows written.
struct SynthOptions {
  DataKind kind = DataKind::kIntervals;  ///< interval table or time history
  double noise = 0.0;           ///< in, gap columns
  double noise_relative = 0.0;  ///< fraction of |value|
  double noise_current = 0.0;   ///< A, current columns
  unsigned long seed = 1;       ///< the noise generator's seed
  long history_every = 1;       ///< a history row every this many samples
};
/// Noise within what measured data can hold (every value fit-warp reads is within +-1e6):
/// noise 0..1 in, noise_relative 0..10, noise_current 0..100 A, each finite; history_every >= 1.
bool IsValid(const SynthOptions& options, std::string* why);
/// Into `path` through a temporary file beside it, renamed into place when written; a failed
/// write throws DataError naming the file and the OS error and leaves the previous file.
int write_synthetic_data(const SimulationCase& c, const SynthOptions& o, const std::string& path);
/// Into an open stream (the caller owns and checks it). Throws std::invalid_argument for options
/// that are not valid (IsValid), DataError, after writing the rows up to it, if the run touches
/// down or diverges; never writes a value that is not finite.
int write_synthetic_data(const SimulationCase& c, const SynthOptions& o, std::FILE* out);

}  // namespace amcd::optimize
