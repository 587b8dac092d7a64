/// \file
/// System parameters of the AMCD laboratory model.
///
/// Values and units are those of the seed listing (NASA report, appendix A,
/// "SYSTEM PARAMETERS" block): feet, slugs, pounds, amperes, seconds. Lengths
/// are converted from inches only at the edges (command line, case files,
/// reports). Each field names the listing's symbol.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "amcd/model/controller_blocks.hpp"

/// The AMCD laboratory model, library amcd::model. It holds the system parameters, the physics
/// written once and templated on its scalar (gaps, bearing forces, rigid-rim dynamics, the listing's PD
/// controller and the controller blocks, integration), the listing's simulation loop for one
/// case and for a batch in lock-step, the print-interval statistics, and the case's parameters
/// by name. Units inside are the listing's: feet, slugs, pounds, amperes, radians, seconds;
/// lengths are in inches (phases in degrees) only at the file boundary (case files, options,
/// reports).
namespace amcd {

/// Inches per foot: the conversion at the file boundary (inches outside, feet inside).
inline constexpr double kInchesPerFoot = 12.0;

// The parameter blocks the physics reads are templated on their scalar S: double for a run
// (the names below), Pack<N> (pack.hpp) for a batch of N cases, one per lane.

/// Rigid rim (listing block 1000). S: the scalar, double for a run, a Pack for a batch (one
/// case per lane).
template <class S>
struct BasicRimParameters {
  S mass = 1.54;                 ///< M, slug
  S gravity = 32.2;              ///< ft/s^2; WEIGHT = M*32.2 lb
  S inertia_transverse = 5.306;  ///< INA1 = INA2, slug ft^2
  S inertia_polar = 2.0 * 5.306; ///< INA3 = 2*INA1, slug ft^2
  S radius = 2.625;              ///< RM, ft
  S weight() const { return mass * gravity; }  ///< WEIGHT = mass * gravity, lb
};
/// The rim's parameters of one case.
using RimParameters = BasicRimParameters<double>;

/// Magnetic bearing actuators: axial per TM-80099 equation 42, radial per equation 43.
template <class S>
struct BasicBearingParameters {
  S axial_force_constant = 3.4476e-3 / 144.0 / 16.0;  ///< K1, lb ft^2/A^2
  S bias_current = 14.96999297;  ///< IBIAS, A (equivalent permanent-magnet bias)
  S nominal_gap = 0.14 / 12.0;   ///< XBARO, ft
  S radial_current_gain = 1.55;  ///< KRB, lb/A
  S radial_stiffness = 170.0 * 12.0;  ///< KRM, lb/ft (negative spring: force along displacement)
};
/// The bearings' parameters of one case.
using BearingParameters = BasicBearingParameters<double>;

/// Discrete PD controller, power driver and power supply (listing block 3000).
template <class S>
struct BasicControllerParameters {
  S axial_position_gain = 5.965e3;  ///< KAA, A/ft
  S axial_rate_gain = 2.02e1;       ///< KAR, A s/ft
  S radial_position_gain = 351.0 * 12.0;  ///< KRA, A/ft
  S radial_rate_gain = 1.3 * 12.0;        ///< KRR, A s/ft
  std::array<S, 3> set_point{S(0.025 / 12.0), S(0.025 / 12.0), S(0.025 / 12.0)};  ///< SPA, SPB, SPC, ft
  S positive_current_limit = 13.33;   ///< PILIM, A (power driver)
  S negative_current_limit = -13.33;  ///< NILIM, A (power driver)
  S supply_current_limit = 30.0;      ///< CRLIM, A (sum of |currents|)
};
/// The controller's parameters of one case.
using ControllerParameters = BasicControllerParameters<double>;

/// How the warp's sin and cos are computed (the only transcendental calls of the plant's step).
enum class Trigonometry {
  kLibrary,     ///< the C library's sin, cos (the listing's numbers, bit for bit)
  kPolynomial,  ///< trig.hpp (the default): + - * only, vectorized in a batch; within 1 ulp, so a
                ///< run differs from a library run by rounding only (within 5e-14 relative on the
                ///< golden cases)
};

/// Rim warp: axial 2/rev, radial 3/rev, station A centre as zero reference.
/// The harmonics' count and orders and the trigonometry are shared by a batch's lanes.
template <class S>
struct BasicWarpParameters {
  S axial_amplitude = 0.005 / 12.0;   ///< WAL, ft (no listing default: case input)
  S radial_amplitude = 0.002 / 12.0;  ///< WRL, ft
  S axial_phase = 0.0;   ///< rad, added to 2*TH3 (0 in the listing)
  S radial_phase = 0.0;  ///< rad, added to 3*TH3 (0 in the listing)
  /// An extra axial harmonic (not in the listing): at a point theta from station A's centre,
  ///   amplitude * sin(order*(TH3 + theta) + phase)                                 [ft]
  struct Harmonic {
    int order = 1;      ///< 1..8 per revolution
    S amplitude = 0.0;  ///< ft
    S phase = 0.0;      ///< rad
  };
  static constexpr int kMaxHarmonics = 4;  ///< capacity of `harmonics`
  std::array<Harmonic, kMaxHarmonics> harmonics{};  ///< the extra harmonics; the first harmonic_count are used
  int harmonic_count = 0;  ///< extra harmonics in use, 0..kMaxHarmonics
  /// How the warp's sin and cos are computed: the polynomial by default (the same bits in a single
  /// run and in every lane of a batch); kLibrary reproduces the listing's golden files bit for bit.
  Trigonometry trigonometry = Trigonometry::kPolynomial;
};
/// The warp's parameters of one case.
using WarpParameters = BasicWarpParameters<double>;

/// Radial force resolution into rim axes.
enum class RadialResolution {
  kListing,     ///< F1 = (FRA - FRB) sin30 - FRC, as printed in the listing
  kConsistent,  ///< F1 = (FRA + FRB) sin30 - FRC, consistent with GRA, GRB, GRC
};

/// Everything the plant (gaps, forces, derivatives) needs.
/// (radial_resolution and bearings_enabled are shared by a batch's lanes.)
template <class S>
struct BasicPlantParameters {
  BasicRimParameters<S> rim;          ///< the rigid rim
  BasicBearingParameters<S> bearing;  ///< the magnetic bearings
  BasicWarpParameters<S> warp;        ///< the rim's warp
  S spin_torque = 1.1;  ///< T3, lb ft (spin motor torque about Z)
  RadialResolution radial_resolution = RadialResolution::kListing;  ///< how F1 is resolved
  bool bearings_enabled = true;  ///< false: no bearing forces (free-fall test)
};
/// The plant's parameters of one case.
using PlantParameters = BasicPlantParameters<double>;

/// Calls f(field...) on every scalar field the physics reads, the same field of each of the
/// plants given (for a batch: a case's parameters into and out of a lane). The integers and
/// flags (harmonic count and orders, trigonometry, radial resolution, bearings enabled) are
/// not visited.
template <class F, class... Plants>
void visit_plant_scalars(F&& f, Plants&... p) {
  f(p.rim.mass...), f(p.rim.gravity...), f(p.rim.inertia_transverse...), f(p.rim.inertia_polar...),
      f(p.rim.radius...);
  f(p.bearing.axial_force_constant...), f(p.bearing.bias_current...), f(p.bearing.nominal_gap...),
      f(p.bearing.radial_current_gain...), f(p.bearing.radial_stiffness...);
  f(p.warp.axial_amplitude...), f(p.warp.radial_amplitude...), f(p.warp.axial_phase...), f(p.warp.radial_phase...);
  for (int h = 0; h < WarpParameters::kMaxHarmonics; ++h)
    f(p.warp.harmonics[h].amplitude...), f(p.warp.harmonics[h].phase...);
  f(p.spin_torque...);
}
/// Calls f(field...) on every scalar field of the controller parameters given (gains, the three
/// set points, the driver and supply limits), the same field of each; as visit_plant_scalars.
template <class F, class... Controllers>
void visit_controller_scalars(F&& f, Controllers&... c) {
  f(c.axial_position_gain...), f(c.axial_rate_gain...), f(c.radial_position_gain...), f(c.radial_rate_gain...);
  for (int st = 0; st < 3; ++st) f(c.set_point[st]...);
  f(c.positive_current_limit...), f(c.negative_current_limit...), f(c.supply_current_limit...);
}
// A new field must be visited above: these sizes are the visited fields' (plus the plant's
// integers and flags), so adding one without visiting it fails here.
static_assert(sizeof(ControllerParameters) == 10 * sizeof(double), "visit_controller_scalars: a field is missing");
static_assert(sizeof(RimParameters) == 5 * sizeof(double) && sizeof(BearingParameters) == 5 * sizeof(double) &&
                  sizeof(WarpParameters::Harmonic) == 3 * sizeof(double) &&
                  sizeof(WarpParameters) == (4 + 3 * WarpParameters::kMaxHarmonics + 1) * sizeof(double) &&
                  sizeof(PlantParameters) == sizeof(RimParameters) + sizeof(BearingParameters) +
                                                 sizeof(WarpParameters) + 2 * sizeof(double),
              "visit_plant_scalars: a field is missing");

/// The integrator of the plant between controller samples (integrator.hpp).
enum class Integrator {
  kAdamsBashforth2,  ///< Adams-Bashforth 2, the listing's (block 7000); case key "ab2"
  kRungeKutta4       ///< classical Runge-Kutta 4 (not in the listing); case key "rk4"
};

/// How a run is integrated, sampled and stopped.
struct RunParameters {
  double time_step = 0.0005;      ///< DELT, s (also the controller sample period)
  double print_interval = 10.0;   ///< DELTPR, s
  double rpm_initial = 0.0;       ///< RPMI, rev/min
  double rpm_final = 1000.0;      ///< RPMF, rev/min
  double duration = 0.0;          ///< s; > 0 ends the run at the first print with TIME >= duration
  Integrator integrator = Integrator::kAdamsBashforth2;  ///< AB2 (the listing's) or RK4
  int substeps = 1;               ///< plant steps per controller sample
  double touchdown_gap = 0.14 / 12.0;  ///< ft; |axial gap| reaching this is a pole-face contact
  /// Set-point step, ft: added to SPA, SPB, SPC at TIME = 0, after the equilibrium (solved for the
  /// unstepped set points) and the controller memory are set. Not in the listing (0 there).
  std::array<double, 3> set_point_step{};
  /// Work bound: a case whose run would take more controller samples than this (estimated before
  /// it starts from dt, print_interval and duration or the spin-up time) is refused. Not in the listing.
  double max_samples = 2e8;
};

/// A complete simulation case.
struct SimulationCase {
  PlantParameters plant;            ///< rim, bearings, warp, spin torque
  ControllerParameters controller;  ///< the listing's PD gains, set points and current limits
  RunParameters run;                ///< integration, printing, spin schedule, stopping
  /// The controller blocks of the six loops (a case file's [controller.*] tables), in place of
  /// the listing's PD; empty: the listing's PD (and its numbers, bit for bit). The driver and
  /// supply limits and the set points above still apply. Not in the listing.
  std::optional<blocks::ControllerDescription> controller_blocks;
};

/// The controller blocks' pd/pid gains that follow the case (left out of the table) set to the
/// case's KAA, KAR, KRA, KRR. set_case_parameter does it after every change; call it after
/// setting c.controller's gains directly. No blocks: nothing to do.
inline void follow_case_gains(SimulationCase& c) {
  if (c.controller_blocks)
    c.controller_blocks->follow_case_gains(c.controller.axial_position_gain, c.controller.axial_rate_gain,
                                           c.controller.radial_position_gain, c.controller.radial_rate_gain);
}
/// The case's controller blocks as they run (follow_case_gains applied to a copy); call only
/// when c.controller_blocks is set.
inline blocks::ControllerDescription running_controller_blocks(const SimulationCase& c) {
  blocks::ControllerDescription d = *c.controller_blocks;
  d.follow_case_gains(c.controller.axial_position_gain, c.controller.axial_rate_gain, c.controller.radial_position_gain,
                      c.controller.radial_rate_gain);
  return d;
}

/// The integrator's case-file name: "ab2" or "rk4".
const char* integrator_name(Integrator integrator);

}  // namespace amcd
