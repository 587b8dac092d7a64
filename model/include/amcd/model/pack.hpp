// A SIMD pack of N doubles, one simulation case per lane, for running the physics (written
// once, templated on its scalar) on a batch of cases in lock-step (batch_simulator.hpp).
//
// Every operation is the lane-wise IEEE double operation the scalar code performs (+ - * /,
// comparisons, |x| as the sign bit cleared), so a lane's bits equal the scalar run's when
// the code is compiled without contraction (-ffp-contract=off, carried by amcd::model).
// Transcendental functions are the scalar std:: calls, lane by lane, for the same reason.
//
// Branches on a value become masks: the helpers below (select, any, and the comparisons
// returning a Mask) have a plain-bool form for double and ceres::Jet, so one source serves
// the three scalars. The storage is the compiler's vector extension (GCC, Clang): the
// instruction set is the one of the function the code is inlined into, so the batch
// simulator's per-CPU clones (AVX-512, AVX2, baseline) run one source at their width.
// Other compilers get a plain array (the same results, scalar speed).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "amcd/model/state.hpp"  // AMCD_PHYSICS

#if defined(__GNUC__) || defined(__clang__)
#define AMCD_VECTOR_EXTENSIONS 1
#else
#define AMCD_VECTOR_EXTENSIONS 0
#endif

namespace amcd {

// Plain-scalar forms of the mask helpers (double, ceres::Jet: a branch is a bool).
template <class T>
AMCD_PHYSICS T select(bool mask, const T& if_true, const T& if_false) {
  return mask ? if_true : if_false;
}
AMCD_PHYSICS bool any(bool mask) { return mask; }
/// if (mask) target = value: a branch for a plain scalar (as the listing's IF), a blend for a Pack.
template <class T>
AMCD_PHYSICS void assign_where(bool mask, T& target, const T& value) {
  if (mask) target = value;
}
AMCD_PHYSICS bool all(bool mask) { return mask; }

template <int N>
struct Mask;

#if AMCD_VECTOR_EXTENSIONS
namespace detail {
// The compiler's vector of N doubles, and of N 64-bit lane masks (literal sizes: GCC does not
// take a vector_size that depends on a template parameter).
template <int N>
struct VectorOf;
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
  static constexpr int kLanes = N;
#if AMCD_VECTOR_EXTENSIONS
  using Vector = typename detail::VectorOf<N>::Vector;
  using Bits = typename detail::VectorOf<N>::Bits;
#endif
  // Lane storage, N doubles.
#if AMCD_VECTOR_EXTENSIONS
  Vector v;
#else
  double v[N];
#endif

  Pack() = default;  // uninitialized as a double; Pack{} is zero
  AMCD_PHYSICS Pack(double x) {  // NOLINT: broadcast, implicit like a double constant
    for (int i = 0; i < N; ++i) v[i] = x;
  }
  AMCD_PHYSICS double operator[](int lane) const { return v[lane]; }
  AMCD_PHYSICS void set(int lane, double x) { v[lane] = x; }

  AMCD_PHYSICS Pack& operator+=(const Pack& b) { return *this = *this + b; }
  AMCD_PHYSICS Pack& operator-=(const Pack& b) { return *this = *this - b; }
  AMCD_PHYSICS Pack& operator*=(const Pack& b) { return *this = *this * b; }
  AMCD_PHYSICS Pack& operator/=(const Pack& b) { return *this = *this / b; }
};

/// One flag per lane (the result of a comparison).
template <int N>
struct Mask {
#if AMCD_VECTOR_EXTENSIONS
  typename Pack<N>::Bits m;  // 0 or all ones per lane
  AMCD_PHYSICS bool operator[](int lane) const { return m[lane] != 0; }
  AMCD_PHYSICS void set(int lane, bool b) { m[lane] = b ? -1 : 0; }
#else
  bool m[N];
  AMCD_PHYSICS bool operator[](int lane) const { return m[lane]; }
  AMCD_PHYSICS void set(int lane, bool b) { m[lane] = b; }
#endif
  Mask() = default;  // uninitialized as a bool; Mask{} is all false
  AMCD_PHYSICS Mask(bool b) {  // NOLINT: broadcast, as a bool flag
    for (int i = 0; i < N; ++i) set(i, b);
  }
};

#if AMCD_VECTOR_EXTENSIONS
#define AMCD_PACK_BINARY(op)                                                                         \
  template <int N>                                                                                   \
  AMCD_PHYSICS Pack<N> operator op(const Pack<N>& a, const Pack<N>& b) {                            \
    Pack<N> r;                                                                                       \
    r.v = a.v op b.v;                                                                                \
    return r;                                                                                        \
  }
#define AMCD_PACK_COMPARE(op)                                                                        \
  template <int N>                                                                                   \
  AMCD_PHYSICS Mask<N> operator op(const Pack<N>& a, const Pack<N>& b) {                            \
    Mask<N> r;                                                                                       \
    r.m = (typename Pack<N>::Bits)(a.v op b.v);                                                      \
    return r;                                                                                        \
  }
#else
#define AMCD_PACK_BINARY(op)                                                                         \
  template <int N>                                                                                   \
  AMCD_PHYSICS Pack<N> operator op(const Pack<N>& a, const Pack<N>& b) {                            \
    Pack<N> r;                                                                                       \
    for (int i = 0; i < N; ++i) r.v[i] = a.v[i] op b.v[i];                                           \
    return r;                                                                                        \
  }
#define AMCD_PACK_COMPARE(op)                                                                        \
  template <int N>                                                                                   \
  AMCD_PHYSICS Mask<N> operator op(const Pack<N>& a, const Pack<N>& b) {                            \
    Mask<N> r;                                                                                       \
    for (int i = 0; i < N; ++i) r.m[i] = a.v[i] op b.v[i];                                           \
    return r;                                                                                        \
  }
#endif

AMCD_PACK_BINARY(+)
AMCD_PACK_BINARY(-)
AMCD_PACK_BINARY(*)
AMCD_PACK_BINARY(/)
AMCD_PACK_COMPARE(<)
AMCD_PACK_COMPARE(>)
AMCD_PACK_COMPARE(<=)
AMCD_PACK_COMPARE(>=)
AMCD_PACK_COMPARE(==)
AMCD_PACK_COMPARE(!=)
#undef AMCD_PACK_BINARY
#undef AMCD_PACK_COMPARE

// Mixed with a double constant: the constant broadcast, then the lane-wise operation.
#define AMCD_PACK_MIXED(op)                                                                          \
  template <int N>                                                                                   \
  AMCD_PHYSICS auto operator op(const Pack<N>& a, double b) { return a op Pack<N>(b); }             \
  template <int N>                                                                                   \
  AMCD_PHYSICS auto operator op(double a, const Pack<N>& b) { return Pack<N>(a) op b; }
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
#undef AMCD_PACK_MIXED

template <int N>
AMCD_PHYSICS Pack<N> operator-(const Pack<N>& a) {  // the sign flipped, as the scalar -x
  Pack<N> r;
#if AMCD_VECTOR_EXTENSIONS
  r.v = -a.v;
#else
  for (int i = 0; i < N; ++i) r.v[i] = -a.v[i];
#endif
  return r;
}

// Lane-wise and, or (both sides evaluated: they are plain values).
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
template <int N>
AMCD_PHYSICS Mask<N> select(const Mask<N>& mask, const Mask<N>& if_true, const Mask<N>& if_false) {
  return (mask && if_true) || (!mask && if_false);
}

template <int N>
AMCD_PHYSICS void assign_where(const Mask<N>& mask, Pack<N>& target, const Pack<N>& value) {
  target = select(mask, value, target);
}

template <int N>
AMCD_PHYSICS bool any(const Mask<N>& mask) {
  for (int i = 0; i < N; ++i)
    if (mask[i]) return true;
  return false;
}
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

template <int N>
AMCD_PHYSICS Pack<N> sqrt(const Pack<N>& a) {  // correctly rounded per lane (IEEE), as std::sqrt
  Pack<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = std::sqrt(a.v[i]);
  return r;
}

// sin and cos lane by lane with the scalar library calls: the same bits as a scalar run.
template <int N>
AMCD_PHYSICS Pack<N> sin(const Pack<N>& a) {
  double in[N], out[N];
  std::memcpy(in, &a.v, sizeof in);
  for (int i = 0; i < N; ++i) out[i] = std::sin(in[i]);
  Pack<N> r;
  std::memcpy(&r.v, out, sizeof out);
  return r;
}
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

/// True for Pack<N>.
template <class T>
inline constexpr bool is_pack_v = false;
template <int N>
inline constexpr bool is_pack_v<Pack<N>> = true;

/// The mask type of a scalar: bool for double and ceres::Jet, Mask<N> for Pack<N>.
template <class T>
struct MaskOf {
  using type = bool;
};
template <int N>
struct MaskOf<Pack<N>> {
  using type = Mask<N>;
};
template <class T>
using mask_t = typename MaskOf<T>::type;

}  // namespace amcd
