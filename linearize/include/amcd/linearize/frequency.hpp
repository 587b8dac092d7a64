// Frequency response of the closed loops at the operating point.
//
// Station loops: loop j is broken at its current command with the other five loops closed;
//   continuous (ideal analog PD, u = -K x, K = Kp C + Kd C A):  L_j(s) = K_j (sI - A_j)^-1 B_j
//   sampled (ZOH plant, the listing's PD, u = G z):            L_j(z) = -G_j (zI - P_j)^-1 G_j'
// where A_j, P_j have every loop but j closed. Sensitivity S_j = 1/(1 + L_j), evaluated from
// 0 Hz to the Nyquist frequency 1/(2 dt). Margins: the gain factors at the phase crossovers
// (arg L = 180 deg) nearest to 1 from above and below, and the phase margin 180 - |arg L| at
// the gain crossovers (|L| = 1), the smallest one.
//
// ISO 14839-3:2006 (Vibration of rotating machinery equipped with active magnetic bearings,
// part 3: evaluation of stability) grades the peak sensitivity; the zone limits as widely
// quoted from it: A/B 3 (9.5 dB), B/C 4 (12 dB), C/D 5 (14 dB).
//
// Warp transmissibility: the steady response of the sensor gaps to the rim warp at spin rate
// OMG3, the 2/rev axial warp (frequency 2 OMG3) and the 3/rev radial warp (3 OMG3):
// |gap| / warp amplitude, and the peak-to-peak gap 2 |GAA| it predicts for station A.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "amcd/linearize/linear_model.hpp"
#include "amcd/linearize/modes.hpp"

namespace amcd::linearize {

struct IsoZoneLimits {
  double ab = 3.0;  // A/B, |S| peak ratio (9.5 dB)
  double bc = 4.0;  // B/C (12 dB)
  double cd = 5.0;  // C/D (14 dB)
};
/// 'A' .. 'D' for a peak sensitivity (ratio).
char iso_zone(double peak, const IsoZoneLimits& limits = {});

struct LoopResponse {
  std::string loop;                  // "axial A" .. "radial C"
  double peak = 0.0;                 // max |S|
  double peak_frequency_hz = 0.0;
  char zone = 'A';
  std::optional<double> gain_margin_upper_db;  // gain increase to instability
  std::optional<double> gain_margin_lower_db;  // gain decrease to instability (negative dB)
  std::optional<double> phase_margin_deg;
  std::optional<double> gain_crossover_hz;
  std::vector<double> frequency_hz;  // the grid
  std::vector<double> sensitivity;   // |S| on the grid
  std::vector<double> loop_gain;     // |L| on the grid
  std::vector<double> loop_phase_deg;
};

/// The station loops of the continuous or sampled model: all six (axial A, B, C, radial A, B, C),
/// or those `which` selects, in that order.
std::vector<LoopResponse> loop_responses(const LinearModels& m, ModelKind kind, int points = 1200,
                                         const IsoZoneLimits& limits = {},
                                         const std::array<bool, 6>& which = {true, true, true, true, true, true});

struct Transmissibility {
  double rpm = 0.0;
  std::array<double, 3> axial_continuous{}, axial_sampled{};    // |GA station| / WAL at 2/rev
  std::array<double, 3> radial_continuous{}, radial_sampled{};  // |GR station| / WRL at 3/rev
  double gppp_continuous = 0.0;  // predicted peak-to-peak GAA, ft, for the case's WAL
  double gppp_sampled = 0.0;
};
Transmissibility transmissibility(const LinearModels& m, const SimulationCase& c);

}  // namespace amcd::linearize
