/// \file
/// The state the integrator advances: momentum-method variables of the rigid rim.
///  - H1..H3  angular momentum in the non-spinning rim frame, slug ft^2/s
///  - P1..P3  linear momentum, slug ft/s
///  - TH1..TH3 tilt about X, Y and spin angle about Z, rad
///  - X1..X3  displacement of the rim centre, ft (X3 axial, up)
///
/// Its derivative has the same layout: H1DT.., P1DT.., OMG1.. (rad/s), X1DT.. (ft/s).
#pragma once

#include <array>
#include <cstddef>

/// The physics functions' specifier: forced inline. The physics functions are small and called
/// once per step; forcing them inline keeps the simulator's step one straight vectorizable block
/// (and lets per-CPU clones of the step include them). GCC and Clang spell it as an attribute,
/// MSVC as __forceinline; any other compiler gets a plain inline (same results, possibly slower).
#if defined(__GNUC__) || defined(__clang__)
#define AMCD_PHYSICS inline __attribute__((always_inline))
#elif defined(_MSC_VER)
#define AMCD_PHYSICS __forceinline
#else
#define AMCD_PHYSICS inline
#endif

namespace amcd {

/// Index of each state variable in a StateVector (and of its derivative in the derivative's).
enum StateIndex : std::size_t {
  kH1,   ///< H1, angular momentum about X, slug ft^2/s (derivative: H1DT)
  kH2,   ///< H2, angular momentum about Y, slug ft^2/s (derivative: H2DT)
  kH3,   ///< H3, angular momentum about Z (spin), slug ft^2/s (derivative: H3DT)
  kP1,   ///< P1, linear momentum along X, slug ft/s (derivative: P1DT)
  kP2,   ///< P2, linear momentum along Y, slug ft/s (derivative: P2DT)
  kP3,   ///< P3, linear momentum along Z (axial), slug ft/s (derivative: P3DT)
  kTH1,  ///< TH1, tilt about X, rad (derivative: OMG1, rad/s)
  kTH2,  ///< TH2, tilt about Y, rad (derivative: OMG2, rad/s)
  kTH3,  ///< TH3, spin angle about Z, rad (derivative: OMG3, rad/s)
  kX1,   ///< X1, displacement of the rim centre along X, ft (derivative: X1DT, ft/s)
  kX2,   ///< X2, displacement along Y, ft (derivative: X2DT, ft/s)
  kX3,   ///< X3, axial displacement (up), ft (derivative: X3DT, ft/s)
  kStateSize  ///< 12, the number of state variables
};

/// The rim's 12 state variables in StateIndex order (listing units); T is double for a run,
/// ceres::Jet for the linearization, a Pack for a batch.
template <class T>
using StateVector = std::array<T, kStateSize>;

/// The six bearing currents the controller commands, A: IAA, IAB, IAC, IRA, IRB, IRC.
enum CurrentIndex : std::size_t {
  kIAA,  ///< IAA, axial coil current of station A, A
  kIAB,  ///< IAB, axial, station B, A
  kIAC,  ///< IAC, axial, station C, A
  kIRA,  ///< IRA, radial coil current of station A, A
  kIRB,  ///< IRB, radial, station B, A
  kIRC,  ///< IRC, radial, station C, A
  kCurrentCount  ///< 6, the number of currents
};

/// The six coil currents in CurrentIndex order, A.
template <class T>
using CurrentVector = std::array<T, kCurrentCount>;

}  // namespace amcd
