// System parameters of the AMCD laboratory model.
//
// Values and units are those of the seed listing (NASA report, appendix A,
// "SYSTEM PARAMETERS" block): feet, slugs, pounds, amperes, seconds. Lengths
// are converted from inches only at the edges (command line, case files,
// reports). Each field names the listing's symbol.
#pragma once

#include <array>
#include <string>

namespace amcd {

inline constexpr double kInchesPerFoot = 12.0;

/// Rigid rim (listing block 1000).
struct RimParameters {
  double mass = 1.54;                 // M, slug
  double gravity = 32.2;              // ft/s^2; WEIGHT = M*32.2 lb
  double inertia_transverse = 5.306;  // INA1 = INA2, slug ft^2
  double inertia_polar = 2.0 * 5.306; // INA3 = 2*INA1, slug ft^2
  double radius = 2.625;              // RM, ft
  double weight() const { return mass * gravity; }  // WEIGHT, lb
};

/// Magnetic bearing actuators: axial per TM-80099 eq. 42, radial per eq. 43.
struct BearingParameters {
  double axial_force_constant = 3.4476e-3 / 144.0 / 16.0;  // K1, lb ft^2/A^2
  double bias_current = 14.96999297;  // IBIAS, A (equivalent permanent-magnet bias)
  double nominal_gap = 0.14 / 12.0;   // XBARO, ft
  double radial_current_gain = 1.55;  // KRB, lb/A
  double radial_stiffness = 170.0 * 12.0;  // KRM, lb/ft (negative spring: force along displacement)
};

/// Discrete PD controller, power driver and power supply (listing block 3000).
struct ControllerParameters {
  double axial_position_gain = 5.965e3;  // KAA, A/ft
  double axial_rate_gain = 2.02e1;       // KAR, A s/ft
  double radial_position_gain = 351.0 * 12.0;  // KRA, A/ft
  double radial_rate_gain = 1.3 * 12.0;        // KRR, A s/ft
  std::array<double, 3> set_point{0.025 / 12.0, 0.025 / 12.0, 0.025 / 12.0};  // SPA, SPB, SPC, ft
  double positive_current_limit = 13.33;   // PILIM, A (power driver)
  double negative_current_limit = -13.33;  // NILIM, A (power driver)
  double supply_current_limit = 30.0;      // CRLIM, A (sum of |currents|)
};

/// Rim warp: axial 2/rev, radial 3/rev, station A centre as zero reference.
struct WarpParameters {
  double axial_amplitude = 0.005 / 12.0;   // WAL, ft (no listing default: case input)
  double radial_amplitude = 0.002 / 12.0;  // WRL, ft
  double axial_phase = 0.0;   // rad, added to 2*TH3 (0 in the listing)
  double radial_phase = 0.0;  // rad, added to 3*TH3 (0 in the listing)
  // Extra axial harmonics (not in the listing): at a point theta from station A's centre,
  //   amplitude * sin(order*(TH3 + theta) + phase)                                 [ft]
  struct Harmonic {
    int order = 1;           // 1..8 per revolution
    double amplitude = 0.0;  // ft
    double phase = 0.0;      // rad
  };
  static constexpr int kMaxHarmonics = 4;
  std::array<Harmonic, kMaxHarmonics> harmonics{};
  int harmonic_count = 0;
};

/// Radial force resolution into rim axes.
enum class RadialResolution {
  kListing,     // F1 = (FRA - FRB) sin30 - FRC, as printed in the listing
  kConsistent,  // F1 = (FRA + FRB) sin30 - FRC, consistent with GRA, GRB, GRC
};

/// Everything the plant (gaps, forces, derivatives) needs.
struct PlantParameters {
  RimParameters rim;
  BearingParameters bearing;
  WarpParameters warp;
  double spin_torque = 1.1;  // T3, lb ft (spin motor torque about Z)
  RadialResolution radial_resolution = RadialResolution::kListing;
  bool bearings_enabled = true;  // false: no bearing forces (free-fall test)
};

enum class Integrator { kAdamsBashforth2, kRungeKutta4 };

/// How a run is integrated, sampled and stopped.
struct RunParameters {
  double time_step = 0.0005;      // DELT, s (also the controller sample period)
  double print_interval = 10.0;   // DELTPR, s
  double rpm_initial = 0.0;       // RPMI, rev/min
  double rpm_final = 1000.0;      // RPMF, rev/min
  double duration = 0.0;          // s; > 0 ends the run at the first print with TIME >= duration
  Integrator integrator = Integrator::kAdamsBashforth2;
  int substeps = 1;               // plant steps per controller sample
  double touchdown_gap = 0.14 / 12.0;  // ft; |axial gap| reaching this is a pole-face contact
  // Set-point step, ft: added to SPA, SPB, SPC at TIME = 0, after the equilibrium (solved for the
  // unstepped set points) and the controller memory are set. Not in the listing (0 there).
  std::array<double, 3> set_point_step{};
  // Work bound: a case whose run would take more controller samples than this (estimated before
  // it starts from dt, print_interval and duration or the spin-up time) is refused. Not in the listing.
  double max_samples = 2e8;
};

/// A complete simulation case.
struct SimulationCase {
  PlantParameters plant;
  ControllerParameters controller;
  RunParameters run;
};

const char* integrator_name(Integrator integrator);

}  // namespace amcd
