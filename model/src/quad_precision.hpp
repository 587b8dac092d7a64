// A quad-precision (IEEE binary128, 113-bit significand) scalar for the two places that
// reproduce the listing's 16-byte reals (its golden outputs come from gfortran
// -fdefault-real-8): the equilibrium secant (equilibrium.cpp) and the initial gaps
// (simulator.cpp). Private to amcd_model's sources; no installed header uses it.
// GCC and Clang provide __float128 on x86-64 Linux; where long double is binary128 itself
// (AArch64 Linux) that serves. Elsewhere the golden X30 cannot be reproduced bit for bit.
#pragma once

#include <cfloat>

namespace amcd::detail {

#if defined(__SIZEOF_FLOAT128__)
using Quad = __float128;
#elif defined(LDBL_MANT_DIG) && LDBL_MANT_DIG == 113
using Quad = long double;
#else
#error "amcd_model needs an IEEE quad-precision type (__float128 or a 128-bit long double) to reproduce the listing's 16-byte equilibrium: build it with GCC or Clang on x86-64 Linux (or on a target whose long double is binary128)"
#endif

}  // namespace amcd::detail
