/// \file
/// Modes of a linear model: eigenvalues (s; for discrete models z and s = ln z / dt),
/// frequency, damping ratio, a label from the eigenvector, and tracking of mode identity
/// from one spin rate to the next (an eigen-solver's ordering is not a mode identity).
///
///     frequency_hz = |Im s| / 2 pi,  natural_frequency_hz = |s| / 2 pi,  damping = -Re s / |s|
///
/// Labels: "axial translation" (X3, P3), "tilt nutation" / "tilt precession" (TH1, TH2, H1,
/// H2; forward / backward whirl relative to the spin), "radial" (X1, X2, P1, P2), and for the
/// discrete models' memory states "controller memory" (previous errors) and "integrator
/// memory" (AB2's previous derivative).
/// Whirl (tilt: TH1, TH2; radial: X1, X2): with the components x = Re(a e^{st}), y = Re(b e^{st}),
///
///     whirl_ratio = -2 Im(conj(a) b) sign(Im s) / (|a|^2 + |b|^2)
///
/// +1 a circular orbit turning with the spin (+Z, forward), -1 against it (backward), 0 a
/// straight line; axial, memory and real modes have no whirl.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "amcd/linearize/linear_model.hpp"

namespace amcd::linearize {

/// The three linear models of a case (their order in every per-model array: kAllModels).
enum class ModelKind {
  kContinuous,  ///< continuous plant with the ideal analog PD (A_closed)
  kSampled,     ///< ZOH plant with the listing's discrete PD (the hardware's loop)
  kSimulation   ///< the Jacobian of the simulator's own step (its integrator included)
};
/// The three models in their array order: continuous, sampled, simulation.
inline constexpr ModelKind kAllModels[3] = {ModelKind::kContinuous, ModelKind::kSampled, ModelKind::kSimulation};
/// "continuous", "sampled", "simulation".
const char* model_name(ModelKind kind);

/// A model's reduced matrix (neutral spin states left out) and what its states are.
struct ModelMatrix {
  ModelKind kind = ModelKind::kContinuous;  ///< which model
  bool discrete = false;            ///< sampled or simulation: a transition matrix (z), else s
  double dt = 0.0;                  ///< controller period, s
  Eigen::MatrixXd matrix;           ///< on the kept states, n x n
  std::vector<std::string> names;   ///< kept state names (n)
  std::vector<std::string> units;   ///< their units ("A", "ft", ...; empty when not known)
};
/// The model's matrix (A_closed, sampled or simulation) on its layout's kept states.
ModelMatrix model_matrix(const LinearModels& m, ModelKind kind);

/// The sense of a mode's whirl relative to the spin.
enum class Whirl {
  kNone,     ///< no whirl: axial, memory or real modes
  kForward,  ///< turning with the spin (+Z)
  kBackward  ///< turning against the spin
};
/// "none", "forward", "backward".
const char* whirl_name(Whirl whirl);

/// One mode (eigenvalue and eigenvector) of a model, with its figures and label.
struct Mode {
  std::complex<double> s;          ///< eigenvalue, 1/s (discrete models: ln z / dt)
  std::complex<double> z;          ///< eigenvalue of the transition matrix, discrete models only
  double frequency_hz = 0.0;       ///< |Im s| / 2 pi, Hz
  double natural_frequency_hz = 0.0;  ///< |s| / 2 pi, Hz
  double damping_ratio = 1.0;      ///< -Re s / |s|
  std::string label;               ///< "axial translation", "tilt nutation", ... (see above)
  bool unstable = false;           ///< beyond the stability threshold (kContinuousTolerance, kDiscreteTolerance)
  Whirl whirl = Whirl::kNone;      ///< the sign of whirl_ratio, for tilt and radial modes
  double whirl_ratio = 0.0;        ///< -1 (circular backward) .. +1 (circular forward); see above
  int id = -1;                     ///< tracked identity (index into the first rpm's modes)
  Eigen::VectorXcd shape;          ///< unit eigenvector in scaled states (ft, ft/s)
};

/// Stability thresholds: Re s > kContinuousTolerance (1/s), |z| > 1 + kDiscreteTolerance.
inline constexpr double kContinuousTolerance = 1e-9;
inline constexpr double kDiscreteTolerance = 1e-12;  ///< see kContinuousTolerance

/// The modes of one model and its stability.
struct ModalAnalysis {
  std::vector<Mode> modes;  ///< every eigenvalue's mode (one per kept state)
  double growth = 0.0;   ///< max Re s (continuous) or max |z| (discrete)
  bool unstable = false; ///< some mode is unstable
};

/// Eigen-analysis of a model matrix; rim radius, mass and inertia scale the eigenvectors.
ModalAnalysis analyse(const ModelMatrix& m, const SimulationCase& c);

/// Only the stability figure (no eigenvectors): max Re s or max |z|.
double growth_of(const ModelMatrix& m, const SimulationCase& c);

/// The model without the states the loop cannot move: the controller states that no rim state
/// drives, directly or through other states (the transitive closure of the nonzero entries of
/// their rows holds none of H1..X3), such as a synchronous block's weights held below its
/// min_frequency, or turning there without adapting. Nothing outside such a set drives it, so the
/// matrix is block triangular and the other eigenvalues are exactly those of the matrix without
/// it; the set's own (z = 1, |z| = 1) are the controller's free motion, no mode of the loop.
/// `held` (if given) receives the removed names, `held_growth` (if given) the set's own growth
/// (max |z| or max Re s; -infinity when none is removed).
ModelMatrix moving_states(const ModelMatrix& m, std::vector<std::string>* held = nullptr,
                          double* held_growth = nullptr);

/// Assigns `current` modes the ids of the `previous` ones they continue (min-cost matching
/// on eigenvalue distance and eigenvector correlation); the first call numbers them.
void track(const std::vector<Mode>& previous, std::vector<Mode>& current, bool discrete);

/// Minimum-cost perfect assignment (Hungarian method) of a square cost matrix: row i -> result[i].
std::vector<int> assign(const Eigen::MatrixXd& cost);

}  // namespace amcd::linearize
