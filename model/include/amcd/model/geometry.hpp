/// \file
/// Bearing geometry of the AMCD laboratory model (seed listing, blocks 2000 and 4000).
///
/// Three stations A, B, C, 120 deg apart; at each, four axial segments at -14.5, -6,
/// +6, +14.5 deg of arc about the station centre, where the gap sensor sits. The
/// listing writes every point's gap as
///
///     gap = RM*(TH1*a + TH2*b) + X3 + warp,
///
/// with (a, b) the direction cosines below, and its 2/rev axial warp at a point as
///
///     WAL*(sin(2 TH3)*cos(w) + cos(2 TH3)*sin(w)),
///
/// with w twice the point's angle from station A (deg). Point order within a
/// station: segment 1, segment 2, centre (sensor), segment 3, segment 4.
#pragma once

#include <array>
#include <cmath>

namespace amcd {

inline constexpr int kStations = 3;           ///< bearing stations: A, B, C
inline constexpr int kSegmentsPerStation = 4;  ///< axial segments per station: 1..4
inline constexpr int kPointsPerStation = 5;    ///< axial points per station: 4 segments + the centre sensor
inline constexpr int kCentrePoint = 2;         ///< index of the sensor in a station's points

inline constexpr int kSegments = kStations * kSegmentsPerStation;  ///< 12 axial segments: A1..A4, B1..B4, C1..C4
inline constexpr int kMaxWarpOrder = 8;  ///< highest order of an extra axial warp harmonic

/// Index of segment s (0..3) among a station's five points.
constexpr int segment_point(int segment) { return segment < 2 ? segment : segment + 1; }

/// Gap direction cosines and warp phase of one set of axial points (flat, for vector loops).
template <int N>
struct AxialPoints {
  /// Direction cosines a (of TH1) and b (of TH2) per point: gap = RM*(TH1*a + TH2*b) + X3 + warp.
  ///@{
  std::array<double, N> tilt_a{}, tilt_b{};
  ///@}
  /// The 2/rev warp's phase per point: cos(w*RAD), sin(w*RAD).
  ///@{
  std::array<double, N> warp_cos{}, warp_sin{};
  ///@}
  /// Extra harmonics (not in the listing): cos and sin of n*theta for orders n = 0..8
  /// ([order][point]), where theta is the point's angle from station A's centre (w/2, C's w
  /// taken past 360).
  ///@{
  std::array<std::array<double, N>, kMaxWarpOrder + 1> order_cos{}, order_sin{};
  ///@}
};

/// Trigonometric constants, computed as the listing does: PI = 4*atan(1),
/// RAD = PI/180, and each constant as COS(angle*RAD) at run time.
struct Geometry {
  double pi;   ///< PI = 4*atan(1)
  double rad;  ///< RAD = PI/180, rad per deg
  /// sin and cos of 30 deg (the radial resolution).
  ///@{
  double sin30, cos30;
  ///@}
  /// Torque resolution constants (block 4000): cos of 6, 14.5, 15.5, 24, 36 and 44.5 deg.
  ///@{
  double cos6, cos14p5, cos15p5, cos24, cos36, cos44p5;
  ///@}
  /// Torque resolution constants (block 4000): sin of 6, 14.5, 15.5, 24, 36 and 44.5 deg.
  ///@{
  double sin6, sin14p5, sin15p5, sin24, sin36, sin44p5;
  ///@}
  double sqrt3;  ///< sqrt(3)
  AxialPoints<kSegments> segments;  ///< the twelve actuators, station-major
  AxialPoints<kStations> centres;   ///< the three sensors GAA, GAB, GAC

  /// Computes every constant and both point tables (at run time, as the listing does).
  Geometry() {
    pi = 4.0 * std::atan(1.0);
    rad = pi / 180.0;
    auto c = [&](double deg) { return std::cos(deg * rad); };
    auto s = [&](double deg) { return std::sin(deg * rad); };
    sin30 = s(30.0);
    cos30 = c(30.0);
    cos6 = c(6.0), cos14p5 = c(14.5), cos15p5 = c(15.5), cos24 = c(24.0), cos36 = c(36.0),
    cos44p5 = c(44.5);
    sin6 = s(6.0), sin14p5 = s(14.5), sin15p5 = s(15.5), sin24 = s(24.0), sin36 = s(36.0),
    sin44p5 = s(44.5);
    sqrt3 = std::sqrt(3.0);
    // Per station and point (built here, kept only in the flat tables below).
    using PerPoint = std::array<std::array<double, kPointsPerStation>, kStations>;
    PerPoint tilt_a{}, tilt_b{};      // gap direction cosines: a for TH1, b for TH2
    PerPoint warp_cos{}, warp_sin{};  // axial warp phase: cos(w*RAD), sin(w*RAD)
    // Station A: GAAn = RM*(TH1*cos(q) - TH2*sin(q)), q = 15.5, 24, 30, 36, 44.5 deg.
    const double qa[5] = {15.5, 24.0, 30.0, 36.0, 44.5};
    for (int p = 0; p < 5; ++p) tilt_a[0][p] = c(qa[p]), tilt_b[0][p] = -s(qa[p]);
    // Station B: GABn = RM*(-TH1*cos(q) - TH2*sin(q)), q = 44.5, 36, 30, 24, 15.5 deg.
    const double qb[5] = {44.5, 36.0, 30.0, 24.0, 15.5};
    for (int p = 0; p < 5; ++p) tilt_a[1][p] = -c(qb[p]), tilt_b[1][p] = -s(qb[p]);
    // Station C: GACn = RM*(TH1*sin(q) + TH2*cos(q)), q = -14.5, -6, 0, 6, 14.5 deg;
    // the listing writes the centre as RM*TH2 (a = 0, b = 1 gives the same bits).
    const double qc[5] = {14.5, 6.0, 0.0, 6.0, 14.5};
    const double sc[5] = {-1.0, -1.0, 0.0, 1.0, 1.0};
    for (int p = 0; p < 5; ++p) {
      tilt_a[2][p] = p == kCentrePoint ? 0.0 : sc[p] * s(qc[p]);
      tilt_b[2][p] = p == kCentrePoint ? 1.0 : c(qc[p]);
    }
    // 2/rev warp phases (deg): A -29, -12, 0, 12, 29; B 211 .. 269; C 91 .. 149.
    const double wa[3][5] = {{-29.0, -12.0, 0.0, 12.0, 29.0},
                             {211.0, 228.0, 240.0, 252.0, 269.0},
                             {91.0, 108.0, 120.0, 132.0, 149.0}};
    for (int st = 0; st < 3; ++st)
      for (int p = 0; p < 5; ++p) {
        // The listing's station A centre is WAL*SIN(2*TH3): cos 0 = 1, sin 0 = 0 exactly.
        warp_cos[st][p] = wa[st][p] == 0.0 ? 1.0 : c(wa[st][p]);
        warp_sin[st][p] = wa[st][p] == 0.0 ? 0.0 : s(wa[st][p]);
      }
    // A point's angle from station A's centre (deg): w/2, with C's w taken past 360
    // (C sits at 240 deg: 2*240 = 480 = 120 + 360).
    auto angle = [&](int st, int p) { return (wa[st][p] + (st == 2 ? 360.0 : 0.0)) / 2.0; };
    for (int st = 0; st < 3; ++st) {
      for (int k = 0; k < kSegmentsPerStation; ++k) {
        const int i = st * kSegmentsPerStation + k;
        const int p = segment_point(k);
        segments.tilt_a[i] = tilt_a[st][p], segments.tilt_b[i] = tilt_b[st][p];
        segments.warp_cos[i] = warp_cos[st][p], segments.warp_sin[i] = warp_sin[st][p];
        for (int n = 0; n <= kMaxWarpOrder; ++n)
          segments.order_cos[n][i] = c(n * angle(st, p)), segments.order_sin[n][i] = s(n * angle(st, p));
      }
      const int p = kCentrePoint;
      centres.tilt_a[st] = tilt_a[st][p], centres.tilt_b[st] = tilt_b[st][p];
      centres.warp_cos[st] = warp_cos[st][p], centres.warp_sin[st] = warp_sin[st][p];
      for (int n = 0; n <= kMaxWarpOrder; ++n)
        centres.order_cos[n][st] = c(n * angle(st, p)), centres.order_sin[n][st] = s(n * angle(st, p));
    }
  }
};

/// The one shared instance (constants only).
inline const Geometry& geometry() {
  static const Geometry instance;
  return instance;
}

}  // namespace amcd
