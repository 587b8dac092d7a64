/// \file
/// Magnetic bearing forces and their resolution into rim axes (listing block 4000).
///
/// Axial segment (TM-80099 eq. 42, as the listing codes it), gap g [ft], current I [A]:
///
///     F = K1*[((IBIAS + I)/(XBARO - g))^2 - ((IBIAS - I)/(XBARO + g))^2]      [lb]
///
/// positive along +g (the upper pole face pulls the rim up as the gap grows).
/// Radial station (eq. 43): FR = KRB*IR + KRM*GR                            [lb]
///
/// Resolution: T1, T2 (lb ft) about X, Y from the twelve segment forces;
///  - F3 = FA + FB + FC; F2 = (FRA - FRB) cos30;
///  - F1 = (FRA - FRB) sin30 - FRC  (listing)  or  (FRA + FRB) sin30 - FRC  (consistent).
#pragma once

#include "amcd/model/gaps.hpp"

namespace amcd {

/// Bearing loads on the rim.
template <class T>
struct BearingLoads {
  /// T1, T2: torques about X and Y, lb ft.
  ///@{
  T torque_x, torque_y;
  ///@}
  /// F1, F2, F3: forces along X, Y and Z (axial, up; the weight not included), lb.
  ///@{
  T force_x, force_y, force_z;
  ///@}
  std::array<T, kSegments> segment_force;  ///< FA1..FA4, FB1..FB4, FC1..FC4, lb
  std::array<T, kStations> radial_force;                                    ///< FRA, FRB, FRC, lb
};

/// One axial actuator's force (lb) at `gap` (ft) with coil current `current` (A): opposed
/// electromagnets around the rim (TM-80099 equation 42).
template <class T, class C, class S>
AMCD_PHYSICS T axial_segment_force(const BasicBearingParameters<S>& b, const T& gap, const C& current) {
  const T upper = (b.bias_current + current) / (b.nominal_gap - gap);  // TEMP1
  const T lower = (b.bias_current - current) / (b.nominal_gap + gap);  // TEMP2
  return b.axial_force_constant * (upper * upper - lower * lower);
}

/// The bearing loads at the gaps (ft) with the six coil currents (A). They are the twelve axial
/// segment forces (each station's current on its four segments), the three radial forces, and
/// their resolution into T1, T2, F1, F2, F3 by the plant's radial resolution; torques and forces
/// zero when the bearings are disabled.
template <class T, class Current, class S>
AMCD_PHYSICS BearingLoads<T> bearing_loads(const BasicPlantParameters<S>& plant, const Gaps<T>& gaps,
                              const CurrentVector<Current>& current) {
  const Geometry& g = geometry();
  const BasicBearingParameters<S>& b = plant.bearing;
  BearingLoads<T> out;
  std::array<Current, kSegments> segment_current;
  for (int i = 0; i < kSegments; ++i) segment_current[i] = current[kIAA + i / kSegmentsPerStation];
  auto& f = out.segment_force;
  for (int i = 0; i < kSegments; ++i)
    f[i] = axial_segment_force(b, gaps.segment[i], segment_current[i]);
  const T* A = &f[0];
  const T* B = &f[kSegmentsPerStation];
  const T* C = &f[2 * kSegmentsPerStation];
  const S rm = plant.rim.radius;
  out.torque_x = rm * ((A[0] - B[3]) * g.cos15p5 + (A[1] - B[2]) * g.cos24 +
                       (A[2] - B[1]) * g.cos36 + (A[3] - B[0]) * g.cos44p5 +
                       (C[2] - C[1]) * g.sin6 + (C[3] - C[0]) * g.sin14p5);
  out.torque_y = rm * ((C[1] + C[2]) * g.cos6 + (C[0] + C[3]) * g.cos14p5 -
                       (A[3] + B[0]) * g.sin44p5 - (A[2] + B[1]) * g.sin36 -
                       (A[1] + B[2]) * g.sin24 - (A[0] + B[3]) * g.sin15p5);
  const T fa = A[0] + A[1] + A[2] + A[3];
  const T fb = B[0] + B[1] + B[2] + B[3];
  const T fc = C[0] + C[1] + C[2] + C[3];
  out.force_z = fa + fb + fc;
  for (int st = 0; st < kStations; ++st)
    out.radial_force[st] =
        b.radial_current_gain * current[kIRA + st] + b.radial_stiffness * gaps.radial[st];
  const auto& fr = out.radial_force;
  if (plant.radial_resolution == RadialResolution::kListing)
    out.force_x = (fr[0] - fr[1]) * g.sin30 - fr[2];
  else
    out.force_x = (fr[0] + fr[1]) * g.sin30 - fr[2];
  out.force_y = (fr[0] - fr[1]) * g.cos30;
  if (!plant.bearings_enabled) {
    out.torque_x = out.torque_y = out.force_x = out.force_y = out.force_z = T(0.0);
  }
  return out;
}

}  // namespace amcd
