// The state the integrator advances: momentum-method variables of the rigid rim.
//   H1..H3  angular momentum in the non-spinning rim frame, slug ft^2/s
//   P1..P3  linear momentum, slug ft/s
//   TH1..TH3 tilt about X, Y and spin angle about Z, rad
//   X1..X3  displacement of the rim centre, ft (X3 axial, up)
// Its derivative has the same layout: H1DT.., P1DT.., OMG1.. (rad/s), X1DT.. (ft/s).
#pragma once

#include <array>
#include <cstddef>

// The physics functions are small and called once per step; forcing them inline keeps
// the simulator's step one straight vectorizable block (and lets per-CPU clones of the
// step include them). GCC and Clang spell it as an attribute, MSVC as __forceinline; any
// other compiler gets a plain inline (same results, possibly slower).
#if defined(__GNUC__) || defined(__clang__)
#define AMCD_PHYSICS inline __attribute__((always_inline))
#elif defined(_MSC_VER)
#define AMCD_PHYSICS __forceinline
#else
#define AMCD_PHYSICS inline
#endif

namespace amcd {

enum StateIndex : std::size_t {
  kH1, kH2, kH3, kP1, kP2, kP3, kTH1, kTH2, kTH3, kX1, kX2, kX3, kStateSize
};

template <class T>
using StateVector = std::array<T, kStateSize>;

/// The six bearing currents the controller commands, A: IAA, IAB, IAC, IRA, IRB, IRC.
enum CurrentIndex : std::size_t { kIAA, kIAB, kIAC, kIRA, kIRB, kIRC, kCurrentCount };

template <class T>
using CurrentVector = std::array<T, kCurrentCount>;

}  // namespace amcd
