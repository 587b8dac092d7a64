/// \file
/// sin and cos from + - * alone, for double and for a Pack of lanes (pack.hpp), so a batch's
/// lanes compute them in vector registers and every lane gets the bits a double run gets.
///
/// The algorithm is fdlibm's (Sun Microsystems, 1993: e_rem_pio2.c's medium-size reduction,
/// k_sin.c and k_cos.c's kernels; the constants below are fdlibm's):
///  - n = nearest integer to x*2/pi, y = x - n*pi/2 in [-pi/4, pi/4] as y0 + y1 (pi/2 split in
///    33 + 33 + 53 bits, so n*PIO2_1 and n*PIO2_2 are exact for |n| < 2^20),
///  - sin(y) = y + y^3 (S1 + y^2 S2 + ... + y^10 S6) with the tail y1's correction,
///  - cos(y) = 1 - y^2/2 + y^4 (C1 + ... + y^10 C6),
///  - then the quadrant n mod 4 picks (sin, cos) = (s, c), (c, -s), (-s, -c) or (-c, s).
///
/// Error: under 1 ulp of the result on |x| <= kPolynomialTrigMaxArgument (tests: against
/// long double sinl/cosl); glibc's sin/cos (under 1 ulp too) differ from it in the last bit for
/// some arguments, so a run with these differs from a library run by rounding only. Beyond
/// that range, lanes fall back to the library call.
#pragma once

#include <cmath>

#include "amcd/model/pack.hpp"

namespace amcd {

/// Largest |x| (rad) for the polynomial reduction: |n| < 2^19 keeps n*PIO2_1, n*PIO2_2 exact.
inline constexpr double kPolynomialTrigMaxArgument = 524288.0 * 1.5707963267948966;

/// The polynomial sin and cos's constants (fdlibm's) and rounding helper.
namespace trig_detail {
inline constexpr double kTwoOverPi = 6.36619772367581382433e-01;  ///< invpio2, 2/pi
inline constexpr double kPio2Part1 = 1.57079632673412561417e+00;   ///< pio2_1, first 33 bits of pi/2
inline constexpr double kPio2Part2 = 6.07710050630396597660e-11;   ///< pio2_2, next 33 bits
inline constexpr double kPio2Part2Tail = 2.02226624879595063154e-21;  ///< pio2_2t, pi/2 - pio2_1 - pio2_2
inline constexpr double kRoundMagic = 6755399441055744.0;          ///< 1.5*2^52: x + M - M rounds to an integer
/// S1..S6: k_sin.c's coefficients of sin(y) = y + y^3 (S1 + y^2 S2 + ... + y^10 S6).
///@{
inline constexpr double kS1 = -1.66666666666666324348e-01, kS2 = 8.33333333332248946124e-03,
                        kS3 = -1.98412698298579493134e-04, kS4 = 2.75573137070700676789e-06,
                        kS5 = -2.50507602534068634195e-08, kS6 = 1.58969099521155010221e-10;
///@}
/// C1..C6: k_cos.c's coefficients of cos(y) = 1 - y^2/2 + y^4 (C1 + ... + y^10 C6).
///@{
inline constexpr double kC1 = 4.16666666666666019037e-02, kC2 = -1.38888888888741095749e-03,
                        kC3 = 2.48015872894767294178e-05, kC4 = -2.75573143513906633035e-07,
                        kC5 = 2.08757232129817482790e-09, kC6 = -1.13596475577881948265e-11;
///@}

/// Nearest integer (ties to even) for |x| < 2^51, as a double: (x + M) - M.
template <class T>
AMCD_PHYSICS T round_to_integer(const T& x) {
  const T shifted = x + kRoundMagic;
  return shifted - kRoundMagic;
}
}  // namespace trig_detail

/// sin(x) and cos(x) for |x| <= kPolynomialTrigMaxArgument (the caller checks), T double or Pack.
template <class T>
AMCD_PHYSICS void polynomial_sin_cos_reduced_range(const T& x, T& sine, T& cosine) {
  using namespace trig_detail;
  const T n = round_to_integer(T(x * kTwoOverPi));
  // y = x - n*pi/2 to about 118 bits (fdlibm's second iteration, always taken).
  const T r1 = x - n * kPio2Part1;  // exact
  const T w1 = n * kPio2Part2;      // exact
  const T r = r1 - w1;
  const T w = n * kPio2Part2Tail - ((r1 - r) - w1);
  const T y0 = r - w;
  const T y1 = (r - y0) - w;
  // Kernels on [-pi/4, pi/4] with the tail y1 (k_sin.c, k_cos.c).
  const T z = y0 * y0;
  const T v = z * y0;
  const T rs = kS2 + z * (kS3 + z * (kS4 + z * (kS5 + z * kS6)));
  const T s = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * kS1);
  const T zz = z * z;
  const T rc = z * (kC1 + z * (kC2 + z * kC3)) + zz * zz * (kC4 + z * (kC5 + z * kC6));
  const T hz = 0.5 * z;
  const T one_minus_hz = 1.0 - hz;
  const T c = one_minus_hz + (((1.0 - one_minus_hz) - hz) + (z * rc - y0 * y1));
  // Quadrant q = n - 4*round(n/4), in {-2, -1, 0, 1, 2} (exact: n/4 and 4*m are exact).
  const T q = n - 4.0 * round_to_integer(T(n * 0.25));
  const auto odd = (q == 1.0) || (q == -1.0);            // sin and cos swap
  const auto sine_negative = (q == -1.0) || (q == 2.0) || (q == -2.0);
  const auto cosine_negative = (q == 1.0) || (q == 2.0) || (q == -2.0);
  const T sin_abs_quadrant = select(odd, c, s);
  const T cos_abs_quadrant = select(odd, s, c);
  sine = select(sine_negative, T(-sin_abs_quadrant), sin_abs_quadrant);
  cosine = select(cosine_negative, T(-cos_abs_quadrant), cos_abs_quadrant);
}

/// sin(x), cos(x) by the polynomials; arguments beyond kPolynomialTrigMaxArgument (and NaN,
/// infinities) by the library call, lane by lane.
template <class T>
AMCD_PHYSICS void polynomial_sin_cos(const T& x, T& sine, T& cosine) {
  using std::abs;
  polynomial_sin_cos_reduced_range(x, sine, cosine);
  const auto in_range = abs(x) <= kPolynomialTrigMaxArgument;  // false for NaN
  if (!all(in_range)) {
    T library_sine, library_cosine;
    sin_cos(x, library_sine, library_cosine);
    sine = select(in_range, sine, library_sine);
    cosine = select(in_range, cosine, library_cosine);
  }
}

}  // namespace amcd
