/// \file
/// A SIMD pack of N doubles, one simulation case per lane, for running the physics (written
/// once, templated on its scalar) on a batch of cases in lock-step (batch_simulator.hpp).
///
/// Every operation is the lane-wise IEEE double operation the scalar code performs (+ - * /,
/// comparisons, |x| as the sign bit cleared), so a lane's bits equal the scalar run's when
/// the code is compiled without contraction (-ffp-contract=off, carried by amcd::model).
/// Transcendental functions are the scalar std:: calls, lane by lane, for the same reason.
///
/// Branches on a value become masks: the helpers below (select, any, and the comparisons
/// returning a Mask) have a plain-bool form for double and ceres::Jet, so one source serves
/// the three scalars. The storage is the compiler's vector extension (GCC, Clang): the
/// instruction set is the one of the function the code is inlined into, so the batch
/// simulator's per-CPU clones (AVX-512, AVX2, baseline) run one source at their width.
/// Other compilers get a plain array (the same results, scalar speed).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "amcd/model/state.hpp"  // AMCD_PHYSICS

#if defined(__GNUC__) || defined(__clang__)
/// 1 where the compiler has vector extensions (GCC, Clang): Pack's storage is a vector type;
/// 0 elsewhere: a plain array.
#define AMCD_VECTOR_EXTENSIONS 1
#else
/// 1 where the compiler has vector extensions (GCC, Clang): Pack's storage is a vector type;
/// 0 elsewhere: a plain array.
#define AMCD_VECTOR_EXTENSIONS 0
#endif

namespace amcd {

// Plain-scalar forms of the mask helpers (double, ceres::Jet: a branch is a bool).
/// mask ? if_true : if_false, for a plain scalar (double, ceres::Jet); a Pack has its own.
template <class T>
AMCD_PHYSICS T select(bool mask, const T& if_true, const T& if_false) {
  return mask ? if_true : if_false;
}
/// The mask itself: a plain scalar's one lane.
AMCD_PHYSICS bool any(bool mask) { return mask; }
/// if (mask) target = value: a branch for a plain scalar (as the listing's IF), a blend for a Pack.
template <class T>
AMCD_PHYSICS void assign_where(bool mask, T& target, const T& value) {
  if (mask) target = value;
}
/// The mask itself: a plain scalar's one lane.
AMCD_PHYSICS bool all(bool mask) { return mask; }

template <int N>
struct Mask;

#if AMCD_VECTOR_EXTENSIONS
/// Pack's storage types: the compiler's vector extensions.
namespace detail {
/// The compiler's vector of N doubles (Vector), and of N 64-bit lane masks (Bits), specialized
/// for N = 1, 2, 4, 8, 16 by AMCD_VECTOR_OF (literal sizes: GCC does not take a vector_size
/// that depends on a template parameter).
template <int N>
struct VectorOf;
/// Specializes VectorOf for n lanes: Vector, n doubles; Bits, n 64-bit integers (8*n bytes each).
#define AMCD_VECTOR_OF(n)                                                     \
  template <>                                                                 \
  struct VectorOf<n> {                                                        \
    typedef double Vector __attribute__((vector_size(8 * n)));                \
    typedef std::int64_t Bits __attribute__((vector_size(8 * n)));            \
  };
AMCD_VECTOR_OF(1)
AMCD_VECTOR_OF(2)
AMCD_VECTOR_OF(4)
AMCD_VECTOR_OF(8)
AMCD_VECTOR_OF(16)
#undef AMCD_VECTOR_OF
}  // namespace detail
#endif

/// N doubles, one per lane. Converts implicitly from double (broadcast), as the physics
/// mixes packs with double constants.
template <int N>
struct Pack {
  static_assert(N >= 1 && (N & (N - 1)) == 0, "lanes: a power of two");
  static constexpr int kLanes = N;  ///< N, the lanes (a power of two)
#if AMCD_VECTOR_EXTENSIONS
  using Vector = typename detail::VectorOf<N>::Vector;  ///< the compiler's vector of N doubles
  using Bits = typename detail::VectorOf<N>::Bits;      ///< the compiler's vector of N 64-bit lane masks
#endif
  // Lane storage, N doubles.
#if AMCD_VECTOR_EXTENSIONS
  Vector v;  ///< the lanes' values, N doubles
#else
  double v[N];  ///< the lanes' values, N doubles
#endif

  Pack() = default;  ///< uninitialized as a double; Pack{} is zero
  /// Every lane set to x (broadcast; implicit, as the physics mixes packs with double constants).
  AMCD_PHYSICS Pack(double x) {  // NOLINT: broadcast, implicit like a double constant
    for (int i = 0; i < N; ++i) v[i] = x;
  }
  AMCD_PHYSICS double operator[](int lane) const { return v[lane]; }  ///< lane `lane`'s value (0..N-1)
  AMCD_PHYSICS void set(int lane, double x) { v[lane] = x; }  ///< sets lane `lane` (0..N-1) to x

  AMCD_PHYSICS Pack& operator+=(const Pack& b) { return *this = *this + b; }  ///< lane-wise *this = *this + b
  AMCD_PHYSICS Pack& operator-=(const Pack& b) { return *this = *this - b; }  ///< lane-wise *this = *this - b
  AMCD_PHYSICS Pack& operator*=(const Pack& b) { return *this = *this * b; }  ///< lane-wise *this = *this * b
  AMCD_PHYSICS Pack& operator/=(const Pack& b) { return *this = *this / b; }  ///< lane-wise *this = *this / b
};

/// One flag per lane (the result of a comparison).
template <int N>
struct Mask {
#if AMCD_VECTOR_EXTENSIONS
  typename Pack<N>::Bits m;  ///< 0 or all ones per lane
  AMCD_PHYSICS bool operator[](int lane) const { return m[lane] != 0; }  ///< lane `lane`'s flag (0..N-1)
  AMCD_PHYSICS void set(int lane, bool b) { m[lane] = b ? -1 : 0; }  ///< sets lane `lane`'s flag (0..N-1)
#else
  bool m[N];  ///< one flag per lane
  AMCD_PHYSICS bool operator[](int lane) const { return m[lane]; }  ///< lane `lane`'s flag (0..N-1)
  AMCD_PHYSICS void set(int lane, bool b) { m[lane] = b; }  ///< sets lane `lane`'s flag (0..N-1)
#endif
  Mask() = default;  ///< uninitialized as a bool; Mask{} is all false
  /// Every lane's flag set to b (broadcast, as a bool flag).
  AMCD_PHYSICS Mask(bool b) {  // NOLINT: broadcast, as a bool flag
    for (int i = 0; i < N; ++i) set(i, b);
  }
};

#if AMCD_VECTOR_EXTENSIONS
/// Defines the lane-wise `a op b` of two packs (+ - * /), a Pack.
#define AMCD_PACK_BINARY(op)                                                                         \
  template <int N>                                                                                   \
  AMCD_PHYSICS Pack<N> operator op(const Pack<N>& a, const Pack<N>& b) {                            \
    Pack<N> r;                                                                                       \
    r.v = a.v op b.v;                                                                                \
    return r;                                                                                        \
  }
/// Defines the lane-wise comparison `a op b` of two packs (< > <= >= == !=), a Mask.
#define AMCD_PACK_COMPARE(op)                                                                        \
  template <int N>                                                                                   \
  AMCD_PHYSICS Mask<N> operator op(const Pack<N>& a, const Pack<N>& b) {                            \
    Mask<N> r;                                                                                       \
    r.m = (typename Pack<N>::Bits)(a.v op b.v);                                                      \
    return r;                                                                                        \
  }
#else
/// Defines the lane-wise `a op b` of two packs (+ - * /), a Pack.
#define AMCD_PACK_BINARY(op)                                                                         \
  template <int N>                                                                                   \
  AMCD_PHYSICS Pack<N> operator op(const Pack<N>& a, const Pack<N>& b) {                            \
    Pack<N> r;                                                                                       \
    for (int i = 0; i < N; ++i) r.v[i] = a.v[i] op b.v[i];                                           \
    return r;                                                                                        \
  }
/// Defines the lane-wise comparison `a op b` of two packs (< > <= >= == !=), a Mask.
#define AMCD_PACK_COMPARE(op)                                                                        \
  template <int N>                                                                                   \
  AMCD_PHYSICS Mask<N> operator op(const Pack<N>& a, const Pack<N>& b) {                            \
    Mask<N> r;                                                                                       \
    for (int i = 0; i < N; ++i) r.m[i] = a.v[i] op b.v[i];                                           \
    return r;                                                                                        \
  }
#endif

/// Lane-wise arithmetic of two packs: each lane's IEEE double a + b, a - b, a * b, a / b.
///@{
AMCD_PACK_BINARY(+)
AMCD_PACK_BINARY(-)
AMCD_PACK_BINARY(*)
AMCD_PACK_BINARY(/)
///@}
/// Lane-wise comparisons of two packs: a Mask, each lane's a < b, a > b, a <= b, a >= b, a == b,
/// a != b (false for a NaN but in !=).
///@{
AMCD_PACK_COMPARE(<)
AMCD_PACK_COMPARE(>)
AMCD_PACK_COMPARE(<=)
AMCD_PACK_COMPARE(>=)
AMCD_PACK_COMPARE(==)
AMCD_PACK_COMPARE(!=)
///@}
#undef AMCD_PACK_BINARY
#undef AMCD_PACK_COMPARE

/// Defines `a op b` of a pack and a double (either side): the double broadcast to every lane,
/// then the lane-wise operation of two packs.
#define AMCD_PACK_MIXED(op)                                                                          \
  template <int N>                                                                                   \
  AMCD_PHYSICS auto operator op(const Pack<N>& a, double b) { return a op Pack<N>(b); }             \
  template <int N>                                                                                   \
  AMCD_PHYSICS auto operator op(double a, const Pack<N>& b) { return Pack<N>(a) op b; }
/// A pack and a double, either side: the double broadcast to every lane, then the lane-wise
/// + - * / (a Pack) or < > <= >= == != (a Mask).
///@{
AMCD_PACK_MIXED(+)
AMCD_PACK_MIXED(-)
AMCD_PACK_MIXED(*)
AMCD_PACK_MIXED(/)
AMCD_PACK_MIXED(<)
AMCD_PACK_MIXED(>)
AMCD_PACK_MIXED(<=)
AMCD_PACK_MIXED(>=)
AMCD_PACK_MIXED(==)
AMCD_PACK_MIXED(!=)
///@}
#undef AMCD_PACK_MIXED

/// Lane-wise -a: the sign flipped, as the scalar -x.
template <int N>
AMCD_PHYSICS Pack<N> operator-(const Pack<N>& a) {
  Pack<N> r;
#if AMCD_VECTOR_EXTENSIONS
  r.v = -a.v;
#else
  for (int i = 0; i < N; ++i) r.v[i] = -a.v[i];
#endif
  return r;
}

/// Lane-wise a and b (both sides evaluated: they are plain values).
template <int N>
AMCD_PHYSICS Mask<N> operator&&(const Mask<N>& a, const Mask<N>& b) {
  Mask<N> r;
#if AMCD_VECTOR_EXTENSIONS
  r.m = a.m & b.m;
#else
  for (int i = 0; i < N; ++i) r.m[i] = a.m[i] && b.m[i];
#endif
  return r;
}
/// Lane-wise a or b (both sides evaluated).
template <int N>
AMCD_PHYSICS Mask<N> operator||(const Mask<N>& a, const Mask<N>& b) {
  Mask<N> r;
#if AMCD_VECTOR_EXTENSIONS
  r.m = a.m | b.m;
#else
  for (int i = 0; i < N; ++i) r.m[i] = a.m[i] || b.m[i];
#endif
  return r;
}

/// Lane-wise not a.
template <int N>
AMCD_PHYSICS Mask<N> operator!(const Mask<N>& a) {
  Mask<N> r;
#if AMCD_VECTOR_EXTENSIONS
  r.m = ~a.m;
#else
  for (int i = 0; i < N; ++i) r.m[i] = !a.m[i];
#endif
  return r;
}

/// Lane-wise: mask ? if_true : if_false (the bits of the chosen value).
template <int N>
AMCD_PHYSICS Pack<N> select(const Mask<N>& mask, const Pack<N>& if_true, const Pack<N>& if_false) {
  Pack<N> r;
#if AMCD_VECTOR_EXTENSIONS
  using Bits = typename Pack<N>::Bits;
  using Vector = typename Pack<N>::Vector;
  r.v = (Vector)((mask.m & (Bits)if_true.v) | (~mask.m & (Bits)if_false.v));
#else
  for (int i = 0; i < N; ++i) r.v[i] = mask.m[i] ? if_true.v[i] : if_false.v[i];
#endif
  return r;
}
/// Lane-wise: mask ? if_true : if_false, of two masks.
template <int N>
AMCD_PHYSICS Mask<N> select(const Mask<N>& mask, const Mask<N>& if_true, const Mask<N>& if_false) {
  return (mask && if_true) || (!mask && if_false);
}

/// Lane-wise: target = value where the mask is set (a blend, no branch).
template <int N>
AMCD_PHYSICS void assign_where(const Mask<N>& mask, Pack<N>& target, const Pack<N>& value) {
  target = select(mask, value, target);
}

/// True if any lane's flag is set.
template <int N>
AMCD_PHYSICS bool any(const Mask<N>& mask) {
  for (int i = 0; i < N; ++i)
    if (mask[i]) return true;
  return false;
}
/// True if every lane's flag is set.
template <int N>
AMCD_PHYSICS bool all(const Mask<N>& mask) {
  for (int i = 0; i < N; ++i)
    if (!mask[i]) return false;
  return true;
}

/// |x|: the sign bit cleared, as std::abs(double) does (so -0.0 gives +0.0, NaN stays NaN).
template <int N>
AMCD_PHYSICS Pack<N> abs(const Pack<N>& a) {
  Pack<N> r;
#if AMCD_VECTOR_EXTENSIONS
  using Bits = typename Pack<N>::Bits;
  using Vector = typename Pack<N>::Vector;
  r.v = (Vector)((Bits)a.v & ~(Bits)Pack<N>(-0.0).v);
#else
  for (int i = 0; i < N; ++i) r.v[i] = std::abs(a.v[i]);
#endif
  return r;
}

/// Lane-wise square root, correctly rounded per lane (IEEE), as std::sqrt.
template <int N>
AMCD_PHYSICS Pack<N> sqrt(const Pack<N>& a) {
  Pack<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::sqrt(a.v[i]);
  return r;
}

/// Lane-wise sin (rad) by the scalar std::sin, lane by lane: the same bits as a scalar run.
template <int N>
AMCD_PHYSICS Pack<N> sin(const Pack<N>& a) {
  double in[N], out[N];
  std::memcpy(in, &a.v, sizeof in);
  for (int i = 0; i < N; ++i) out[i] = std::sin(in[i]);
  Pack<N> r;
  std::memcpy(&r.v, out, sizeof out);
  return r;
}
/// Lane-wise cos (rad) by the scalar std::cos, lane by lane: the same bits as a scalar run.
template <int N>
AMCD_PHYSICS Pack<N> cos(const Pack<N>& a) {
  double in[N], out[N];
  std::memcpy(in, &a.v, sizeof in);
  for (int i = 0; i < N; ++i) out[i] = std::cos(in[i]);
  Pack<N> r;
  std::memcpy(&r.v, out, sizeof out);
  return r;
}

/// sin(x) and cos(x) (the scalar form, which GCC merges into one sincos call).
template <class T>
AMCD_PHYSICS void sin_cos(const T& x, T& sine, T& cosine) {
  using std::cos;
  using std::sin;
  sine = sin(x);
  cosine = cos(x);
}
/// sin(x) and cos(x) of a pack, lane by lane with the scalar library calls.
template <int N>
AMCD_PHYSICS void sin_cos(const Pack<N>& x, Pack<N>& sine, Pack<N>& cosine) {
  double in[N], s[N], c[N];
  std::memcpy(in, &x.v, sizeof in);
  for (int i = 0; i < N; ++i) {
    s[i] = std::sin(in[i]);
    c[i] = std::cos(in[i]);
  }
  std::memcpy(&sine.v, s, sizeof s);
  std::memcpy(&cosine.v, c, sizeof c);
}

/// True for `Pack<N>`, false for any other type.
template <class T>
inline constexpr bool is_pack_v = false;
/// True: `Pack<N>` is a pack.
template <int N>
inline constexpr bool is_pack_v<Pack<N>> = true;

/// The mask type of a scalar: bool for double and ceres::Jet, `Mask<N>` for `Pack<N>`.
template <class T>
struct MaskOf {
  using type = bool;  ///< a plain scalar's branch is a bool
};
/// The mask type of `Pack<N>`: `Mask<N>`.
template <int N>
struct MaskOf<Pack<N>> {
  using type = Mask<N>;  ///< one flag per lane
};
/// MaskOf's type: bool for double and ceres::Jet, `Mask<N>` for `Pack<N>`.
template <class T>
using mask_t = typename MaskOf<T>::type;

}  // namespace amcd
