/// \file
/// Linear models of the AMCD around its levitated operating point, by automatic
/// differentiation (ceres::Jet) of the same templated physics the simulator runs.
///
/// Coordinates are the listing's (ft, slug, lb, A, rad, s). The plant state is the
/// simulator's twelve: H1..H3, P1..P3, TH1..TH3, X1..X3. Inputs are the six currents
/// IAA..IRC (deviations from the operating currents); outputs the six sensor gaps
/// GAA, GAB, GAC, GRA, GRB, GRC. The warp is a disturbance: the operating point is the
/// rim's mean (unwarped) shape, and the warp enters through three inputs
///
///     d = (WAL*sin(2 TH3 + phase), WAL*cos(2 TH3 + phase), WR)      [ft]
///
/// so that the axial warp at a point with phase w is d0*cos(w) + d1*sin(w).
///
/// Models (each with the state names that go with its matrix):
///  - continuous open loop  x' = A x + B u + E d,  y = C x + D u + F d
///  - continuous closed loop with the ideal analog PD  u = -Kp y - Kd y'
///  - sampled: the plant discretized exactly with a zero-order hold over dt, and the
///    listing's PD law with its previous-sample difference: state (x, e_prev)
///  - simulation: the Jacobian of one step of the simulator itself (AB2 or RK4, with
///    substeps): state (x, e_prev) for RK4, (x, f_prev, e_prev) for AB2.
///
/// A case with controller blocks (c.controller_blocks): the three models carry the
/// blocks' states in place of e_prev, loop by loop (0..5 = axial A, B, C, radial A, B, C): for each
/// loop its path blocks' states in path order, then its zero_power set point if it has one.
/// Names GROUP.STATION.BLOCK.xI and GROUP.STATION.BLOCK.sp ("axial.A.pd.x0", "axial.B.zero_power.sp").
///  - simulation, sampled: the step's own coordinates (pd x0 = e_prev; pid x0 = e_prev, x1 = the
///    integral, A; filters their DF2T states; zero_power x0 = the set point, ft), except the
///    synchronous block's weights, taken in the rotating frame v = Rot(-n TH3) (w_c, w_s):
///    v0 = w . phi is the block's estimate, v1 its quadrature, and at a constant spin the step
///    is time invariant in v (v+ = Rot(-n OMG3 dt)(v + mu dt Rot(phase) e1 s)), not in w.
///  - sampled: the loops' discrete forms at dt (blocks::discrete_state_space; synchronous as
///    above), zero_power sp+ = sp + gain*dt*u, the loop's error e = y - sp; limits at u0.
///  - continuous: the loops' prototypes (blocks::continuous_state_space: pd no state, pid x0 the
///    integral, filters and synchronous their canonical forms), u = C c + D e + E e' with
///    e' = C x' - sp' (C B = 0), zero_power sp' = gain*u.
///
/// Scheduled blocks (n x rev notch, synchronous) are frozen at the operating point's spin rate.
/// Operating point with blocks: a loop with a zero_power block sits at its zero-power equilibrium
/// (current 0, set point = the gap where the magnets alone carry the station's weight); a loop
/// with an integral (pid, ki > 0) at zero error; any other at its starting DC gain in place of
/// KAA (as a run starts). The PID's supply headroom (the previous sample's currents) is held at u0.
#pragma once

#include <array>
#include "amcd/model/errors.hpp"
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "amcd/model/controller.hpp"
#include "amcd/model/parameters.hpp"
#include "amcd/model/state.hpp"

/// The linear analysis, library amcd::linearize. It holds the operating point, linear models by
/// automatic differentiation of the simulator's physics (continuous, sampled, the simulation's
/// own step), their modes, the station loops' frequency responses and margins, bearing
/// stiffnesses, Campbell sweeps and critical speeds, and the reports' JSON. Units: the
/// listing's (ft, slug, lb, A, rad, s); rpm in rev/min, frequencies in Hz.
namespace amcd::linearize {

/// No operating point for the case (no equilibrium) or gains the linear analysis cannot handle:
/// bad input.
class LinearizationError : public InputError {
 public:
  using InputError::InputError;
};

/// The controller's memory at rest at these gaps: previous errors equal to the present ones
/// (GAACP = GAA - SPA, .., GRAP = GRA), so the rate term is zero.
template <class T>
BasicControllerMemory<T> memory_at_rest(const ControllerParameters& k, const Gaps<T>& gaps) {
  BasicControllerMemory<T> memory;
  for (int st = 0; st < 3; ++st) {
    memory.previous_error[st] = gaps.axial[st] - k.set_point[st];
    memory.previous_error[3 + st] = gaps.radial[st];
  }
  return memory;
}

/// The listing's PD law (with its limits) at rest at these gaps (ft): the position term alone;
/// the six currents IAA..IRC, A. `sample_period` is DELT, s.
template <class T>
CurrentVector<T> currents_at_rest(const ControllerParameters& k, double sample_period, const Gaps<T>& gaps) {
  BasicControllerMemory<T> memory = memory_at_rest(k, gaps);
  return controller_sample(k, sample_period, gaps, memory).current;
}

/// The levitated operating point at a frozen spin rate.
struct OperatingPoint {
  double rpm = 0.0;                          ///< spin speed, rev/min
  double spin_rate = 0.0;                    ///< OMG3, rad/s
  std::array<double, 3> equilibrium_gap{};   ///< X30 per station from the listing's secant, ft
  StateVector<double> state{};               ///< x0 (H3 = INA3*OMG3, the rest at rest)
  CurrentVector<double> current{};           ///< u0: the PD law at rest, A
  StateVector<double> derivative{};          ///< f(x0, u0): zero except H3 (spin torque) and TH3 (OMG3)
  double max_force_residual = 0.0;           ///< max |F1|,|F2|,|F3 - WEIGHT|, lb
  double max_torque_residual = 0.0;          ///< max |T1|,|T2|, lb ft
  bool refined = false;                      ///< Newton polish of (X3, TH1, TH2) was needed
  int newton_iterations = 0;                 ///< Newton iterations of the polish (0 without)
  bool current_limits_active = false;        ///< a driver or the supply limit binds at u0
  // With controller blocks:
  std::array<double, 3> set_point{};         ///< with controller blocks: the axial loops' set points
                                             ///< in effect, ft (a zero_power block's, else the case's)
  CurrentVector<double> command{};           ///< with controller blocks: the loops' commands before
                                             ///< the limits, A
  std::vector<double> controller_state;      ///< with controller blocks: the blocks' states at rest,
                                             ///< in the sampled/simulation models' order (synchronous
                                             ///< in its rotating frame)
};

/// Residual tolerance for an equilibrium: |force| <= kEquilibriumTolerance * WEIGHT.
inline constexpr double kEquilibriumTolerance = 1e-9;

/// The listing's secant equilibrium per station (same numbers as the simulator) at `rpm`,
/// polished by Newton on (X3, TH1, TH2) when the stations' set points differ enough that the
/// secant's level-rim assumption leaves a residual. Throws LinearizationError if no equilibrium.
OperatingPoint operating_point(const SimulationCase& c, double rpm);

/// Which states a model has, by name, and which of them are the neutral spin states.
struct StateLayout {
  std::vector<std::string> names;    ///< every state's name, in the model's order (n)
  std::vector<std::string> units;    ///< per state (state_unit of the name for the plant's)
  std::vector<int> neutral;          ///< indices of the spin angle and spin rate (and their AB2 memory)
  std::vector<int> kept;             ///< indices of all others, in order
};

/// A closed loop with the controller blocks' states w = (x, controller states, set points):
///   w' (or w+) = F w + G u,   command = H w + J u,   closed by u = command,
/// u the six applied currents (A), J the derivative term's feedthrough (continuous, through a
/// zero-power set point's rate; zero for the sampled form, whose H includes the limits at u0).
/// Warp d (disturbance_names): w' += Fd d (continuous: the plant's E d and the controllers' error;
/// sampled: the controllers' rows only, the plant's held-warp integral is the caller's), and
/// command += Hd d + Hd_rate d'.
struct ControllerLoopForm {
  /// The loop's matrices as above: F (w x w), G (w x 6), H (6 x w), J (6 x 6), Fd (w x 3),
  /// Hd and Hd_rate (6 x 3); w = 12 plant states + the controller states + the set points.
  ///@{
  Eigen::MatrixXd F, G, H, J, Fd, Hd, Hd_rate;
  ///@}
};

/// Every linear model of a case at one spin rate, with its operating point and state layouts.
struct LinearModels {
  OperatingPoint point;  ///< the operating point the models are taken at
  bool controller_blocks = false;  ///< the case's controller blocks run in place of the listing's PD
  /// Blocks: per loop, the simulation state (index in `simulation`) through which a current added
  /// to the loop's command enters the step (its last pd/pid block's e_prev);
  /// -1 when the loop ends in another block (the simulation model then has no input).
  std::array<int, 6> simulation_command_state{-1, -1, -1, -1, -1, -1};
  std::array<double, 6> simulation_command_gain{};  ///< blocks: that block's kd/dt per loop, A/ft
  double dt = 0.0;                 ///< controller period, s
  Integrator integrator = Integrator::kAdamsBashforth2;  ///< the simulation model's integrator
  int substeps = 1;                ///< the simulation model's plant steps per controller sample
  /// Continuous open loop (12 states, 6 currents, 3 warp inputs, 6 gaps):
  /// x' = A x + B u + E d, y = C x + D u + F d; A 12x12, B 12x6, C 6x12, D 6x6, E 12x3, F 6x3.
  ///@{
  Eigen::MatrixXd A, B, C, D, E, F;
  ///@}
  /// Kp, Kd: 6x6 diagonal (KAA.., KRA..), A/ft, A s/ft (the listing's PD; empty with blocks).
  ///@{
  Eigen::MatrixXd position_gain, rate_gain;
  ///@}
  Eigen::MatrixXd A_closed;                  ///< A - B (Kp C + Kd C A), 12x12; blocks: F + G (I - J)^-1 H
  Eigen::MatrixXd sampled;                   ///< 18x18 transition of (x, e_prev); blocks: F + G H
  Eigen::MatrixXd simulation;                ///< 18x18 (RK4) or 30x30 (AB2); blocks: (x, [f_prev], blocks)
  /// Sampled-loop pieces: x+ = Ad x + Bd u (Ad 12x12, Bd 12x6), u = Ky y + Ke e_prev with
  /// Ky = control_gain_gap, Ke = control_gain_memory (6x6 each, A/ft; the listing's law, limits
  /// at u0; blocks: Ky, Ke empty, see sampled_loop).
  ///@{
  Eigen::MatrixXd Ad, Bd, control_gain_gap, control_gain_memory;
  ///@}
  /// Layouts of the continuous open loop, A_closed (the plant's continuous_layout without
  /// blocks), the sampled and the simulation models.
  ///@{
  StateLayout continuous_layout, closed_layout, sampled_layout, simulation_layout;
  ///@}
  /// With controller blocks: the loops in ControllerLoopForm (on closed_layout, sampled_layout).
  ///@{
  ControllerLoopForm continuous_loop, sampled_loop;
  ///@}
};

/// Jacobians of the plant at any (x, u), warp inputs at zero: x' = A x + B u + E d, y = C x + D u + F d.
struct PlantJacobians {
  /// A 12x12, B 12x6, C 6x12, D 6x6, E 12x3, F 6x3 (listing units).
  ///@{
  Eigen::MatrixXd A, B, C, D, E, F;
  ///@}
};
/// The plant's Jacobians at state x (listing units) and currents u (A), warp inputs at zero.
PlantJacobians plant_jacobians(const SimulationCase& c, const StateVector<double>& x, const CurrentVector<double>& u);

/// All models at the case's operating point and `rpm`, controller period c.run.time_step.
LinearModels linearize(const SimulationCase& c, double rpm);

/// Names of the plant states: H1, H2, H3, P1, P2, P3, TH1, TH2, TH3, X1, X2, X3.
const std::vector<std::string>& plant_state_names();
/// Names of the inputs: IAA, IAB, IAC, IRA, IRB, IRC.
const std::vector<std::string>& input_names();
/// Names of the outputs: GAA, GAB, GAC, GRA, GRB, GRC.
const std::vector<std::string>& output_names();
/// Names of the disturbances d: WAL_sin2, WAL_cos2, WR.
const std::vector<std::string>& disturbance_names();

/// The plant derivative at (x, u, d) in double: the function the Jacobians differentiate.
/// x the state (listing units), u the currents (A), d the warp inputs (ft).
StateVector<double> plant_derivative(const SimulationCase& c, const StateVector<double>& x,
                                     const CurrentVector<double>& u, const std::array<double, 3>& d);

/// One simulator step of the linearized-around map (warp off), in double, for finite differences:
/// z = (x, [f_prev,] e_prev) -> z+; with controller blocks z = (x, [f_prev,] the blocks' states)
/// in the simulation model's order (the PID's supply headroom from the operating currents).
Eigen::VectorXd simulation_step(const SimulationCase& c, const Eigen::VectorXd& z,
                                const CurrentVector<double>& previous_current = {});

/// The submatrix of M on `kept` rows and columns.
Eigen::MatrixXd reduce(const Eigen::MatrixXd& M, const std::vector<int>& kept);

/// The continuous and ZOH plant matrices on the non-neutral plant states (H3, TH3 left out).
struct ReducedPlant {
  /// LinearModels' A, A_closed, B, E, C, Ad, Bd on the 10 kept plant states: A, A_closed, Ad
  /// 10x10; B, Bd 10x6; E 10x3; C 6x10.
  ///@{
  Eigen::MatrixXd A, A_closed, B, E, C, Ad, Bd;
  ///@}
};
/// The plant matrices of `m` on its continuous layout's kept states.
ReducedPlant reduced_plant(const LinearModels& m);

enum class ModelKind;  // modes.hpp: kContinuous, kSampled, kSimulation

/// A linear model as MATLAB's `ss` takes it: x' = A x + B u (or x+ = A x + B u), y = C x + D u.
/// Units are the listing's (the JSON's): states per state_units, inputs in A, outputs in ft.
struct StateSpaceModel {
  std::string name;                       ///< "continuous", "sampled", "simulation"
  /// A n x n, B n x m, C p x n, D p x m (n states, m inputs, p outputs).
  ///@{
  Eigen::MatrixXd A, B, C, D;
  ///@}
  double sample_time = 0.0;               ///< s; 0 for the continuous model
  /// Names of the n states, m inputs and p outputs.
  ///@{
  std::vector<std::string> state_names, input_names, output_names;
  ///@}
  /// Units of the n states, m inputs and p outputs ("ft", "A", "slug*ft^2/s", ...).
  ///@{
  std::vector<std::string> state_units, input_units, output_units;
  ///@}
};

/// The unit of a state by its name (H1 "slug*ft^2/s", P1 "slug*ft/s", TH1 "rad", X1 "ft", GAA_prev
/// "ft", H1DT_prev "slug*ft^2/s^2", ...).
/// A controller block state's name ("axial.A.pid.x1"): its unit for the case's blocks (ft for
/// errors and set points, A after a pd/pid or for an integral, /s for a prototype's second state);
/// without the case's blocks: ft for .sp, else "ft or A".
std::string state_unit(const std::string& name);
/// The unit of a state by its name, a controller block state's for the case's blocks.
std::string state_unit(const std::string& name, const SimulationCase& c);

/// The plant, the six coil currents IAA..IRC (A, deviations from the operating currents) in,
/// the six gaps GAA..GRC (ft) out: continuous (A, B, C, D), or sampled with a zero-order hold
/// over dt (Ad, Bd, C, D; sample time dt). keep_neutral_states false: H3 and TH3 left out.
StateSpaceModel plant_model(const LinearModels& m, ModelKind kind, bool keep_neutral_states = true);

/// A closed loop, the input a current added to each controller command (A; held over the sample
/// in the discrete models), the six gaps out (ft):
///   continuous: A_closed, B, C, D (u = -Kp y - Kd y' + v);
///   sampled:    Phi, [Bd; 0], [C 0], 0 (state x, e_prev; u = Ky y + Ke e_prev + v);
///   simulation: the step's Jacobian Phi, and B = (dz+/de_prev) Ke^-1 (a change of e_prev by
///               Ke^-1 v moves the command by v and nothing else); B has no columns when Ke is
///               singular (a zero rate gain) or with controller blocks.
/// With controller blocks: continuous F + G (I - J)^-1 H, G (I - J)^-1; sampled F + G H, G.
StateSpaceModel closed_loop_model(const LinearModels& m, ModelKind kind, bool keep_neutral_states = true);

}  // namespace amcd::linearize
