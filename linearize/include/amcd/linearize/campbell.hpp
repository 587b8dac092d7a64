// Eigenvalues versus spin rate (a Campbell diagram) for the three models, with mode
// tracking, the first unstable rpm of each model, and the warp transmissibility.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "amcd/linearize/frequency.hpp"
#include "amcd/linearize/modes.hpp"

namespace amcd::linearize {

struct CampbellOptions {
  double rpm_min = 0.0, rpm_max = 3000.0, rpm_step = 5.0;
  int threads = 0;           // 0: all hardware threads
  bool refine = true;        // bisect each model's boundary between sweep points
  bool transmissibility = true;
  bool keep_points = true;   // false: points go only to the callback (long sweeps stay small)
};

struct CampbellPoint {
  double rpm = 0.0;
  std::array<ModalAnalysis, 3> models;  // continuous, sampled, simulation
  Transmissibility transmissibility;
};

struct CampbellResult {
  CampbellOptions options;      // as run
  double time_step = 0.0;       // controller period dt, s
  Integrator integrator = Integrator::kAdamsBashforth2;
  int substeps = 1;
  double seconds = 0.0;         // wall time of the sweep
  std::vector<double> rpms;
  std::vector<CampbellPoint> points;
  std::array<std::optional<double>, 3> first_unstable_rpm;  // first sweep rpm with an unstable mode
  std::array<std::optional<double>, 3> boundary_rpm;        // refined crossing (stable -> unstable)
  std::array<std::string, 3> first_unstable_mode;           // label of the mode that crossed
  std::array<double, 3> first_unstable_frequency_hz{};
  /// The simulation and the sampled loop disagree on the first unstable rpm: the integrator's doing.
  bool integration_artifact() const { return first_unstable_rpm[1] != first_unstable_rpm[2]; }
};

/// False with `why` naming the bad field (rpm_min, rpm_max, rpm_step, threads) and its range.
bool IsValid(const CampbellOptions& options, std::string* why);

/// The rpm grid rpm_min, rpm_min + step, ... up to rpm_max (inclusive within 1e-9 step).
std::vector<double> rpm_grid(const CampbellOptions& o);

/// Runs the sweep: blocks of points in parallel, then tracked in rpm order and handed to
/// `on_point` (if given) as they are finished. Throws std::invalid_argument for bad options
/// (see IsValid in report.hpp), otherwise like linearize().
CampbellResult campbell(const SimulationCase& c, const CampbellOptions& o,
                        const std::function<void(const CampbellPoint&)>& on_point = {});

/// The rpm in (stable_rpm, unstable_rpm] at which `kind` loses stability, by bisection.
double refine_boundary(const SimulationCase& c, ModelKind kind, double stable_rpm, double unstable_rpm,
                       double tolerance_rpm = 1e-4);

}  // namespace amcd::linearize
