// Modes of a linear model: eigenvalues (s; for discrete models z and s = ln z / dt),
// frequency, damping ratio, a label from the eigenvector, and tracking of mode identity
// from one spin rate to the next (an eigen-solver's ordering is not a mode identity).
//   frequency_hz = |Im s| / 2 pi,  natural_frequency_hz = |s| / 2 pi,  damping = -Re s / |s|
// Labels: "axial translation" (X3, P3), "tilt nutation" / "tilt precession" (TH1, TH2, H1,
// H2; forward / backward whirl relative to the spin), "radial" (X1, X2, P1, P2), and for the
// discrete models' memory states "controller memory" (previous errors) and "integrator
// memory" (AB2's previous derivative).
// Whirl (tilt: TH1, TH2; radial: X1, X2): with the components x = Re(a e^{st}), y = Re(b e^{st}),
//   whirl_ratio = -2 Im(conj(a) b) sign(Im s) / (|a|^2 + |b|^2)
// +1 a circular orbit turning with the spin (+Z, forward), -1 against it (backward), 0 a
// straight line; axial, memory and real modes have no whirl.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "amcd/linearize/linear_model.hpp"

namespace amcd::linearize {

enum class ModelKind { kContinuous, kSampled, kSimulation };
inline constexpr ModelKind kAllModels[3] = {ModelKind::kContinuous, ModelKind::kSampled, ModelKind::kSimulation};
const char* model_name(ModelKind kind);  // "continuous", "sampled", "simulation"

/// A model's reduced matrix (neutral spin states left out) and what its states are.
struct ModelMatrix {
  ModelKind kind = ModelKind::kContinuous;
  bool discrete = false;
  double dt = 0.0;
  Eigen::MatrixXd matrix;           // on the kept states
  std::vector<std::string> names;   // kept state names
  std::vector<std::string> units;   // their units ("A", "ft", ...; empty when not known)
};
ModelMatrix model_matrix(const LinearModels& m, ModelKind kind);

enum class Whirl { kNone, kForward, kBackward };
const char* whirl_name(Whirl whirl);  // "none", "forward", "backward"

struct Mode {
  std::complex<double> s;          // 1/s
  std::complex<double> z;          // discrete models only
  double frequency_hz = 0.0;
  double natural_frequency_hz = 0.0;
  double damping_ratio = 1.0;
  std::string label;
  bool unstable = false;
  Whirl whirl = Whirl::kNone;
  double whirl_ratio = 0.0;        // -1 (circular backward) .. +1 (circular forward); see above
  int id = -1;                     // tracked identity (index into the first rpm's modes)
  Eigen::VectorXcd shape;          // unit eigenvector in scaled states (ft, ft/s)
};

/// Stability thresholds: Re s > kContinuousTolerance (1/s), |z| > 1 + kDiscreteTolerance.
inline constexpr double kContinuousTolerance = 1e-9;
inline constexpr double kDiscreteTolerance = 1e-12;

struct ModalAnalysis {
  std::vector<Mode> modes;
  double growth = 0.0;   // max Re s (continuous) or max |z| (discrete)
  bool unstable = false;
};

/// Eigen-analysis of a model matrix; rim radius, mass and inertia scale the eigenvectors.
ModalAnalysis analyse(const ModelMatrix& m, const SimulationCase& c);

/// Only the stability figure (no eigenvectors): max Re s or max |z|.
double growth_of(const ModelMatrix& m, const SimulationCase& c);

/// Assigns `current` modes the ids of the `previous` ones they continue (min-cost matching
/// on eigenvalue distance and eigenvector correlation); the first call numbers them.
void track(const std::vector<Mode>& previous, std::vector<Mode>& current, bool discrete);

/// Minimum-cost perfect assignment (Hungarian method) of a square cost matrix: row i -> result[i].
std::vector<int> assign(const Eigen::MatrixXd& cost);

}  // namespace amcd::linearize
