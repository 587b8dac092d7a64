/// \file
/// Controller blocks beyond the listing's PD: discrete SISO blocks run at the
/// controller's sample period dt, composed in series/parallel into one loop per station.
///
/// Signals (the listing's units): a loop's input is the station's error e = gap - set point, ft
/// (radial: the radial gap, ft); its output is the coil-current command, A. Filters pass their
/// input's unit through (gain 1 at DC unless stated).
///
///     pd          u = -kp*e - kd*(e - e_prev)/dt                      (the listing, bit for bit)
///     pid         pd + x_i, x_i += -ki*dt*e (backward Euler), anti-windup at [u_min, u_max]
///     lead_lag    C(s) = gain*(1 + s/wz)/(1 + s/wp)                    Tustin, prewarped at sqrt(wz*wp)
///     low_pass    C(s) = wc/(s + wc)  or  wc^2/(s^2 + 2*zeta*wc*s + wc^2)  prewarped at wc
///     notch       C(s) = (s^2 + 2*zz*w0*s + w0^2)/(s^2 + 2*zp*w0*s + w0^2), zp = width/(2*f0),
///                 zz = zp*10^(-depth/20); prewarped at w0; w0 fixed or n*spin (scheduled)
///     synchronous n x rev adaptive feedforward (LMS on the regressor cos(n*TH3), sin(n*TH3),
///                 Herzog et al. 1996 generalized notch); see SynchronousParameters
///     zero_power  outer loop: set point += gain*dt*i (the station's coil current), clamped to a range
///
/// Tustin with prewarping at w: s = K*(z - 1)/(z + 1), K = w/tan(w*dt/2); the discrete response
/// at frequency f equals the prototype's at f_a = K*tan(pi*f*dt)/(2*pi) (exactly at f = w/2pi).
///
/// Every block is templated on the scalar T (double, ceres::Jet, a SIMD pack). Branches go through
/// select/clamp below: a SIMD pack supplies its own select(mask, a, b) found by argument-dependent
/// lookup, so one source serves all three.
/// Each block's state is a `BlockState<T>` (two numbers; the meaning is stated per block) and each
/// block has a state-space form in those very state coordinates (discrete_state_space), and the
/// state-space of its continuous prototype (continuous_state_space), so the linearization can
/// include the controller's states.
#pragma once

#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "amcd/model/geometry.hpp"  // kStations
#include "amcd/model/pack.hpp"   // sin_cos
#include "amcd/model/state.hpp"  // AMCD_PHYSICS

/// The controller blocks: pd, pid, lead_lag, low_pass, notch, synchronous, zero_power. It holds
/// their parameters, validation, discretization at the sample period, one-sample steps templated on
/// the scalar, and their discrete and continuous state-space forms.
namespace amcd::blocks {

inline constexpr double kPi = 3.14159265358979323846;  ///< pi, as a literal

// ---------------------------------------------------------------------------------------------
// Scalar helpers: the only branches the blocks take.
// ---------------------------------------------------------------------------------------------

/// a where `condition`, else b. A SIMD pack overloads it with its mask type (found by ADL).
template <class T>
AMCD_PHYSICS T select(bool condition, const T& a, const T& b) {
  return condition ? a : b;
}

/// x limited to [lo, hi] (lo <= hi); NaN passes through as NaN.
template <class T>
AMCD_PHYSICS T clamp(const T& x, const T& lo, const T& hi) {
  return select(x < lo, lo, select(hi < x, hi, x));
}

/// The larger of a and b (b when a < b, else a).
template <class T>
AMCD_PHYSICS T max_of(const T& a, const T& b) {
  return select(a < b, b, a);
}

// ---------------------------------------------------------------------------------------------
// Parameters (immutable; plain structs; units in comments, internal = the listing's units)
// ---------------------------------------------------------------------------------------------

/// The listing's discrete PD: u = -kp*e - kd*(e - e_prev)/dt.
struct PdParameters {
  double kp = 5.965e3;  ///< position gain (KAA/KRA), A/ft
  double kd = 2.02e1;   ///< rate gain (KAR/KRR), A*s/ft
};

/// How a PID keeps its integral from winding up at the output limits.
enum class AntiWindup {
  kClamping,         ///< conditional integration: the integral holds while the output is at a limit
                     ///< and the error would drive it further out
  kBackCalculation,  ///< x_i += dt/tracking_time*(u_sat - u): the integral tracks the limited output
};

/// PD plus an integral: u = -kp*e - kd*(e - e_prev)/dt + x_i,  x_i <- x_i - ki*dt*e.
/// The output is limited to the range the caller passes (driver limits PILIM/NILIM, narrowed by
/// the supply's headroom); the integral does not wind up beyond it.
struct PidParameters {
  double kp = 5.965e3;           ///< position gain, A/ft
  double ki = 0.0;               ///< integral gain, A/(ft*s)
  double kd = 2.02e1;            ///< rate gain, A*s/ft
  AntiWindup anti_windup = AntiWindup::kClamping;  ///< clamping or back-calculation
  double tracking_time = 0.01;   ///< back-calculation time constant T_t, s (> 0)
};

/// C(s) = gain*(1 + s/(2*pi*zero))/(1 + s/(2*pi*pole)); lead when zero < pole.
struct LeadLagParameters {
  double zero = 10.0;   ///< zero frequency, Hz (nonzero; negative: right-half-plane zero)
  double pole = 100.0;  ///< pole frequency, Hz (> 0, else unstable)
  double gain = 1.0;    ///< DC gain, output per input
};

/// Where a notch's centre sits.
enum class NotchCentre {
  kFixed,         ///< centre = frequency, Hz
  kSpinHarmonic,  ///< centre = harmonic * spin rate (the measured speed input), scheduled every sample
};

/// Notch of the given depth at the centre and -3 dB width (of its pole pair).
struct NotchParameters {
  NotchCentre centre = NotchCentre::kFixed;  ///< fixed, or n x rev (scheduled with the spin)
  double frequency = 50.0;      ///< fixed centre f0, Hz (0 < f0 < Nyquist)
  double harmonic = 2.0;        ///< n of an n x rev centre, per revolution (> 0)
  double min_frequency = 1.0;   ///< an n x rev centre is held at or above this, Hz (> 0)
  double width = 5.0;           ///< bandwidth of the pole pair, Hz (> 0): zp = width/(2*f0)
  double depth = 40.0;          ///< attenuation at the centre, dB (> 0; inf: a full notch)
};

/// Low pass of order 1 or 2 at the corner frequency, unit DC gain.
struct LowPassParameters {
  double frequency = 200.0;  ///< corner, Hz (0 < f < Nyquist)
  int order = 2;             ///< 1 or 2
  double damping = 0.7071067811865476;  ///< zeta of order 2 (> 0)
};

/// What a synchronous block nulls.
enum class SynchronousTarget {
  kGapError,  ///< adaptive feedforward: adds y = w . phi to the command (A) and adapts w to null the
              ///< n x rev part of the error e (the rim follows the warp; costs n x rev current)
  kCurrent,   ///< generalized notch on the sensor path: y = e - w . phi feeds the controller, w
              ///< adapts to null the n x rev part of y, so the command carries no n x rev current
              ///< (the rim spins about its own axis; the gap keeps the warp's n x rev)
};

/// n x rev compensation with the regressor phi = (cos(n*TH3), sin(n*TH3)) and weights w = (w_c, w_s):
///   w <- w + gain*dt*R(phase)*s*phi,  R = [[cos, -sin], [sin, cos]],
/// s = e (kGapError) or y (kCurrent); each weight clamped to +-max_amplitude.
/// At a constant spin it is exactly the LTI filter
///   H(z) = gain*dt*(cos(a - phase)*z^-1 - cos(phase)*z^-2)/(1 - 2*cos(a)*z^-1 + z^-2), a = n*Omega*dt,
/// prototype H(s) = gain*(s*cos(phase) + w*sin(phase))/(s^2 + w^2), w = n*Omega: kGapError is y = H e,
/// kCurrent is y = e/(1 + H) (Herzog's generalized notch).
/// Convergence (averaging, small gain): with G(j n Omega) the closed loop from this block's output to
/// its adaptation signal s, the weights converge iff cos(phase + arg G) < 0 (kGapError; for
/// the PD loop below its crossover G ~ -1/kp, so phase = 0 converges), i.e. choose
/// phase = 180 deg - arg G(j n Omega); the time constant of convergence is about 2/(gain*|G|).
struct SynchronousParameters {
  SynchronousTarget target = SynchronousTarget::kGapError;  ///< feedforward (gap error) or notch (current)
  double harmonic = 2.0;          ///< n per revolution (2 axial warp, 3 radial warp), a whole number > 0
  double gain = 1.0e4;            ///< adaptation gain mu: A/(ft*s) for kGapError, 1/s for kCurrent (>= 0)
  double phase = 0.0;             ///< adaptation phase advance at 0 Hz, rad
  double phase_slope = 0.0;       ///< phase schedule: phase + phase_slope*f_n, rad/Hz (f_n = n x rev, Hz)
  double min_frequency = 2.0;     ///< the weights adapt only while f_n >= this, Hz (>= 0): below it the
                                  ///< regressor is nearly constant and would integrate the loop's DC error
  double max_amplitude = 5.0;     ///< bound on each weight: A (kGapError) or ft (kCurrent), > 0
  /// The phase advance at this spin rate (rad/s), rad.
  double phase_at(double spin_rate) const {
    return phase + phase_slope * harmonic * std::abs(spin_rate) / (2.0 * 3.14159265358979323846);
  }
  /// Whether the weights adapt at this spin rate (rad/s).
  bool adapts_at(double spin_rate) const {
    return harmonic * std::abs(spin_rate) / (2.0 * 3.14159265358979323846) >= min_frequency;
  }
};

/// Outer loop that drives the station's mean coil current to zero by moving its set point:
///   sp <- clamp(sp + gain*dt*i, set_point_min, set_point_max),  i = the held coil current, A.
/// A positive current means the magnets alone pull too little at this gap: the set point (the gap)
/// grows. Stability, at rest, one station of effective mass m = M/3 (heave and, for this thin rim
/// with I1 = M*r^2/2, tilt alike), magnet stiffness kg = dF/dg > 0 (the permanent magnets'
/// negative stiffness: force along the displacement), current gain ki = dF/di, the PD (kp, kd)
/// taken as analog and, as the simulator's PD does, acting on the error e = g - sp, so its rate
/// term also sees the set point move: i = -(kp + kd*s)*(g - sp), sp = gain*i/s. The characteristic
/// polynomial
///   m*(1 - kd*gain)*s^3 + (ki*kd - m*kp*gain)*s^2 + (ki*kp - kg*(1 - kd*gain))*s + kg*kp*gain = 0
/// is Hurwitz (Routh; the gain^2 terms of a2*a1 - a3*a0 cancel) iff  ki*kp > kg  (the PD loop
/// alone is stable), gain < 1/kd, gain < ki*kd/(m*kp), and
///   0 < gain < kd*(ki*kp - kg)/(m*kp^2 - kg*kd^2)        (zero_power_gain_limit: the least of the three)
/// Take kg and ki at the zero-power gap (0.0465 in for the listing's magnets: 532 lb/in, 3.69 lb/A,
/// a limit of 0.242 in/(A*s)), not at the PD's set point. It is one station's bound: on the full
/// rim at rest the continuous loop turns at it (the tilt pair), but the sampled loop at dt = 0.5 ms
/// turns near 0.81 of it and the simulator's AB2 step near 0.89 (tests/linearize,
/// ZeroPowerLimitsOfTheFullRimAtRest): keep well below it; `amcd linearize` checks the discrete loop.
/// With kg = 0 (no permanent-magnet bias) the constant term vanishes: the set point drifts and no
/// zero-power gap exists, so a zero_power block needs bias_current > 0.
/// The slow pole is s ~ -gain*kg*kp/(ki*kp - kg); keep it a decade below the PD loop's.
struct ZeroPowerParameters {
  double gain = 1.0e-3;                 ///< ft/(A*s), > 0
  double set_point_min = 0.0;           ///< lower bound of the set point, ft
  double set_point_max = 0.1 / 12.0;    ///< upper bound of the set point, ft (inside +-nominal gap)
};

/// The largest stable zero_power gain (ft/(A*s)) of the analog condition above; 0 when the PD loop
/// is unstable (ki*kp <= kg) or kg <= 0. m slug, kg lb/ft, ki lb/A, kp A/ft, kd A*s/ft.
double zero_power_gain_limit(double mass, double magnet_stiffness, double current_gain, double kp, double kd);

// ---------------------------------------------------------------------------------------------
// Block descriptions, validation
// ---------------------------------------------------------------------------------------------

/// The kinds of block, named in case files "pd", "pid", "lead_lag", "notch", "low_pass",
/// "synchronous", "zero_power" (PdParameters .. ZeroPowerParameters).
enum class BlockKind {
  kPd,           ///< "pd": the listing's discrete PD (PdParameters)
  kPid,          ///< "pid": PD plus an integral with anti-windup (PidParameters)
  kLeadLag,      ///< "lead_lag": first-order lead or lag (LeadLagParameters)
  kNotch,        ///< "notch": fixed or n x rev notch (NotchParameters)
  kLowPass,      ///< "low_pass": first- or second-order low pass (LowPassParameters)
  kSynchronous,  ///< "synchronous": n x rev adaptive compensation (SynchronousParameters)
  kZeroPower     ///< "zero_power": the outer set-point loop (ZeroPowerParameters)
};

/// "pd", "pid", "lead_lag", "notch", "low_pass", "synchronous", "zero_power".
const char* block_kind_name(BlockKind kind);
/// The kind named so (block_kind_name's words), or nullopt.
std::optional<BlockKind> block_kind_from_name(const std::string& name);

/// A field of a block scheduled with the measured speed: (rpm, value) points in rising rpm, the
/// value (file units) interpolated linearly at |OMG3| in rpm and held at the end values outside.
struct FieldSchedule {
  std::string field;  ///< the field's by-name key ("kp", "frequency", ...)
  std::vector<std::array<double, 2>> points;  ///< (rpm, value in file units), rpm strictly rising
  /// The value at `rpm` (linear between points, the end values beyond them).
  double at(double rpm) const;
};

inline constexpr int kMaxSchedules = 4;        ///< most scheduled fields of one block
inline constexpr int kMaxSchedulePoints = 16;  ///< most points of one schedule

/// One block of a loop: its kind, its parameters (only the kind's own struct is used) and how it
/// joins the loop.
struct BlockDescription {
  BlockKind kind = BlockKind::kPd;  ///< which block; only its own parameters below are used
  std::string name;       ///< by-name prefix ("notch", "notch2"); empty: the kind's name
  bool parallel = false;  ///< summed with the previous block (same input) instead of following it
  PdParameters pd;                    ///< kind kPd
  PidParameters pid;                  ///< kind kPid
  LeadLagParameters lead_lag;         ///< kind kLeadLag
  NotchParameters notch;              ///< kind kNotch
  LowPassParameters low_pass;         ///< kind kLowPass
  SynchronousParameters synchronous;  ///< kind kSynchronous
  ZeroPowerParameters zero_power;     ///< kind kZeroPower
  /// A pd/pid gain left out of the table follows the case's KAA/KAR (axial) or KRA/KRR (radial),
  /// whatever sets them later (an option, a grid, a tuning); setting the field by name fixes it.
  /// kp_from_case: kp follows KAA/KRA.
  bool kp_from_case = false;
  bool kd_from_case = false;  ///< kd follows KAR/KRR (as kp_from_case)
  /// Fields scheduled with the speed (at most kMaxSchedules). The field's own value is the
  /// schedule's at the run's rpm_initial (the value a run starts at rest with).
  std::vector<FieldSchedule> schedules;
  /// The block's name in messages and by-name fields: `name`, or the kind's name when empty.
  std::string display_name() const { return name.empty() ? block_kind_name(kind) : name; }
};

/// What validation needs to know of the run.
struct BlockCheckContext {
  double sample_period = 0.0005;  ///< dt, s
  double max_spin_rate = 0.0;     ///< the fastest spin of the run, rev/s (n x rev centres must stay below Nyquist)
};

/// Checks one block: ranges, a notch or corner above Nyquist, a discrete pole outside the unit
/// circle ("unstable filter"). `why` names the field (e.g. "notch.frequency") and the valid range.
bool IsValid(const BlockDescription& block, const BlockCheckContext& context, std::string* why);

/// A loop's blocks in signal order from the error to the command. A zero_power block, if any,
/// is the loop's outer set-point loop, not on that path (at most one, axial loops only). The path
/// needs a pd or pid block (the gain from ft to A); names must differ within a loop.
struct LoopDescription {
  std::vector<BlockDescription> blocks;  ///< in signal order, zero_power anywhere
  /// Checks every block (blocks::IsValid) and the loop: distinct names, a pd or pid block, at
  /// most kMaxBlocksPerLoop path blocks and one zero_power; false with `why` otherwise.
  bool IsValid(const BlockCheckContext& context, std::string* why) const;
};

inline constexpr int kMaxBlocksPerLoop = 8;  ///< most blocks on a loop's path (zero_power not counted)
inline constexpr int kLoops = 6;  ///< loops: axial A, B, C, radial A, B, C (CurrentIndex order)

/// The gyroscopic cross feedback of the modal tilts (q_x = RM*TH1, q_y = RM*TH2, ft), at the
/// measured spin OMG3 (rad/s), the rates by backward difference over dt:
///   u_x += gain*sign*OMG3*dq_y/dt,   u_y -= gain*sign*OMG3*dq_x/dt      (A)
/// sign = +1 adds the torques T1 = +Ip*OMG3*dTH2/dt, T2 = -Ip*OMG3*dTH1/dt that cancel the rim's
/// gyroscopic terms (dynamics.hpp: H1DT = T1 - OMG2*H3, H2DT = T2 + OMG1*H3) at
/// gain = Ip/(beta*RM), beta = dT1/du_x (lb*ft/A per modal ampere).
struct CrossFeedbackParameters {
  double gain = 0.0;  ///< A*s^2/ft: A per (ft/s of tilt rate at the rim) per (rad/s of spin), >= 0
  double sign = 1.0;  ///< +1 (cancels the gyroscopic coupling) or -1 (adds to it)
};

/// The modal coordinates of the axial loops, from the station errors e_A, e_B, e_C (ft) with the
/// sensors' direction cosines (a_s, b_s) of geometry.hpp (e_s = q_t + a_s*q_x + b_s*q_y):
///   q_t = (e_A + e_B + e_C)/3 (X3),  q_x = (e_A - e_B)/sqrt(3) (RM*TH1),  q_y = (2 e_C - e_A - e_B)/3 (RM*TH2)
/// (initial_state's inverse), and the modal commands u (A) back to the currents i_s = u_t + a_s*u_x + b_s*u_y,
/// so identical chains on every mode give the station controller (M C M^-1 = C).
inline constexpr int kModes = 3;  ///< modal chains: translation, tilt_x, tilt_y
/// "translation", "tilt_x", "tilt_y".
inline const char* mode_name(int mode) {
  return mode == 0 ? "translation" : mode == 1 ? "tilt_x" : "tilt_y";
}

/// The six station loops, in CurrentIndex order (IAA, IAB, IAC, IRA, IRB, IRC).
struct ControllerDescription {
  std::array<LoopDescription, kLoops> loops;  ///< axial A, B, C, radial A, B, C
  /// loops[0..2] are the modal chains translation, tilt_x, tilt_y (not stations A, B, C).
  bool axial_modal = false;
  /// The modal tilts' cross feedback (axial_modal only).
  std::optional<CrossFeedbackParameters> cross_feedback;
  /// Whether the three modal chains are the same blocks with the same fields: then the modal
  /// controller is the station controller (M C M^-1 = C) and runs per station, bit for bit.
  bool modes_identical() const;
  /// Whether loops[0..2] run on modal coordinates (axial_modal and not modes_identical()).
  bool runs_modal() const { return axial_modal && !modes_identical(); }
  /// A copy with every schedule evaluated at `rpm` and removed (the linear models' controller).
  ControllerDescription at_speed(double rpm) const;
  /// The loop's by-name prefix: "axial.A", "radial.C", or "axial.modal.tilt_x" (modal chains).
  std::string loop_name(int loop) const;

  /// The listing's PD on every loop (axial kp, kd; radial kp, kd), its gains following the case's.
  static ControllerDescription listing(double axial_kp, double axial_kd, double radial_kp, double radial_kd);

  /// Sets the pd/pid gains that follow the case (kp_from_case, kd_from_case) to the case's
  /// KAA, KAR (axial loops) and KRA, KRR (radial loops), A/ft and A*s/ft.
  void follow_case_gains(double axial_kp, double axial_kd, double radial_kp, double radial_kd);

  /// Checks every loop (LoopDescription::IsValid; `why` prefixed with "axial.A." etc.) and that
  /// no radial loop has a zero_power block.
  bool IsValid(const BlockCheckContext& context, std::string* why) const;

  /// Design-variable names, in file units (see docs/guide/controller-blocks.md):
  ///   GROUP.BLOCK.FIELD (every loop of the group), GROUP.STATION.BLOCK.FIELD (one loop),
  /// (a pd/pid gain also by the listing's symbol: axial kaa = kp, kar = kd; radial kra, krr),
  /// GROUP = axial|radial, STATION = A|B|C, BLOCK = the block's name, FIELD per kind, such as
  /// "axial.notch.frequency", "radial.pid.ki", "axial.B.zero_power.gain".
  std::vector<std::string> parameter_names() const;
  /// Modal chains: GROUP.modal.MODE.BLOCK.FIELD (MODE translation|tilt_x|tilt_y) and
  /// axial.modal.cross_feedback.gain|sign.
  /// The value (of loop A of the group for a group name); nullopt for an unknown name.
  std::optional<double> get(const std::string& name) const;
  /// The unit of a field by name ("Hz", "A/ft", "" for a number without one); nullopt if no block has it.
  std::optional<std::string> unit(const std::string& name) const;
  /// Sets it (every loop of the group holding that block); false with `why` for an unknown name.
  /// Ranges are checked by IsValid afterwards.
  bool set(const std::string& name, double value, std::string* why);
};

/// A field of a block reachable by name, in file units (inches for set points and lengths,
/// degrees for phases, the listing's units otherwise).
struct BlockField {
  const char* name;  ///< "kp", "frequency", ...
  const char* unit;  ///< "A/ft", "Hz", ...
  double (*get)(const BlockDescription&);  ///< the field's value in a block, file units
  void (*set)(BlockDescription&, double);  ///< sets the field in a block, file units (unchecked)
};
/// The by-name fields of a kind (integer fields such as low_pass.order excluded).
const std::vector<BlockField>& block_fields(BlockKind kind);

// ---------------------------------------------------------------------------------------------
// Discrete blocks (prepared once per sample period) and their step
// ---------------------------------------------------------------------------------------------

/// A block ready to run at dt. Filters carry their transfer function
///   H(z) = (b0 + b1 z^-1 + b2 z^-2)/(1 + a1 z^-1 + a2 z^-2)   (order 1: b2 = a2 = 0)
/// run in direct form II transposed.
struct DiscreteBlock {
  BlockKind kind = BlockKind::kPd;  ///< which block
  bool parallel = false;          ///< summed with the previous block (same input)
  double sample_period = 0.0005;  ///< dt, s
  int order = 0;                  ///< filter states (1 or 2)
  std::array<double, 3> b{};      ///< numerator b0, b1, b2 in z^-1
  std::array<double, 2> a{};      ///< denominator a1, a2 in z^-1 (a0 = 1)
  PdParameters pd;                ///< kind kPd
  PidParameters pid;              ///< kind kPid
  LeadLagParameters lead_lag;     ///< kind kLeadLag (rebuilds a scheduled block)
  LowPassParameters low_pass;     ///< kind kLowPass (rebuilds a scheduled block)
  NotchParameters notch;          ///< a scheduled notch recomputes b, a every sample
  SynchronousParameters synchronous;  ///< kind kSynchronous
  ZeroPowerParameters zero_power;     ///< kind kZeroPower
  /// A schedule ready to run: the field and its points (rpm rising, value in file units).
  struct Schedule {
    const BlockField* field = nullptr;  ///< the scheduled field
    int points = 0;                     ///< points in use
    std::array<double, kMaxSchedulePoints> rpm{};    ///< rpm, rising
    std::array<double, kMaxSchedulePoints> value{};  ///< values, file units
  };
  int schedule_count = 0;                          ///< scheduled fields (0: a fixed block)
  std::array<Schedule, kMaxSchedules> schedules{};  ///< the scheduled fields
};

/// The block `d` with its scheduled fields at `rpm` (|measured speed|), discretized again at its dt.
DiscreteBlock at_speed(const DiscreteBlock& d, double rpm);

/// The number a scalar carries (a ceres::Jet's value part): scheduled fields are evaluated in
/// double, frozen in derivatives.
inline double scalar_part(double x) { return x; }
/// The value part of a dual number.
template <class T>
double scalar_part(const T& x) {
  return x.a;
}

/// A block's memory. x[0], x[1] per kind:
///   pd: e_prev (ft), unused;  pid: e_prev (ft), x_i (A);  filters: DF2T states (x[0] = y - b0*u);
///   synchronous: w_c, w_s;  zero_power: the set point (ft), unused.
template <class T>
struct BlockState {
  std::array<T, 2> x{};  ///< x[0], x[1]: the kind's states (above)
};

/// What a sample's synchronous blocks share, computed once for the loops that ask with the same
/// harmonic and phase schedule (the three axial loops, say): the regressor cos, sin(n*TH3) and
/// the adaptation's phase rotation cos, sin(phase + phase_slope*f_n). The same operations each
/// block would do, so the same bits.
template <class T>
struct SynchronousShared {
  double harmonic = -1.0;     ///< the harmonic the terms below are of (-1: none yet)
  double phase = 0.0;         ///< the phase they are of, rad
  double phase_slope = 0.0;   ///< the phase slope they are of, rad/Hz
  T cosine{};                 ///< cos(harmonic*TH3)
  T sine{};                   ///< sin(harmonic*TH3)
  T phase_cosine{};           ///< cos of the phase in effect
  T phase_sine{};             ///< sin of the phase in effect
};

/// sin and cos of 2*TH3 as the warp computed them in this sample (the case's trigonometry): the
/// 2/rev synchronous blocks' regressor, so it is not computed twice.
template <class T>
struct TwoPerRev {
  T sine{};    ///< sin(2*TH3)
  T cosine{};  ///< cos(2*TH3)
};

/// The signals a block may need beside its input.
template <class T>
struct BlockInputs {
  T spin_rate = T(0.0);    ///< OMG3, measured spin rate, rad/s
  T rim_angle = T(0.0);    ///< TH3, rad
  T command_min = T(-std::numeric_limits<double>::infinity());  ///< A: NILIM, or the supply's headroom
  T command_max = T(std::numeric_limits<double>::infinity());   ///< A: PILIM, or the supply's headroom
  SynchronousShared<T>* shared = nullptr;  ///< this sample's shared terms (nullptr: each block its own)
  const TwoPerRev<T>* two_per_rev = nullptr;  ///< the warp's sin, cos(2*TH3) (nullptr: computed here)
};

/// Tustin with prewarping at `prewarp` (rad/s) of (n0 s^2 + n1 s + n2)/(m0 s^2 + m1 s + m2)
/// (order 2) or (n1 s + n2)/(m1 s + m2) (order 1). Fills b, a; T for a scheduled prewarp.
template <class T>
AMCD_PHYSICS void tustin(int order, const T (&num)[3], const T (&den)[3], const T& prewarp, double dt,
                         std::array<T, 3>& b, std::array<T, 2>& a) {
  using std::tan;
  const T k = prewarp / tan(prewarp * (0.5 * dt));  // K = w/tan(w*dt/2), 1/s
  if (order == 1) {
    const T a0 = den[1] * k + den[2];
    b = {(num[1] * k + num[2]) / a0, (num[2] - num[1] * k) / a0, T(0.0)};
    a = {(den[2] - den[1] * k) / a0, T(0.0)};
  } else {
    const T k2 = k * k;
    const T a0 = den[0] * k2 + den[1] * k + den[2];
    b = {(num[0] * k2 + num[1] * k + num[2]) / a0, (2.0 * num[2] - 2.0 * num[0] * k2) / a0,
         (num[0] * k2 - num[1] * k + num[2]) / a0};
    a = {(2.0 * den[2] - 2.0 * den[0] * k2) / a0, (den[0] * k2 - den[1] * k + den[2]) / a0};
  }
}

/// The notch's prototype coefficients at centre w0 (rad/s): num and den of
/// (s^2 + 2*zz*w0*s + w0^2)/(s^2 + 2*zp*w0*s + w0^2), highest power first.
template <class T>
AMCD_PHYSICS void notch_prototype(const NotchParameters& p, const T& w0, T (&num)[3], T (&den)[3]) {
  const double pole_damping_times_f0 = 0.5 * p.width;  // zp*f0 = width/2, Hz
  const double depth_ratio = std::pow(10.0, -p.depth / 20.0);
  // zp = width/(2 f0): 2*zp*w0 = 2*pi*width, independent of the centre.
  const double two_zp_w0 = 2.0 * (2.0 * kPi * pole_damping_times_f0);
  num[0] = T(1.0); num[1] = T(two_zp_w0 * depth_ratio); num[2] = w0 * w0;
  den[0] = T(1.0); den[1] = T(two_zp_w0);               den[2] = w0 * w0;
}

/// The centre (rad/s) of a scheduled notch at this spin rate (rad/s).
template <class T>
AMCD_PHYSICS T notch_centre(const NotchParameters& p, const T& spin_rate) {
  if (p.centre == NotchCentre::kFixed) return T(2.0 * kPi * p.frequency);
  using std::abs;
  return max_of(T(p.harmonic * abs(spin_rate)), T(2.0 * kPi * p.min_frequency));
}

/// Prepares a block for the sample period dt (no validation: call IsValid first).
DiscreteBlock discretize(const BlockDescription& block, double sample_period);

/// Direct form II transposed, one sample: the output for input u of the filter with numerator
/// b (b0, b1, b2) and denominator a (a1, a2) of `order` 1 or 2; updates the state s.
template <class T, class C>
AMCD_PHYSICS T df2t_step(int order, const std::array<C, 3>& b, const std::array<C, 2>& a, BlockState<T>& s,
                         const T& u) {
  const T y = b[0] * u + s.x[0];
  if (order == 1) {
    s.x[0] = b[1] * u - a[0] * y;
  } else {
    s.x[0] = b[1] * u - a[0] * y + s.x[1];
    s.x[1] = b[2] * u - a[1] * y;
  }
  return y;
}

/// The listing's PD on the error (the same expression as controller_sample's, so the same bits).
template <class T>
AMCD_PHYSICS T pd_step(const PdParameters& p, double dt, BlockState<T>& s, const T& error) {
  const T u = -p.kp * error - p.kd * (error - s.x[0]) / dt;
  s.x[0] = error;
  return u;
}

/// PID with anti-windup; the output lies in [in.command_min, in.command_max].
template <class T>
AMCD_PHYSICS T pid_step(const PidParameters& p, double dt, BlockState<T>& s, const T& error,
                        const BlockInputs<T>& in) {
  const T pd = -p.kp * error - p.kd * (error - s.x[0]) / dt;  // the listing's PD, same bits
  s.x[0] = error;
  const T increment = -p.ki * dt * error;  // backward-Euler integral step, A
  const T unlimited = pd + (s.x[1] + increment);
  const T limited = clamp(unlimited, in.command_min, in.command_max);
  if (p.anti_windup == AntiWindup::kClamping) {
    // Hold the integral when the output is beyond a limit and the step pushes it further out.
    const T zero = T(0.0);
    const bool hold_high = (in.command_max < unlimited) && (zero < increment);
    const bool hold_low = (unlimited < in.command_min) && (increment < zero);
    s.x[1] = select(hold_high || hold_low, s.x[1], s.x[1] + increment);
    return clamp(pd + s.x[1], in.command_min, in.command_max);
  }
  s.x[1] = s.x[1] + increment + (dt / p.tracking_time) * (limited - unlimited);
  return limited;
}

/// The synchronous block's regressor and phase rotation at this sample (SynchronousShared): a
/// 2/rev regressor is the warp's sin and cos of 2*TH3 when given (the case's trigonometry),
/// others and the phase by the C library's (trig.hpp's polynomials were measured slower here:
/// in a single run their longer dependency chain sits on the sample's path, 34 ns a call
/// against 19).
template <class T>
AMCD_PHYSICS void synchronous_terms(const SynchronousParameters& p, const BlockInputs<T>& in, const T& frequency,
                                    SynchronousShared<T>& t) {
  t.harmonic = p.harmonic;
  t.phase = p.phase;
  t.phase_slope = p.phase_slope;
  if (p.harmonic == 2.0 && in.two_per_rev) {  // the warp's own 2/rev, the same argument 2*TH3
    t.sine = in.two_per_rev->sine;
    t.cosine = in.two_per_rev->cosine;
  } else {
    sin_cos(T(p.harmonic * in.rim_angle), t.sine, t.cosine);  // the C library's (pack.hpp)
  }
  if (p.phase_slope != 0.0) {
    sin_cos(T(p.phase + p.phase_slope * frequency), t.phase_sine, t.phase_cosine);
  } else {
    t.phase_cosine = T(std::cos(p.phase));
    t.phase_sine = T(std::sin(p.phase));
  }
}

/// The synchronous block, one sample; `e` its input (the error, ft).
template <class T>
AMCD_PHYSICS T synchronous_step(const SynchronousParameters& p, double dt, BlockState<T>& s, const T& e,
                                const BlockInputs<T>& in) {
  using std::abs;
  const T frequency = p.harmonic * abs(in.spin_rate) / (2.0 * kPi);  // f_n, Hz
  SynchronousShared<T> own;
  SynchronousShared<T>& t = in.shared ? *in.shared : own;
  if (!(t.harmonic == p.harmonic && t.phase == p.phase && t.phase_slope == p.phase_slope))
    synchronous_terms(p, in, frequency, t);
  const T& c = t.cosine;
  const T& sn = t.sine;
  const T estimate = s.x[0] * c + s.x[1] * sn;
  const T y = p.target == SynchronousTarget::kGapError ? estimate : e - estimate;
  const T adapt = p.target == SynchronousTarget::kGapError ? e : y;  // the signal whose n x rev is nulled
  const T step = select(frequency < T(p.min_frequency), T(0.0), T(p.gain * dt));  // gated below min_frequency
  const T& cp = t.phase_cosine;
  const T& sp = t.phase_sine;
  const T gc = adapt * c, gs = adapt * sn;
  const T bound = T(p.max_amplitude), low = T(-p.max_amplitude);
  s.x[0] = clamp(s.x[0] + step * (cp * gc - sp * gs), low, bound);
  s.x[1] = clamp(s.x[1] + step * (sp * gc + cp * gs), low, bound);
  return y;
}

/// The zero-power outer loop, one sample: returns the set point for the next sample (ft).
/// `current` is the station's coil current actually applied (after the limits), A.
template <class T>
AMCD_PHYSICS T zero_power_step(const ZeroPowerParameters& p, double dt, BlockState<T>& s, const T& current) {
  s.x[0] = clamp(s.x[0] + (p.gain * dt) * current, T(p.set_point_min), T(p.set_point_max));
  return s.x[0];
}

template <class T>
T scheduled_block_step(const DiscreteBlock& d, BlockState<T>& s, const T& u, const BlockInputs<T>& in);

/// One sample of any block on the error->command path (not zero_power).
template <class T>
AMCD_PHYSICS T block_step(const DiscreteBlock& d, BlockState<T>& s, const T& u, const BlockInputs<T>& in) {
  if (d.schedule_count > 0) return scheduled_block_step(d, s, u, in);
  switch (d.kind) {
    case BlockKind::kPd:
      return pd_step(d.pd, d.sample_period, s, u);
    case BlockKind::kPid:
      return pid_step(d.pid, d.sample_period, s, u, in);
    case BlockKind::kNotch:
      if (d.notch.centre == NotchCentre::kSpinHarmonic) {
        const T w0 = notch_centre(d.notch, in.spin_rate);
        T num[3], den[3];
        notch_prototype(d.notch, w0, num, den);
        std::array<T, 3> b;
        std::array<T, 2> a;
        tustin(2, num, den, w0, d.sample_period, b, a);
        return df2t_step(2, b, a, s, u);
      }
      return df2t_step(d.order, d.b, d.a, s, u);
    case BlockKind::kLeadLag:
    case BlockKind::kLowPass:
      return df2t_step(d.order, d.b, d.a, s, u);
    case BlockKind::kSynchronous:
      return synchronous_step(d.synchronous, d.sample_period, s, u, in);
    case BlockKind::kZeroPower:
      break;
  }
  return u;  // zero_power is not on the path
}

/// A scheduled block's sample: its fields at the measured speed |OMG3| (rpm), then its step.
template <class T>
T scheduled_block_step(const DiscreteBlock& d, BlockState<T>& s, const T& u, const BlockInputs<T>& in) {
  const double rpm = std::abs(scalar_part(in.spin_rate)) * 60.0 / (2.0 * kPi);
  const DiscreteBlock now = at_speed(d, rpm);
  return block_step(now, s, u, in);
}

// ---------------------------------------------------------------------------------------------
// A loop: blocks in series, parallel groups summed
// ---------------------------------------------------------------------------------------------

/// A loop ready to run at dt: its path blocks and its zero_power block, if any.
struct DiscreteLoop {
  std::array<DiscreteBlock, kMaxBlocksPerLoop> path{};  ///< error -> command, in order
  int path_length = 0;           ///< blocks in use on the path
  bool has_zero_power = false;   ///< the loop has a zero_power block
  DiscreteBlock zero_power;      ///< its zero_power block (when has_zero_power)
};

/// A loop's memory: its path blocks' states and its zero_power set point.
template <class T>
struct LoopState {
  std::array<BlockState<T>, kMaxBlocksPerLoop> block{};  ///< path blocks' states
  BlockState<T> zero_power{};                            ///< x[0]: the set point in effect, ft
};

/// Prepares a described loop for dt (no validation: call IsValid first).
DiscreteLoop discretize(const LoopDescription& loop, double sample_period);

/// The states a block uses in its BlockState (x[0..n-1]), in the order of its discrete state-space
/// form: pd 1, pid 2, filters their order, synchronous 2, zero_power 1.
inline int state_count(const DiscreteBlock& d) {
  switch (d.kind) {
    case BlockKind::kPd: return 1;
    case BlockKind::kPid: return 2;
    case BlockKind::kSynchronous: return 2;
    case BlockKind::kZeroPower: return 1;
    default: return d.order;
  }
}
/// The path's states (zero_power excluded): loop_state_space's state vector is block 0's
/// x[0..n0-1], then block 1's, ... in path order.
inline int state_count(const DiscreteLoop& loop) {
  int n = 0;
  for (int k = 0; k < loop.path_length; ++k) n += state_count(loop.path[k]);
  return n;
}

/// The loop's command (A) for this sample's error (ft). A block flagged parallel takes the same
/// input as the block before it and the two outputs are summed.
template <class T>
AMCD_PHYSICS T loop_step(const DiscreteLoop& loop, LoopState<T>& s, const T& error, const BlockInputs<T>& in) {
  T signal = error;
  T group_input = error;
  for (int k = 0; k < loop.path_length; ++k) {
    const DiscreteBlock& d = loop.path[k];
    if (d.parallel && k > 0) {
      signal = signal + block_step(d, s.block[k], group_input, in);
    } else {
      group_input = signal;
      signal = block_step(d, s.block[k], group_input, in);
    }
  }
  return signal;
}

/// The six loops ready to run at dt (CurrentIndex order).
struct DiscreteController {
  std::array<DiscreteLoop, kLoops> loops{};  ///< axial A, B, C, radial A, B, C (or the modal chains)
  bool modal = false;  ///< loops[0..2] run on the modal errors (ControllerDescription::runs_modal)
  bool cross_feedback = false;   ///< the modal tilts' cross feedback is on
  CrossFeedbackParameters cross;  ///< its gain and sign
  /// Modal command -> station current: i_s = sum_m to_station[s][m]*u_m (1, a_s, b_s).
  std::array<std::array<double, kModes>, kStations> to_station{};
};

/// The modal errors (q_t, q_x, q_y, ft) of the station errors e (ft): ControllerDescription's map.
template <class T>
AMCD_PHYSICS std::array<T, kModes> modal_errors(const std::array<T, kStations>& e, double sqrt3) {
  return {(e[0] + e[1] + e[2]) / 3.0, (e[0] - e[1]) / sqrt3, (2.0 * e[2] - (e[0] + e[1])) / 3.0};
}
/// Prepares a described controller for dt (no validation: call IsValid first).
DiscreteController discretize(const ControllerDescription& controller, double sample_period);

/// The six loops' memories.
template <class T>
struct ControllerBlockState {
  std::array<LoopState<T>, kLoops> loops{};  ///< axial A, B, C, radial A, B, C
};

/// The loop's DC gain from the error (ft) to the command (A) as it starts: the PD/PID
/// proportional terms (-kp), the filters' H(1), a synchronous block's weights at zero (0 in
/// gap_error mode, a unit pass-through in current mode); parallel groups summed. It is the gain
/// the starting equilibrium is solved for (the listing's PD: -KAA).
double starting_dc_gain(const DiscreteLoop& loop);

/// Puts a loop at rest for a constant error (ft) as a run starts: each block's state is its
/// steady state for its constant input (pd/pid e_prev = error, PID integral 0, filters at
/// their DC steady state, synchronous weights 0); a zero_power set point at `set_point` (ft).
template <class T>
void start_at_rest(const DiscreteLoop& loop, LoopState<T>& s, const T& error, const T& set_point) {
  s = LoopState<T>{};
  T signal = error;
  T group_input = error;
  for (int k = 0; k < loop.path_length; ++k) {
    const DiscreteBlock& d = loop.path[k];
    const T input = d.parallel && k > 0 ? group_input : signal;
    T output = input;
    BlockState<T>& b = s.block[k];
    switch (d.kind) {
      case BlockKind::kPd:
        b.x[0] = input;
        output = -d.pd.kp * input;
        break;
      case BlockKind::kPid:
        b.x[0] = input;
        output = -d.pid.kp * input;
        break;
      case BlockKind::kSynchronous:
        output = d.synchronous.target == SynchronousTarget::kGapError ? T(0.0) : input;
        break;
      case BlockKind::kZeroPower:
        break;
      default: {  // DF2T at rest: y = H(1) u, x0 = y - b0 u (order 1: x0 = b1 u - a0 y), x1 = b2 u - a1 y
        // A scheduled notch starts with its coefficients at rest (spin 0: the centre's lower bound).
        std::array<double, 3> bb = d.b;
        std::array<double, 2> aa = d.a;
        if (d.kind == BlockKind::kNotch && d.notch.centre == NotchCentre::kSpinHarmonic) {
          const double w0 = notch_centre(d.notch, 0.0);
          double num[3], den[3];
          notch_prototype(d.notch, w0, num, den);
          tustin(2, num, den, w0, d.sample_period, bb, aa);
        }
        const double dc = (bb[0] + bb[1] + bb[2]) / (1.0 + aa[0] + aa[1]);
        output = dc * input;
        if (d.order == 1) {
          b.x[0] = bb[1] * input - aa[0] * output;
        } else {
          b.x[1] = bb[2] * input - aa[1] * output;
          b.x[0] = bb[1] * input - aa[0] * output + b.x[1];
        }
      }
    }
    if (d.parallel && k > 0) {
      signal = signal + output;
    } else {
      group_input = input;
      signal = output;
    }
  }
  s.zero_power.x[0] = set_point;
}

// ---------------------------------------------------------------------------------------------
// State-space forms
// ---------------------------------------------------------------------------------------------

/// SISO  x' = A x + B u,  y = C x + D u + E du/dt   (continuous, sample_period = 0)
///   or  x+ = A x + B u,  y = C x + D u            (discrete at sample_period > 0, E = 0).
/// E is the ideal derivative of the continuous PD/PID prototypes (the analog loop takes it from
/// the plant's rate). Matrices row-major.
struct SisoStateSpace {
  int states = 0;         ///< n, the states
  std::vector<double> a;  ///< A, n x n, row-major
  std::vector<double> b;  ///< B, n
  std::vector<double> c;  ///< C, n
  double d = 0.0;         ///< D, output per input
  double e = 0.0;         ///< E, output per input rate (continuous only)
  double sample_period = 0.0;  ///< s; 0 for continuous
};

/// The discrete block at dt in its step's own state coordinates (BlockState x[0..order-1]),
/// linearized where it is not linear (PID with the limits inactive; a scheduled notch and the
/// synchronous block frozen at `spin_rate`, rad/s). The synchronous block's form is its LTI
/// equivalent at constant spin (its own two states, not w_c, w_s).
SisoStateSpace discrete_state_space(const DiscreteBlock& block, double spin_rate = 0.0);
/// The block's continuous prototype (pd, pid: the analog PD(I) with E = -kd).
SisoStateSpace continuous_state_space(const BlockDescription& block, double spin_rate = 0.0);
/// Series G2*G1 (u -> G1 -> G2 -> y). Throws std::invalid_argument for two derivative terms.
SisoStateSpace series(const SisoStateSpace& first, const SisoStateSpace& second);
/// Parallel G1 + G2.
SisoStateSpace parallel(const SisoStateSpace& g1, const SisoStateSpace& g2);
/// A loop's path (zero_power excluded), discrete at dt or continuous (sample_period 0).
SisoStateSpace loop_state_space(const LoopDescription& loop, double sample_period, double spin_rate = 0.0);
/// The response at frequency f (Hz): C (sI - A)^-1 B + D + E s, s = j 2 pi f (continuous) or
/// z = exp(j 2 pi f dt) in place of s (discrete).
std::complex<double> frequency_response(const SisoStateSpace& g, double frequency);

}  // namespace amcd::blocks
