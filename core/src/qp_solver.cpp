// Dual active-set QP solver of Goldfarb & Idnani (1983), "A numerically stable dual method for
// solving strictly convex quadratic programs", Math. Programming 27:1-33. docs/qp.md explains it.
//
// Every constraint is written nᵀx ≥ b: the lower side of row i is (c_i, l_i), its upper side
// (-c_i, -u_i); a bound is a signed unit vector. The working set W holds at most one side of each
// row. With H = L Lᵀ and N the matrix of the normals in W,
//
//   J = L⁻ᵀ Q,   Qᵀ L⁻¹ N = [R; 0]   (R upper triangular, q×q),
//
// so H⁻¹ = J Jᵀ, the primal step direction for a new normal n is z = J₂ J₂ᵀ n and the dual one
// r = R⁻¹ J₁ᵀ n (J₁: first q columns of J, J₂: the rest). J and R are updated when a constraint
// enters W (one Householder reflection of J₂) or leaves it (Givens rotations), never recomputed
// within a solve. J and R live in an np×np block (np = n rounded up to 4, zero padding) and the solve
// is instantiated per np up to 32, so the loops over J's columns have compile-time trip counts; the
// kernels are plain loops on raw columns with no dynamic-size temporaries, and the products with J
// and C keep their partial sums in vector registers (vector-extension packs, as wide as the build
// has: eight doubles with AVX-512) across all columns.
//
// A warm start on a new H or C first tries the previous W as it is (solve_working_set_directly):
// its own KKT system, factorised once, without J; only when that answer fails the KKT checks does
// the solve build J and R and re-add W.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "duet/qp.hpp"

namespace duet::qp {
namespace {

// [NUMERIC] after this many updates (reflections, rotations) of the same J, the next solve rebuilds
// it from H (the orthogonality of Q degrades by about one rounding error per update)
constexpr int kRefactorAfterUpdates = 20000;

// [NUMERIC] the direct solve of a working set (Solver::solve_working_set_directly) accepts a row of W
// only when its squared distance from the rows before it, in H's metric, is above this fraction of
// its squared length (a distance above 1e-3 of the length)
constexpr double kDirectPivot = 1e-6;

// [NUMERIC] the float scan (Solver::float_scan_rows) verifies in double at most this many rows whose
// upper bound says "maybe violated" before it leaves the call to the double scan
constexpr int kFloatScanRetries = 8;

// n rounded up to a multiple of 4: the leading dimension of J and R
constexpr int pad4(int n) { return (n + 3) & ~3; }

// the length of a loop over J's rows or columns: NP in a solve instantiated for it, else np
template <int NP>
constexpr int len(int np) {
  return NP > 0 ? NP : np;
}

// A Givens rotation [c s; -s c] that maps (a, b) to (h, 0).
struct Givens {
  double c = 1.0, s = 0.0, h = 0.0;
};
inline Givens givens(double a, double b) {
  Givens G;
  const double scale = std::abs(a) + std::abs(b);
  G.h = a;
  // [NUMERIC] below 1e-280 the pair is treated as zero: subnormal inputs would give a rotation
  // that is not orthogonal (c² + s² ≠ 1) and corrupt J Jᵀ = H⁻¹
  if (scale < 1e-280) return G;
  const double as = a / scale, bs = b / scale;
  const double r = std::sqrt(as * as + bs * bs);
  G.c = as / r;
  G.s = bs / r;
  G.h = scale * r;
  return G;
}

// columns a, b of J (length np) <- (c·a + s·b, -s·a + c·b): J' = J G keeps J Jᵀ = H⁻¹
template <int NP>
inline void rotate_columns(double* a, double* b, int np, const Givens& G) {
  const int n = len<NP>(np);
  for (int i = 0; i < n; ++i) {
    const double ai = a[i], bi = b[i];
    a[i] = G.c * ai + G.s * bi;
    b[i] = G.c * bi - G.s * ai;
  }
}

// no NaN and no ±∞ in a[0..n) (one vectorisable pass, no early exit)
inline bool all_finite(const double* a, std::ptrdiff_t n) {
  // a·0 is 0 for a finite a and NaN for ±∞ or NaN; eight sums keep the pass vectorisable
  double acc[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  std::ptrdiff_t i = 0;
  for (; i + 8 <= n; i += 8) {
    for (int k = 0; k < 8; ++k) acc[k] += a[i + k] * 0.0;
  }
  for (; i < n; ++i) acc[0] += a[i] * 0.0;
  double sum = 0.0;
  for (int k = 0; k < 8; ++k) sum += acc[k];
  return sum == 0.0;
}

// aᵀb with four accumulators (the compiler may not reassociate a single sum)
inline double dot(const double* a, const double* b, int n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; ++i) s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

// y += α x
inline void axpy(double alpha, const double* x, double* y, int n) {
  for (int i = 0; i < n; ++i) y[i] += alpha * x[i];
}

// y(i0:i1) += Sign·Σ_{k0≤k<k1} A(r, k) X(i0:i1, k), with A and X column-major (leading dimension
// ld): the left-looking update of the Cholesky factors and of J = L⁻ᵀ, four columns of X per pass
template <int Sign = -1>
inline void update_from_left_columns(const double* X, const double* A, int r, int ld, int k0, int k1, int i0, int i1,
                                     double* y) {
  const auto col = [ld](const double* M, int k) { return M + static_cast<std::ptrdiff_t>(k) * ld; };
  int k = k0;
  for (; k + 4 <= k1; k += 4) {
    const double* X0 = col(X, k);
    const double* X1 = col(X, k + 1);
    const double* X2 = col(X, k + 2);
    const double* X3 = col(X, k + 3);
    const double a0 = col(A, k)[r], a1 = col(A, k + 1)[r], a2 = col(A, k + 2)[r], a3 = col(A, k + 3)[r];
    for (int i = i0; i < i1; ++i) {
      const double sum = (a0 * X0[i] + a1 * X1[i]) + (a2 * X2[i] + a3 * X3[i]);
      if constexpr (Sign < 0) {
        y[i] -= sum;
      } else {
        y[i] += sum;
      }
    }
  }
  for (; k < k1; ++k) axpy(Sign * col(A, k)[r], col(X, k) + i0, y + i0, i1 - i0);
}

// y = A(:, c0:c1) x(c0:c1) for a column-major A with `rows` rows and leading dimension lda: four
// columns per pass over y (the run-time-size solve, and H x in finish)
inline void gemv_axpy(const double* A, int lda, int rows, int c0, int c1, const double* x, double* y) {
  const int r = rows;
  for (int i = 0; i < r; ++i) y[i] = 0.0;
  int c = c0;
  for (; c + 4 <= c1; c += 4) {
    const double* A0 = A + static_cast<std::ptrdiff_t>(c) * lda;
    const double* A1 = A0 + lda;
    const double* A2 = A1 + lda;
    const double* A3 = A2 + lda;
    const double x0 = x[c], x1 = x[c + 1], x2 = x[c + 2], x3 = x[c + 3];
    for (int i = 0; i < r; ++i) y[i] += (x0 * A0[i] + x1 * A1[i]) + (x2 * A2[i] + x3 * A3[i]);
  }
  for (; c < c1; ++c) {
    const double* Ac = A + static_cast<std::ptrdiff_t>(c) * lda;
    const double xc = x[c];
    for (int i = 0; i < r; ++i) y[i] += xc * Ac[i];
  }
}

// d_k = A(0:len, k)ᵀ x for the four columns A0 … A3, in one pass sharing the loads of x
inline void dot4(const double* A0, const double* A1, const double* A2, const double* A3, const double* x, int len,
                 double d[4]) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  for (int i = 0; i < len; ++i) {
    const double xi = x[i];
    s0 += A0[i] * xi;
    s1 += A1[i] * xi;
    s2 += A2[i] * xi;
    s3 += A3[i] * xi;
  }
  d[0] = s0;
  d[1] = s1;
  d[2] = s2;
  d[3] = s3;
}

// y = Aᵀx for the np×np column-major A (leading dimension np, a multiple of 4): four columns at a
// time (the run-time-size solve)
inline void gemv_t_dots(const double* A, int np, const double* x, double* y) {
  for (int c = 0; c < np; c += 4) {
    const double* A0 = A + static_cast<std::ptrdiff_t>(c) * np;
    dot4(A0, A0 + np, A0 + 2 * np, A0 + 3 * np, x, np, y + c);
  }
}

// Packs of W doubles in one register (GCC/Clang vector extensions): the row-blocked products keep
// their accumulators in registers, which the axpy form above cannot for C's 50-odd rows. W = 2 is an
// SSE2 register (Pack); the kernels over C's rows and the products with J take the widest the build
// has, kWide = 8 with AVX-512, 4 with AVX, else 2. Rows go in packs of W, pack j at row
// o_j = min(jW, m − W): the last pack ends at row m and overlaps the one before when W does not
// divide m, its first rows computed twice to the same bits. Each row keeps one lane across all
// columns, so the sums (and every result) are the same whatever W.
template <int W>
struct VecOf;
template <>
struct VecOf<2> {
  using type = double __attribute__((vector_size(16)));
};
template <>
struct VecOf<4> {
  using type = double __attribute__((vector_size(32)));
};
template <>
struct VecOf<8> {
  using type = double __attribute__((vector_size(64)));
};
template <int W>
using Vec = typename VecOf<W>::type;
using Pack = Vec<2>;
#if defined(__AVX512F__)
constexpr int kWide = 8;
#elif defined(__AVX__)
constexpr int kWide = 4;
#else
constexpr int kWide = 2;
#endif
// packs held in registers across the columns by one pass: 13 (26 accumulators would not fit 16
// SSE or AVX registers beside the broadcast x_c and the loads)
constexpr int kPacksPerPass = 13;

template <int W>
inline Vec<W> load_vec(const double* a) {
  Vec<W> v;
  std::memcpy(&v, a, sizeof v);
  return v;
}
template <int W>
inline void store_vec(double* a, Vec<W> v) {
  std::memcpy(a, &v, sizeof v);
}
template <int W>
inline Vec<W> splat(double a) {
  return Vec<W>{} + a;
}
template <class V>
inline V max_vec(V a, V b) {
  return a > b ? a : b;
}
// the number of doubles in a pack
template <class V>
constexpr int lanes = static_cast<int>(sizeof(V) / sizeof(double));

// The signed excess of v over the thresholds lo, hi: max(lo - v, v - hi), > 0 when v is outside
template <class V>
inline V excess_over(V lo, V hi, V v) {
  return max_vec(lo - v, v - hi);
}
inline double excess_over(double lo, double hi, double v) { return std::max(lo - v, v - hi); }

// The largest scaled excess seen so far and the first entry of the group of the scan it was found
// in; a group takes over only when its largest is strictly larger, so the first of equal maxima is
// kept (most_violated searches that group for it)
struct ScanBest {
  double value = 0.0;
  int first = 0;
  template <class V>
  void take(V group_max, int group_first) {
    double v = group_max[0];
    for (int l = 1; l < lanes<V>; ++l) v = std::max(v, group_max[l]);
    if (v > value) {
      value = v;
      first = group_first;
    }
  }
  void take(double group_max, int group_first) { take(splat<2>(group_max), group_first); }
};

// f(std::integral_constant<int, K>{}, j0) for groups of K ≤ kPacksPerPass consecutive packs
// j0 … j0 + K − 1 that cover the `packs` packs (K a compile-time trip count for every group)
template <int Max, class F>
inline void with_count(int k, F&& f) {
  if constexpr (Max >= 1) {
    if (k == Max) {
      f(std::integral_constant<int, Max>{});
    } else {
      with_count<Max - 1>(k, f);
    }
  }
}
template <class F>
inline void for_pack_groups(int packs, F&& f) {
  int j = 0;
  for (; j + kPacksPerPass <= packs; j += kPacksPerPass) f(std::integral_constant<int, kPacksPerPass>{}, j);
  if (j < packs) with_count<kPacksPerPass - 1>(packs - j, [&](auto count) { f(count, j); });
}

// f(std::integral_constant<int, W>{}) with the widest W ≤ kWide for which m ≥ W (m ≥ 2)
template <class F>
inline void with_row_width(int m, F&& f) {
  if constexpr (kWide >= 8) {
    if (m >= 8) return f(std::integral_constant<int, 8>{});
  }
  if constexpr (kWide >= 4) {
    if (m >= 4) return f(std::integral_constant<int, 4>{});
  }
  f(std::integral_constant<int, 2>{});
}

// The first rows of the packs j0 … j0 + K − 1 of m rows in off; returns the last one's offset from
// the first: only the last pack of all can start before j·W, so the others are off[0] + W·k and the
// loads go as offsets from one pointer
template <int W, int K>
inline int pack_rows(int j0, int m, int (&off)[K]) {
#pragma GCC unroll 16
  for (int k = 0; k < K; ++k) off[k] = std::min((j0 + k) * W, m - W);
  return off[K - 1] - off[0];
}

// The scan's packs j0 … j0 + K − 1 in one pass: s = C x with K accumulators over all n columns (C
// column-major, leading dimension m), then the scaled excess of each row over its thresholds,
// max(lo − s/‖c‖, s/‖c‖ − hi, 0)·free, into cand, and the group's largest into `best`.
template <int W, int K>
inline void scan_rows(const double* C, int m, int n, const double* x, const double* scale, const double* lo,
                      const double* hi, const double* free, double* s, double* cand, int j0, ScanBest& best) {
  using V = Vec<W>;
  int off[K];
  const int last = pack_rows<W>(j0, m, off);
  V acc[K];
#pragma GCC unroll 16
  for (int k = 0; k < K; ++k) acc[k] = V{};
  for (int c = 0; c < n; ++c) {
    const V xc = splat<W>(x[c]);
    const double* Cc = C + static_cast<std::ptrdiff_t>(c) * m + off[0];
#pragma GCC unroll 16
    for (int k = 0; k < K - 1; ++k) acc[k] += xc * load_vec<W>(Cc + W * k);
    acc[K - 1] += xc * load_vec<W>(Cc + last);
  }
  V group_max = V{};
#pragma GCC unroll 16
  for (int k = 0; k < K; ++k) {
    const int i = off[k];
    store_vec<W>(s + i, acc[k]);
    const V v = acc[k] * load_vec<W>(scale + i);
    const V excess = max_vec(excess_over(load_vec<W>(lo + i), load_vec<W>(hi + i), v), V{});
    const V e = excess * load_vec<W>(free + i);
    store_vec<W>(cand + i, e);
    group_max = max_vec(group_max, e);
  }
  best.take(group_max, off[0]);
}

// Σ_j C(i, j)² for the rows of the packs j0 … j0 + K − 1 of the column-major m×n C, in registers
// across the columns (the same order of sums as a column-by-column pass)
template <int W, int K>
inline void sum_squares_rows(const double* C, int m, int n, double* sum, int j0) {
  using V = Vec<W>;
  int off[K];
  const int last = pack_rows<W>(j0, m, off);
  V acc[K];
#pragma GCC unroll 16
  for (int k = 0; k < K; ++k) acc[k] = V{};
  for (int c = 0; c < n; ++c) {
    const double* Cc = C + static_cast<std::ptrdiff_t>(c) * m + off[0];
#pragma GCC unroll 16
    for (int k = 0; k < K - 1; ++k) {
      const V v = load_vec<W>(Cc + W * k);
      acc[k] += v * v;
    }
    const V v = load_vec<W>(Cc + last);
    acc[K - 1] += v * v;
  }
#pragma GCC unroll 16
  for (int k = 0; k < K; ++k) store_vec<W>(sum + off[k], acc[k]);
}

// The scan's thresholds of count pairs of sides (l, u), scaled by s when Scaled: with a = l·s and
// b = u·s, lo = a - tol(1 + |a|) and hi = b + tol(1 + |b|). True when every pair is valid: l ≤ u, no
// NaN, l < +∞ and u > -∞, which is exactly u - l ≥ 0 (NaN for a NaN or for equal infinities, and
// never rounded to ≥ 0 from u < l). Two pairs per step, the validity accumulated without branches.
template <bool Scaled>
inline bool side_thresholds(const double* l, const double* u, const double* s, int count, double tol, double* lo,
                            double* hi, double* lower, double* upper) {
  using Mask = long long __attribute__((vector_size(16)));
  const Pack t = splat<2>(tol), one = splat<2>(1.0), zero = splat<2>(0.0);
  const auto abs_pack = [](Pack v) { return max_vec(v, -v); };
  Mask ok = {-1, -1};
  int i = 0;
  for (; i + 2 <= count; i += 2) {
    const Pack L = load_vec<2>(l + i), U = load_vec<2>(u + i);
    ok &= (U - L >= zero);
    Pack a = L, b = U;
    if constexpr (Scaled) {
      const Pack S = load_vec<2>(s + i);
      a = L * S;
      b = U * S;
    }
    store_vec<2>(lo + i, a - t * (one + abs_pack(a)));
    store_vec<2>(hi + i, b + t * (one + abs_pack(b)));
    store_vec<2>(lower + i, L);
    store_vec<2>(upper + i, -U);
  }
  bool valid = ok[0] != 0 && ok[1] != 0;
  for (; i < count; ++i) {
    valid = valid && u[i] - l[i] >= 0.0;
    const double a = Scaled ? l[i] * s[i] : l[i], b = Scaled ? u[i] * s[i] : u[i];
    lo[i] = a - tol * (1.0 + std::abs(a));
    hi[i] = b + tol * (1.0 + std::abs(b));
    lower[i] = l[i];
    upper[i] = -u[i];
  }
  return valid;
}

// Four floats in one SSE register, and two of them (for the conversion to a Pack of doubles)
using FPack = float __attribute__((vector_size(16)));
using FPair = float __attribute__((vector_size(8)));
inline FPack load_fpack(const float* a) {
  FPack v;
  std::memcpy(&v, a, sizeof v);
  return v;
}
inline Pack load_fpair_as_pack(const float* a) {
  FPair v;
  std::memcpy(&v, a, sizeof v);
  return __builtin_convertvector(v, Pack);
}

// v(i0 : i0 + 4B) = Ĉ x in single precision, Ĉ column-major with leading dimension ld (a multiple of 4),
// 4B accumulators in B registers across the n columns
template <int B>
inline void float_product_rows(const float* Cf, int ld, int n, const float* xf, float* vf, int i0) {
  FPack acc[B];
#pragma GCC unroll 16
  for (int k = 0; k < B; ++k) acc[k] = FPack{0.0f, 0.0f, 0.0f, 0.0f};
  const float* Ci = Cf + i0;
  for (int c = 0; c < n; ++c) {
    const float xc = xf[c];
    const FPack xv = FPack{xc, xc, xc, xc};
    const float* Cc = Ci + static_cast<std::ptrdiff_t>(c) * ld;
#pragma GCC unroll 16
    for (int k = 0; k < B; ++k) acc[k] += xv * load_fpack(Cc + 4 * k);
  }
#pragma GCC unroll 16
  for (int k = 0; k < B; ++k) std::memcpy(vf + i0 + 4 * k, &acc[k], sizeof acc[k]);
}

// the widest pack (≤ kWide) whose width divides Rows
template <int Rows>
constexpr int width_dividing() {
  return kWide >= 8 && Rows % 8 == 0 ? 8 : (kWide >= 4 && Rows % 4 == 0 ? 4 : 2);
}

// y = A(:, c0:c1) x(c0:c1) for the NP×NP column-major A of a solve instantiated for NP: Rows rows
// (all NP, or two halves above 24) at a time in registers across the columns, one store at the end
// (each row one lane, summed in column order: the same bits for any pack width)
template <int NP, int Rows = (NP > 24 ? NP / 2 : NP)>
inline void gemv_rows(const double* A, int c0, int c1, const double* x, double* y) {
  static_assert(NP % 4 == 0 && NP % Rows == 0);
  constexpr int W = width_dividing<Rows>();
  using V = Vec<W>;
  for (int i0 = 0; i0 < NP; i0 += Rows) {
    V acc[Rows / W];
#pragma GCC unroll 16
    for (int k = 0; k < Rows / W; ++k) acc[k] = V{};
    for (int c = c0; c < c1; ++c) {
      const V xc = splat<W>(x[c]);
      const double* Ac = A + static_cast<std::ptrdiff_t>(c) * NP + i0;
#pragma GCC unroll 16
      for (int k = 0; k < Rows / W; ++k) acc[k] += xc * load_vec<W>(Ac + W * k);
    }
#pragma GCC unroll 16
    for (int k = 0; k < Rows / W; ++k) store_vec<W>(y + i0 + W * k, acc[k]);
  }
}

// y = Aᵀx for the NP×NP column-major A: four columns at a time (sharing the loads of x), each dot
// product as four partial sums over the entries i ≡ 0, 1, 2, 3 (mod 4), added as (s₀ + s₂) + (s₁ + s₃)
// (in two packs of two where the build has no AVX: the same sums, the same bits)
template <int NP>
inline void gemv_t_cols(const double* A, const double* x, double* y) {
  static_assert(NP % 4 == 0);
  for (int c = 0; c < NP; c += 4) {
    const double* A0 = A + static_cast<std::ptrdiff_t>(c) * NP;
    if constexpr (kWide >= 4) {
      using V = Vec<4>;
      V s[4];
#pragma GCC unroll 4
      for (int k = 0; k < 4; ++k) s[k] = V{};
#pragma GCC unroll 16
      for (int i = 0; i < NP; i += 4) {
        const V xv = load_vec<4>(x + i);
#pragma GCC unroll 4
        for (int k = 0; k < 4; ++k) s[k] += load_vec<4>(A0 + k * NP + i) * xv;
      }
#pragma GCC unroll 4
      for (int k = 0; k < 4; ++k) y[c + k] = (s[k][0] + s[k][2]) + (s[k][1] + s[k][3]);
    } else {
      Pack s[4], t[4];
#pragma GCC unroll 4
      for (int k = 0; k < 4; ++k) s[k] = t[k] = splat<2>(0.0);
#pragma GCC unroll 16
      for (int i = 0; i < NP; i += 4) {
        const Pack xa = load_vec<2>(x + i), xb = load_vec<2>(x + i + 2);
#pragma GCC unroll 4
        for (int k = 0; k < 4; ++k) {
          s[k] += load_vec<2>(A0 + k * NP + i) * xa;
          t[k] += load_vec<2>(A0 + k * NP + i + 2) * xb;
        }
      }
#pragma GCC unroll 4
      for (int k = 0; k < 4; ++k) {
        const Pack sum = s[k] + t[k];
        y[c + k] = sum[0] + sum[1];
      }
    }
  }
}

// y -= Σ_{k<k1} A(r, k) X(:, k) over whole columns of NP rows (A, X column-major, leading dimension
// NP): update_from_left_columns with a compile-time trip count, the same sums in the same order
template <int NP>
inline void update_from_left_columns_full(const double* X, const double* A, int r, int k1, double* y) {
  constexpr int W = width_dividing<NP>();
  using V = Vec<W>;
  const auto col = [](const double* M, int k) { return M + static_cast<std::ptrdiff_t>(k) * NP; };
  V acc[NP / W];
#pragma GCC unroll 16
  for (int p = 0; p < NP / W; ++p) acc[p] = load_vec<W>(y + W * p);
  int k = 0;
  for (; k + 4 <= k1; k += 4) {
    const double* X0 = col(X, k);
    const double* X1 = col(X, k + 1);
    const double* X2 = col(X, k + 2);
    const double* X3 = col(X, k + 3);
    const V a0 = splat<W>(col(A, k)[r]), a1 = splat<W>(col(A, k + 1)[r]);
    const V a2 = splat<W>(col(A, k + 2)[r]), a3 = splat<W>(col(A, k + 3)[r]);
#pragma GCC unroll 16
    for (int p = 0; p < NP / W; ++p) {
      const int i = W * p;
      acc[p] -= (a0 * load_vec<W>(X0 + i) + a1 * load_vec<W>(X1 + i)) +
                (a2 * load_vec<W>(X2 + i) + a3 * load_vec<W>(X3 + i));
    }
  }
  for (; k < k1; ++k) {
    const V a = splat<W>(-col(A, k)[r]);
    const double* Xk = col(X, k);
#pragma GCC unroll 16
    for (int p = 0; p < NP / W; ++p) acc[p] += a * load_vec<W>(Xk + W * p);
  }
#pragma GCC unroll 16
  for (int p = 0; p < NP / W; ++p) store_vec<W>(y + W * p, acc[p]);
}

// the products with J: register-blocked for a compile-time NP, the loops above for the run-time size
template <int NP>
inline void gemv(const double* A, int lda, int rows, int c0, int c1, const double* x, double* y) {
  if constexpr (NP > 0) {
    gemv_rows<NP>(A, c0, c1, x, y);
  } else {
    gemv_axpy(A, lda, rows, c0, c1, x, y);
  }
}
template <int NP>
inline void gemv_t(const double* A, int np, const double* x, double* y) {
  if constexpr (NP > 0) {
    gemv_t_cols<NP>(A, x, y);
  } else {
    gemv_t_dots(A, np, x, y);
  }
}

// r = R⁻¹ r for the q×q upper triangular R (leading dimension ld, 1/diagonal in rinv), in place.
// Four unknowns at a time from the bottom: the 4×4 diagonal block by substitution, then one pass
// r(0:j) -= R(0:j, j:j+4) r(j:j+4), so the passes over r (each waiting for the one before) are a
// quarter of the one-column form's.
inline void back_substitute(const double* R, int ld, const double* rinv, int q, double* r) {
  const auto col = [R, ld](int j) { return R + static_cast<std::ptrdiff_t>(j) * ld; };
  int j = q;
  for (; j >= 4; j -= 4) {
    const int b = j - 4;
    const double *R0 = col(b), *R1 = col(b + 1), *R2 = col(b + 2), *R3 = col(b + 3);
    const double r3 = r[b + 3] * rinv[b + 3];
    const double r2 = (r[b + 2] - R3[b + 2] * r3) * rinv[b + 2];
    const double r1 = (r[b + 1] - R2[b + 1] * r2 - R3[b + 1] * r3) * rinv[b + 1];
    const double r0 = (r[b] - R1[b] * r1 - R2[b] * r2 - R3[b] * r3) * rinv[b];
    r[b] = r0;
    r[b + 1] = r1;
    r[b + 2] = r2;
    r[b + 3] = r3;
    for (int i = 0; i < b; ++i) r[i] -= (r0 * R0[i] + r1 * R1[i]) + (r2 * R2[i] + r3 * R3[i]);
  }
  for (--j; j >= 0; --j) {
    r[j] *= rinv[j];
    axpy(-r[j], col(j), r, j);
  }
}

// v = R⁻ᵀ b for the q×q upper triangular R (Rᵀ v = b, forward), four unknowns at a time: their dot
// products with the v already known in one pass (sharing the loads of v), then the 4×4 block
inline void forward_substitute_transposed(const double* R, int ld, const double* rinv, int q, const double* b,
                                          double* v) {
  const auto col = [R, ld](int j) { return R + static_cast<std::ptrdiff_t>(j) * ld; };
  int j = 0;
  for (; j + 4 <= q; j += 4) {
    const double *R0 = col(j), *R1 = col(j + 1), *R2 = col(j + 2), *R3 = col(j + 3);
    double d[4];
    dot4(R0, R1, R2, R3, v, j, d);
    const double v0 = (b[j] - d[0]) * rinv[j];
    const double v1 = (b[j + 1] - d[1] - R1[j] * v0) * rinv[j + 1];
    const double v2 = (b[j + 2] - d[2] - R2[j] * v0 - R2[j + 1] * v1) * rinv[j + 2];
    const double v3 = (b[j + 3] - d[3] - R3[j] * v0 - R3[j + 1] * v1 - R3[j + 2] * v2) * rinv[j + 3];
    v[j] = v0;
    v[j + 1] = v1;
    v[j + 2] = v2;
    v[j + 3] = v3;
  }
  for (; j < q; ++j) v[j] = (b[j] - dot(col(j), v, j)) * rinv[j];
}

}  // namespace

void Solver::resize(int n, int m) {
  if (n <= nmax_ && m <= mmax_) return;
  nmax_ = std::max(nmax_, n);
  mmax_ = std::max(mmax_, m);
  const int npmax = std::max(pad4(nmax_), 4);
  J_.setZero(static_cast<Eigen::Index>(npmax) * npmax);
  R_.setZero(static_cast<Eigen::Index>(npmax) * npmax);
  T_.setZero(static_cast<Eigen::Index>(npmax) * npmax);
  rinv_matrix_valid_ = false;
  rinv_.setZero(npmax);
  H_seen_.resize(static_cast<Eigen::Index>(nmax_) * nmax_);
  C_seen_.resize(static_cast<Eigen::Index>(mmax_) * nmax_);
  row_scale_.resize(mmax_);
  x_.setZero(npmax);
  s_.resize(mmax_);
  d_.setZero(npmax);
  z_.setZero(npmax);
  r_.setZero(npmax);
  u_.setZero(npmax + 1);
  v_.setZero(npmax);
  w_.setZero(npmax);
  g_.setZero(npmax);
  hv_.setZero(npmax);
  W_.reserve(nmax_);
  W_old_.reserve(nmax_);
  lo_.resize(mmax_ + nmax_);
  hi_.resize(mmax_ + nmax_);
  sides_.resize(2 * (mmax_ + nmax_));
  free_.setOnes(mmax_ + nmax_);
  scan_.resize(mmax_ + nmax_);
  float_rows_.setZero(static_cast<Eigen::Index>(pad4(mmax_)) * nmax_);
  float_row_l1_.setZero(pad4(mmax_));
  float_s_.setZero(pad4(mmax_));
  float_x_.setZero(nmax_);
  float_rows_valid_ = false;
  result_.active.reserve(nmax_);
  // nt = nf + qr ≤ 2n (qr ≤ nf ≤ n), leading dimension pad4(nt + 1)
  eqp_G_.resize(static_cast<Eigen::Index>(pad4(2 * nmax_ + 1)) * (2 * nmax_));
  eqp_linv_.resize(2 * nmax_);
  eqp_z_.resize(2 * nmax_);
  eqp_free_.resize(nmax_);
  eqp_row_pos_.resize(nmax_);
  eqp_bound_pos_.resize(nmax_);
  eqp_row_k_.resize(nmax_);
  eqp_row_sign_.resize(nmax_);
  W_.clear();  // free_ was set to 1 above
  factor_valid_ = false;
  keep_working_set_ = false;
  n_ = m_ = -1;
}

void Solver::reset() {
  for (const Active& a : W_) free_[a.k] = 1.0;
  W_.clear();
  rinv_matrix_valid_ = false;
  keep_working_set_ = false;
}

// sizes and g finite (l ≤ u and lb ≤ ub are checked by compute_thresholds, H's and C's finiteness
// only when they changed)
bool Solver::validate(const Problem& p) const {
  const int n = p.n(), m = p.m();
  if (p.H.cols() != n || p.g.size() != n || p.lb.size() != n || p.ub.size() != n) return false;
  if ((m > 0 && p.C.cols() != n) || p.l.size() != m || p.u.size() != m) return false;
  return all_finite(p.g.data(), n);
}

// factorize() over whole columns of NP rows (twice the multiply-adds of the triangles, with no
// run-time trip counts) where packs of four or more doubles make that cheaper: with AVX, not SSE2
template <int NP>
constexpr bool kWholeColumns = NP > 0 && kWide >= 4;

// H = L Lᵀ (L lower triangular, kept in R_ as scratch; left-looking, four columns of L per pass),
// then J = L⁻ᵀ, upper triangular (Goldfarb–Idnani's starting J for the empty working set), in the
// np×np layout with zero padding.
template <int NP>
bool Solver::factorize(const Problem& p) {
  const int n = p.n();
  const int np = len<NP>(pad4(n));
  np_ = np;
  double* L = R_.data();
  double* J = J_.data();
  rinv_matrix_valid_ = false;
  double hmax = 0.0;
  for (int j = 0; j < n; ++j) hmax = std::max(hmax, std::abs(p.H(j, j)));
  for (int j = 0; j < n; ++j) {
    double* Lj = L + static_cast<std::ptrdiff_t>(j) * np;
    const double* Hj = p.H.data() + static_cast<std::ptrdiff_t>(j) * n;
    // L(j:, j) = H(j:, j) - Σ_k L(j, k) L(j:, k)   (left-looking; over whole columns, the rows above
    // j, ≈ 0 by the rounding of H(0:j, j) = L(0:j, :) L(j, :)ᵀ, are zeroed after)
    if constexpr (kWholeColumns<NP>) {
      for (int i = 0; i < n; ++i) Lj[i] = Hj[i];
      for (int i = n; i < NP; ++i) Lj[i] = 0.0;
      update_from_left_columns_full<NP>(L, L, j, j, Lj);
      for (int i = 0; i < j; ++i) Lj[i] = 0.0;
    } else {
      for (int i = j; i < n; ++i) Lj[i] = Hj[i];
      update_from_left_columns(L, L, j, np, 0, j, j, n, Lj);
    }
    const double pivot = Lj[j];
    // [NUMERIC] a pivot below 1e-14 of the largest diagonal: H is not (numerically) positive definite
    if (!(pivot > 1e-14 * hmax)) return false;
    const double ljj = std::sqrt(pivot), inv = 1.0 / ljj;
    if constexpr (kWholeColumns<NP>) {
      for (int i = 0; i < NP; ++i) Lj[i] *= inv;  // (the zeros above j and in the padding stay zero)
    } else {
      for (int i = j + 1; i < n; ++i) Lj[i] *= inv;
    }
    Lj[j] = ljj;
  }
  // J = L⁻ᵀ: column i of J is row i of Y = L⁻¹, Y(i,:) = (e_iᵀ - Σ_{k<i} L(i,k) Y(k,:)) / L(i,i)
  // (left-looking, four earlier columns per pass; column k of J is zero below row k, so each pass
  // runs over pad4(i) entries with no scalar tail, or over all NP)
  for (int t = 0; t < np * np; ++t) J[t] = 0.0;
  for (int i = 0; i < n; ++i) {
    double* Ji = J + static_cast<std::ptrdiff_t>(i) * np;
    if constexpr (kWholeColumns<NP>) {
      update_from_left_columns_full<NP>(J, L, i, i, Ji);
    } else {
      update_from_left_columns(J, L, i, np, 0, i, 0, pad4(i), Ji);
    }
    Ji[i] = 1.0;
    const double inv = 1.0 / L[i + static_cast<std::ptrdiff_t>(i) * np];
    for (int t = 0; t <= i; ++t) Ji[t] *= inv;
  }
  updates_since_factorization_ = 0;
  return true;
}

// 1/‖c_i‖ (1 for a zero row); false when C holds a NaN or ±∞. A sum of squares is finite exactly
// when its row is, unless a huge entry overflows it: such a row is measured again, scaled.
bool Solver::compute_row_scale(const Problem& p) {
  const int n = p.n(), m = p.m();
  double* sum = row_scale_.data();
  const double* C = p.C.data();
  if (m >= 2) {
    with_row_width(m, [&](auto width) {
      constexpr int W = decltype(width)::value;
      for_pack_groups((m + W - 1) / W, [&](auto count, int j0) {
        sum_squares_rows<W, decltype(count)::value>(C, m, n, sum, j0);
      });
    });
  } else if (m == 1) {
    sum[0] = 0.0;
    for (int j = 0; j < n; ++j) sum[0] += C[j] * C[j];
  }
  Eigen::Map<Eigen::ArrayXd> s(sum, m);
  if (s.isFinite().all()) {
    s = (s > 0.0).select(s.sqrt().inverse(), 1.0);
    return true;
  }
  for (int i = 0; i < m; ++i) {
    if (std::isfinite(sum[i])) {
      sum[i] = sum[i] > 0.0 ? 1.0 / std::sqrt(sum[i]) : 1.0;
      continue;
    }
    double big = 0.0;
    for (int j = 0; j < n; ++j) big = std::max(big, std::abs(p.C(i, j)));
    if (!std::isfinite(big)) return false;  // (a NaN never raises the max: check the row itself)
    double scaled = 0.0;
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(p.C(i, j))) return false;
      scaled += (p.C(i, j) / big) * (p.C(i, j) / big);
    }
    sum[i] = 1.0 / (big * std::sqrt(scaled));
  }
  return true;
}

namespace {
// c_kᵀx in the order of the double scan's sums (to its bits)
inline double row_dot(const Problem& p, int k, const double* x) {
  const int n = p.n(), m = p.m();
  const double* c = p.C.data() + k;
  double sum = 0.0;
  for (int j = 0; j < n; ++j) sum += c[static_cast<std::ptrdiff_t>(j) * m] * x[j];
  return sum;
}
}  // namespace

// Ĉ = float(diag(1/‖c_i‖) C) for the float scan, column-major with leading dimension pad4(m) (zero
// padding rows), and ‖ĉ_i‖₁ for its bound
void Solver::build_float_rows(const Problem& p) {
  const int n = p.n(), m = p.m(), ld = pad4(m);
  const double* sc = row_scale_.data();
  const double* C = p.C.data();
  float* Cf = float_rows_.data();
  double* a1 = float_row_l1_.data();
  // two rows at a time across the columns, their ‖ĉ‖₁ in a register; from the double ĉ, raised by
  // more than the rounding to float and the sum's own can add (1 + 2⁻²⁴ and n·2⁻⁵³)
  constexpr double kRoundedUp = 1.0 + 0x1p-22;
  const auto rows = [&](int i) {
    const Pack scale = load_vec<2>(sc + i);
    Pack sum = splat<2>(0.0);
    for (int j = 0; j < n; ++j) {
      const Pack c = load_vec<2>(C + static_cast<std::ptrdiff_t>(j) * m + i) * scale;
      const FPair f = __builtin_convertvector(c, FPair);
      std::memcpy(Cf + static_cast<std::ptrdiff_t>(j) * ld + i, &f, sizeof f);
      sum += max_vec(c, -c);
    }
    store_vec<2>(a1 + i, sum * splat<2>(kRoundedUp));
  };
  int i = 0;
  for (; i + 2 <= m; i += 2) rows(i);
  for (; i < m; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      const double c = C[static_cast<std::ptrdiff_t>(j) * m + i] * sc[i];
      Cf[static_cast<std::ptrdiff_t>(j) * ld + i] = static_cast<float>(c);
      sum += std::abs(c);
    }
    a1[i] = sum * kRoundedUp;
  }
  // the zero padding rows
  for (; i < ld; ++i) {
    for (int j = 0; j < n; ++j) Cf[static_cast<std::ptrdiff_t>(j) * ld + i] = 0.0f;
  }
  float_rows_valid_ = true;
}

double Solver::normal_dot(const Problem& p, const Active& a, const double* v) const {
  const int m = p.m();
  if (a.k >= m) return a.sign * v[a.k - m];
  return a.sign * row_dot(p, a.k, v);
}

// d = Jᵀ n. A bound's normal is ±e_j: d is ± row j of J (np loads instead of np² multiply-adds).
template <int NP>
void Solver::compute_d(const Problem& p, const Active& a) {
  const int n = p.n(), m = p.m();
  const int np = len<NP>(np_);
  const double* J = J_.data();
  if (a.k >= m) {
    const int j = a.k - m;
    const double sign = a.sign;
    for (int i = 0; i < np; ++i) d_[i] = sign * J[j + static_cast<std::ptrdiff_t>(i) * np];
    return;
  }
  const double* c = p.C.data() + a.k;
  for (int j = 0; j < n; ++j) w_[j] = a.sign * c[static_cast<std::ptrdiff_t>(j) * m];
  for (int j = n; j < np; ++j) w_[j] = 0.0;
  gemv_t<NP>(J, np, w_.data(), d_.data());
}

// The Householder reflection P = I - β v vᵀ (v scaled by 1/max|d₂|) with P d₂ = ‖d₂‖ e₀, and
// w = J₂ v. Adding the constraint is then J₂ ← J₂ P = J₂ - β w vᵀ: the whole of Goldfarb–Idnani's
// §4 "adding a constraint" in two passes over J₂ instead of n - q - 1 Givens rotations. The primal
// step direction is z = J₂ d₂ = scale·(w + ‖d₂‖/scale · J(:,q)). Returns ‖d₂‖ (0 when d₂ = 0).
template <int NP>
double Solver::reflector(int n, int q) {
  const int np = len<NP>(np_);
  double* v = hv_.data();
  double scale = 0.0;
  for (int i = q; i < n; ++i) scale = std::max(scale, std::abs(d_[i]));
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    hbeta_ = 0.0;
    hscale_ = 1.0;
    hsigma_ = 0.0;
    return scale > 0.0 ? scale : 0.0;
  }
  const double inv = 1.0 / scale;
  double tail = 0.0;  // Σ_{i>q} v_i²
  for (int i = q + 1; i < n; ++i) {
    v[i] = d_[i] * inv;
    tail += v[i] * v[i];
  }
  const double a = d_[q] * inv;
  const double sigma = std::sqrt(a * a + tail);
  // v_q = a - σ, written without cancellation when a > 0 (Parlett)
  v[q] = a <= 0.0 ? a - sigma : -tail / (a + sigma);
  const double vv = v[q] * v[q] + tail;
  // [NUMERIC] a > 0 and a tail below 1e-200 (relative to max|d₂|): d₂ is along e₀ already and no
  // reflection is applied; 2/vv from a subnormal tail would overflow and break J Jᵀ = H⁻¹
  hbeta_ = (a > 0.0 && tail < 1e-200) ? 0.0 : 2.0 / vv;
  hscale_ = scale;
  hsigma_ = sigma;
  // w = J₂ v
  gemv<NP>(J_.data(), np, np, q, n, v, w_.data());
  return scale * sigma;
}

// Adds the constraint whose d = Jᵀn is in d_ and whose reflector() was just computed as column q of
// R: J₂ ← J₂ - β w vᵀ, R(0:q, q) = [d₁; ‖d₂‖].
template <int NP>
void Solver::add_column(int n) {
  const int q = static_cast<int>(W_.size());
  const int np = len<NP>(np_);
  double* J = J_.data();
  const double* v = hv_.data();
  const double* w = w_.data();
  if (hbeta_ != 0.0) {
    for (int c = q; c < n; ++c) {
      double* Jc = J + static_cast<std::ptrdiff_t>(c) * np;
      const double f = -hbeta_ * v[c];
      for (int i = 0; i < np; ++i) Jc[i] += f * w[i];
    }
  }
  double* Rq = R_.data() + static_cast<std::ptrdiff_t>(q) * np;
  for (int i = 0; i < q; ++i) Rq[i] = d_[i];
  Rq[q] = hscale_ * hsigma_;
  rinv_[q] = 1.0 / Rq[q];
  rinv_matrix_valid_ = false;
  ++updates_since_factorization_;
}

// Removes W[pos]: its column leaves R, the Hessenberg part left behind is zeroed by rotations of
// rows (pos, pos+1), (pos+1, pos+2), ..., applied to the columns of J as well (§4 "dropping").
template <int NP>
void Solver::drop(int pos) {
  const int q = static_cast<int>(W_.size());
  const int np = len<NP>(np_);
  double* R = R_.data();
  auto Rc = [R, np](int j) { return R + static_cast<std::ptrdiff_t>(j) * np; };
  free_[W_[pos].k] = 1.0;
  for (int j = pos; j < q - 1; ++j) {
    W_[j] = W_[j + 1];
    u_[j] = u_[j + 1];
    double* Rj = Rc(j);
    const double* Rn = Rc(j + 1);
    for (int i = 0; i <= j + 1; ++i) Rj[i] = Rn[i];
  }
  W_.pop_back();
  rinv_matrix_valid_ = false;
  double* J = J_.data();
  for (int j = pos; j < q - 1; ++j) {
    double* Rj = Rc(j);
    const Givens G = givens(Rj[j], Rj[j + 1]);
    Rj[j] = G.h;
    Rj[j + 1] = 0.0;
    rinv_[j] = 1.0 / G.h;
    for (int k = j + 1; k < q - 1; ++k) {
      double* Rk = Rc(k);
      const double a = Rk[j], b = Rk[j + 1];
      Rk[j] = G.c * a + G.s * b;
      Rk[j + 1] = G.c * b - G.s * a;
    }
    rotate_columns<NP>(J + static_cast<std::ptrdiff_t>(j) * np, J + static_cast<std::ptrdiff_t>(j + 1) * np, np, G);
    // d = Jᵀn of the constraint being added turns with J's columns (a partial step then goes on
    // without recomputing it; elsewhere d is scratch)
    const double da = d_[j], db = d_[j + 1];
    d_[j] = G.c * da + G.s * db;
    d_[j + 1] = G.c * db - G.s * da;
  }
  ++updates_since_factorization_;
}

// Warm start on a new H or C: J = L⁻ᵀ is fresh, the previous working set is added back in its order;
// a normal that is (numerically) a combination of those before it is left out.
template <int NP>
void Solver::readd_working_set(const Problem& p) {
  const int n = p.n();
  W_old_.clear();
  for (const Active& a : W_) {
    W_old_.push_back(a);
    free_[a.k] = 1.0;
  }
  W_.clear();
  for (Active a : W_old_) {
    if (!std::isfinite(rhs(a))) continue;
    a.equality = is_equality(a.k);
    const int q = static_cast<int>(W_.size());
    if (q >= n) continue;
    compute_d<NP>(p, a);
    const double d2 = reflector<NP>(n, q);
    const double d1 = dot(d_.data(), d_.data(), q);
    if (!(d2 > settings.pivot_tol * std::sqrt(d1 + d2 * d2))) continue;
    add_column<NP>(n);
    W_.push_back(a);
    free_[a.k] = 0.0;
  }
}

// The minimiser of ½xᵀHx + gᵀx on {N_Wᵀx = b_W} and its multipliers:
//   v = R⁻ᵀ b_W,  x = J₁ v - J₂ J₂ᵀ g,  u = R⁻¹ (v + J₁ᵀ g).
template <int NP>
void Solver::primal_dual_from_working_set(const Problem& p) {
  const int n = p.n();
  const int q = static_cast<int>(W_.size());
  const int np = len<NP>(np_);
  const double* J = J_.data();
  const double* R = R_.data();
  // z = Jᵀ g (g_ is g with zero padding)
  for (int i = 0; i < n; ++i) g_[i] = p.g[i];
  for (int i = n; i < np; ++i) g_[i] = 0.0;
  gemv_t<NP>(J, np, g_.data(), z_.data());
  // v = R⁻ᵀ b (b_W gathered in r_, free here); w = [v; -z₂]; x = J w
  for (int j = 0; j < q; ++j) r_[j] = rhs(W_[j]);
  if (rinv_matrix_valid_) {
    multiply_rinv_transposed(q, r_.data(), v_.data());
  } else {
    forward_substitute_transposed(R, np, rinv_.data(), q, r_.data(), v_.data());
  }
  for (int i = 0; i < q; ++i) w_[i] = v_[i];
  for (int i = q; i < np; ++i) w_[i] = -z_[i];
  gemv<NP>(J, np, np, 0, n, w_.data(), x_.data());
  // the objective at x = J w: ½xᵀHx + gᵀx = ½wᵀw + zᵀw, as H = J⁻ᵀJ⁻¹ and gᵀJ = zᵀ
  double f0 = 0.0, f1 = 0.0;
  for (int i = 0; i < np; i += 2) {
    f0 += w_[i] * (0.5 * w_[i] + z_[i]);
    f1 += w_[i + 1] * (0.5 * w_[i + 1] + z_[i + 1]);
  }
  eqp_objective_ = f0 + f1;
  // u = R⁻¹ (v + z₁)
  if (rinv_matrix_valid_) {
    for (int i = 0; i < q; ++i) w_[i] = v_[i] + z_[i];  // (w is free again)
    gemv_axpy(T_.data(), np, pad4(q), 0, q, w_.data(), u_.data());
  } else {
    for (int i = 0; i < q; ++i) u_[i] = v_[i] + z_[i];
    back_substitute(R, np, rinv_.data(), q, u_.data());
  }
}

// T = R⁻¹, column j by back substitution: R T(:, j) = e_j gives T(j, j) = 1/R(j, j) and
// T(0:j, j) = -R(0:j, 0:j)⁻¹ R(0:j, j) / R(j, j). Zero below the diagonal down to row pad4(q), so that
// the products with T run over whole packs.
template <int NP>
void Solver::invert_r() {
  const int q = static_cast<int>(W_.size());
  const int np = len<NP>(np_), qp = pad4(q);
  const double* R = R_.data();
  for (int j = 0; j < q; ++j) {
    double* Tj = T_.data() + static_cast<std::ptrdiff_t>(j) * np;
    const double* Rj = R + static_cast<std::ptrdiff_t>(j) * np;
    for (int i = 0; i < j; ++i) Tj[i] = -Rj[i] * rinv_[j];
    Tj[j] = rinv_[j];
    for (int i = j + 1; i < qp; ++i) Tj[i] = 0.0;
    back_substitute(R, np, rinv_.data(), j, Tj);
  }
  rinv_matrix_valid_ = true;
}

// v = Tᵀb = R⁻ᵀb with the T of invert_r(): v_j = T(0:j+1, j)ᵀ b, four columns per pass over b (the
// pass for columns j … j+3 runs to row j+3, through T's zeros below the diagonal)
void Solver::multiply_rinv_transposed(int q, const double* b, double* v) const {
  const int np = np_;
  int j = 0;
  for (; j + 4 <= q; j += 4) {
    const double* T0 = T_.data() + static_cast<std::ptrdiff_t>(j) * np;
    dot4(T0, T0 + np, T0 + 2 * np, T0 + 3 * np, b, j + 4, v + j);
  }
  for (; j < q; ++j) v[j] = dot(T_.data() + static_cast<std::ptrdiff_t>(j) * np, b, j + 1);
}

// The thresholds of the scan, scaled by 1/‖c_i‖: side l of row i is violated when
// (l_i - c_iᵀx)/‖c_i‖ > tol (1 + |l_i|/‖c_i‖), i.e. when lo_i - c_iᵀx/‖c_i‖ > 0 (likewise u, lb, ub;
// an infinite side gives an infinite threshold and never passes). False when a pair of sides is
// invalid: l > u, a NaN, l = +∞ or u = -∞.
bool Solver::compute_thresholds(const Problem& p) {
  const int n = p.n(), m = p.m();
  const double tol = settings.feasibility_tol;
  double* lower = sides_.data();  // b of the lower sides, then (at m + n) of the upper ones
  double* upper = lower + (m + n);
  sides_stride_ = m + n;
  return side_thresholds<true>(p.l.data(), p.u.data(), row_scale_.data(), m, tol, lo_.data(), hi_.data(), lower,
                               upper) &&
         side_thresholds<false>(p.lb.data(), p.ub.data(), nullptr, n, tol, lo_.data() + m, hi_.data() + m, lower + m,
                                upper + m);
}

// The most violated constraint outside W (violation scaled by 1/‖c_i‖) in `add`, and its scaled
// excess over the threshold; 0 when x satisfies every constraint. Computes s = C x on the way.
double Solver::most_violated(const Problem& p, Active& add, bool allow_float) {
  const int n = p.n(), m = p.m();
  const double *lo = lo_.data(), *hi = hi_.data(), *fr = free_.data();
  const double *sc = row_scale_.data(), *x = x_.data();
  double* sv = s_.data();
  double* cand = scan_.data();
  ScanBest best;
  const double* C = p.C.data();
  // Ĉ in float is built for the C of J (not on the direct path) once it has been scanned
  // Settings::float_scan_after times in double: only long runs of scans of one C pay for its build
  allow_float = allow_float && settings.float_scan;
  if (allow_float && !float_rows_valid_ && factor_valid_ && m > 0) {
    if (double_scans_ >= settings.float_scan_after) {
      build_float_rows(p);
    } else {
      ++double_scans_;  // (counted up to the setting only: no overflow on a long run of one C)
    }
  }
  // rows in single precision, each judged by an upper bound of its excess, when Ĉ is built and x in
  // range (see float_scan_rows)
  const bool by_bound = allow_float && float_rows_valid_ && m > 0 && float_scan_rows(n, m, best.value, best.first);
  if (by_bound) {
    // (the rows' upper bounds are in cand, their block maxima in best)
  } else if (m >= 2) {
    with_row_width(m, [&](auto width) {
      constexpr int W = decltype(width)::value;
      for_pack_groups((m + W - 1) / W, [&](auto count, int j0) {
        scan_rows<W, decltype(count)::value>(C, m, n, x, sc, lo, hi, fr, sv, cand, j0, best);
      });
    });
  } else if (m == 1) {
    sv[0] = dot(C, x, n);  // C is 1×n: its row is contiguous
    const double v = sv[0] * sc[0];
    cand[0] = std::max(excess_over(lo[0], hi[0], v), 0.0) * fr[0];
    best.take(cand[0], 0);
  }
  // bounds: the same with s = x and no scale, in pairs (the last pair ends at n), as one block
  if (n >= 1) {
    const auto excess = [&](int j) {
      const int k = m + j;
      const Pack v = load_vec<2>(x + j);
      return max_vec(excess_over(load_vec<2>(lo + k), load_vec<2>(hi + k), v), splat<2>(0.0)) * load_vec<2>(fr + k);
    };
    Pack block_max = splat<2>(0.0);
    const auto pair = [&](int j) {
      const Pack e = excess(j);
      store_vec<2>(cand + m + j, e);
      block_max = max_vec(block_max, e);
    };
    if (n >= 2) {
      int j = 0;
      for (; j + 2 <= n; j += 2) pair(j);
      if (j < n) pair(n - 2);
    } else {
      cand[m] = std::max(excess_over(lo[m], hi[m], x[0]), 0.0) * fr[m];
      block_max = splat<2>(cand[m]);
    }
    best.take(block_max, m);
  }
  if (!(best.value > 0.0)) return 0.0;
  // the first entry of the best block that holds its value
  int k = best.first;
  while (cand[k] != best.value) ++k;
  double excess = best.value;
  if (by_bound) {
    // the largest upper bound: a bound's excess is exact; a row's is computed in double (as the
    // double scan would, to the same bits) and, when the row holds after all, the next largest
    // upper bound is taken. [NUMERIC] after kFloatScanRetries rows that hold, the double scan
    for (int tries = 0; k < m; ++tries) {
      if (tries == kFloatScanRetries) return most_violated(p, add, false);
      sv[k] = row_dot(p, k, x);
      const double v = sv[k] * sc[k];
      excess = std::max(excess_over(lo[k], hi[k], v), 0.0);
      if (excess > 0.0) break;
      cand[k] = 0.0;
      k = static_cast<int>(std::max_element(cand, cand + m + n) - cand);
      excess = cand[k];
      if (!(excess > 0.0)) return 0.0;
    }
  }
  // the side: the upper one when its excess is the larger (the lower one on a tie)
  const double v = k < m ? sv[k] * sc[k] : x[k - m];
  add = {k, v - hi[k] > lo[k] - v ? -1 : 1, false};
  return excess;
}

// The rows of the scan from Ĉ = float(diag(1/‖c_i‖) C) and float(x): v_f = Ĉx in single precision
// (half the loads and multiply-adds of the double pass), then in double the excess of v_f over the
// thresholds plus β_i = γ ‖ĉ_i‖₁ ‖x‖∞, γ = 1.01 (n + 3) 2⁻²⁴: the n + 3 roundings of the conversions
// and the float multiply-adds can move v_f by less than β_i from ĉ_iᵀx, so max(excess_f + β_i, 0)·free
// in cand bounds the exact excess from above and a row whose bound is 0 holds. False (nothing
// done) when x is beyond 1e30 or not finite, where the bound would not hold.
bool Solver::float_scan_rows(int n, int m, double& best_value, int& best_first) {
  ScanBest best;
  const double* x = x_.data();
  double xmax = 0.0;
  for (int j = 0; j < n; ++j) xmax = std::max(xmax, std::abs(x[j]));
  // [NUMERIC] float's range is 3.4e38: √n·1e30 stays well inside it
  if (!(xmax <= 1e30)) return false;
  float* xf = float_x_.data();
  for (int j = 0; j < n; ++j) xf[j] = static_cast<float>(x[j]);
  const int ld = pad4(m);
  const float* Cf = float_rows_.data();
  float* vf = float_s_.data();
  int i0 = 0;
  for (; i0 + 52 <= ld; i0 += 52) float_product_rows<13>(Cf, ld, n, xf, vf, i0);
  for (; i0 + 16 <= ld; i0 += 16) float_product_rows<4>(Cf, ld, n, xf, vf, i0);
  for (; i0 < ld; i0 += 4) float_product_rows<1>(Cf, ld, n, xf, vf, i0);
  // [NUMERIC] the absolute term covers float underflow (each rounding below 2⁻¹²⁶ errs by < 1e-45)
  const double gamma = 1.01 * (n + 3) * 0x1p-24;
  const Pack gx = splat<2>(gamma * xmax), tiny = splat<2>((n + 3) * 1e-44), zero = splat<2>(0.0);
  const double *lo = lo_.data(), *hi = hi_.data(), *fr = free_.data(), *a1 = float_row_l1_.data();
  double* cand = scan_.data();
  // pairs of rows (for an odd m the last pair ends at row m, its first row done twice to the same
  // bits; a single row alone), the largest of each 26 rows kept for the search
  const auto upper_bounds = [&](int i) {
    const Pack v = load_fpair_as_pack(vf + i);
    const Pack e = excess_over(load_vec<2>(lo + i), load_vec<2>(hi + i), v) + (load_vec<2>(a1 + i) * gx + tiny);
    const Pack c = max_vec(e, zero) * load_vec<2>(fr + i);
    store_vec<2>(cand + i, c);
    return c;
  };
  if (m == 1) {
    const double v = vf[0];
    cand[0] = std::max(excess_over(lo[0], hi[0], v) + (a1[0] * gx[0] + tiny[0]), 0.0) * fr[0];
    best_value = cand[0];
    best_first = 0;
    return true;
  }
  for (int first = 0; first < m; first += 26) {
    const int last = std::min(first + 26, m);  // rows first … last - 1
    Pack block_max = zero;
    int i = first;
    for (; i + 2 <= last; i += 2) block_max = max_vec(block_max, upper_bounds(i));
    if (i < last) block_max = max_vec(block_max, upper_bounds(last - 2));
    // (a block of one row is the pair that ends at it: the search starts one row earlier)
    best.take(block_max, std::min(first, last - 2));
  }
  best_value = best.value;
  best_first = best.first;
  return true;
}

// A warm start on a new H or C (Result::direct): before any J is built, the previous working set W
// is tried as the optimal one. Its bounds fix their variables (x_B = b_B); on the free variables F
// its rows N_F (n = sign·c_k) leave the equality-constrained problem, Hx + g = N u and N_Wᵀx = b_W:
//
//   [H_FF  N_F] [  x_F ]   [ -g_F - H_FB x_B ]
//   [N_Fᵀ   0 ] [ -u_r ] = [ b_r - N_Bᵀ x_B  ]
//
// solved by one factorisation G = L D Lᵀ: the Cholesky factor of H_FF, then that of the Schur
// complement N_Fᵀ H_FF⁻¹ N_F (the range-space method); the bounds' multipliers come from the rows
// of Hx + g = N u that F does not cover. When every inequality of W has u ≥ 0, W's rows hold
// (to a tenth of the scan's tolerance) and the scan finds no violated constraint, (x, u)
// satisfies the KKT conditions: it is the optimum, for O((n_F + q_r)³/6) work instead of J = L⁻ᵀ and
// q reflections of it. Otherwise (or on a nearly dependent row, a tiny pivot, an unbounded side)
// false: nothing the solve needs was changed but x_, u_, s_ and W's equality flags, which it
// recomputes.
bool Solver::solve_working_set_directly(const Problem& p) {
  const int n = p.n(), m = p.m();
  const int q = static_cast<int>(W_.size());
  int* F = eqp_free_.data();
  int* row_pos = eqp_row_pos_.data();      // position in W of its i-th row
  int* row_k = eqp_row_k_.data();          // and that row's index in C
  double* row_sign = eqp_row_sign_.data(); // and its side
  int* bound_pos = eqp_bound_pos_.data();  // position in W of its t-th bound
  // x_B from the bounds of W; F marked by 1 in eqp_free_ first, then listed
  for (int j = 0; j < n; ++j) F[j] = 1;
  int qr = 0, qb = 0;
  for (int w = 0; w < q; ++w) {
    Active& a = W_[w];
    const double b = rhs(a);
    if (!std::isfinite(b)) return false;
    a.equality = is_equality(a.k);
    if (a.k >= m) {
      F[a.k - m] = 0;
      x_[a.k - m] = a.sign * b;  // lb for sign +1, ub for sign -1
      bound_pos[qb++] = w;
    } else {
      row_pos[qr] = w;
      row_k[qr] = a.k;
      row_sign[qr++] = a.sign;
    }
  }
  int nf = 0;
  for (int j = 0; j < n; ++j) {
    if (F[j]) F[nf++] = j;  // nf ≤ j: overwrites only flags already read
  }
  if (qr > nf) return false;

  // G and the right-hand side r as a border row nt: only the lower triangle, column-major, leading
  // dimension nt + 1 rounded up to 4 (aligned columns). Column c < nf is variable F[c].
  const int nt = nf + qr, ld = pad4(nt + 1);
  double* G = eqp_G_.data();
  const double* H = p.H.data();
  const double* C = p.C.data();
  const auto column = [G, ld](int j) { return G + static_cast<std::ptrdiff_t>(j) * ld; };
  double hmax = 0.0;
  for (int c = 0; c < nf; ++c) {
    const double* Hc = H + static_cast<std::ptrdiff_t>(F[c]) * n;  // H symmetric: row F[c] too
    const double* Cc = C + static_cast<std::ptrdiff_t>(F[c]) * m;
    double* Gc = column(c);
    for (int r = c; r < nf; ++r) Gc[r] = Hc[F[r]];
    for (int i = 0; i < qr; ++i) Gc[nf + i] = row_sign[i] * Cc[row_k[i]];
    double r = -p.g[F[c]];
    for (int t = 0; t < qb; ++t) {
      const int j = W_[bound_pos[t]].k - m;
      r -= Hc[j] * x_[j];
    }
    Gc[nt] = r;
    hmax = std::max(hmax, std::abs(Gc[c]));
  }
  for (int i = 0; i < qr; ++i) {
    const Active& a = W_[row_pos[i]];
    double* Gc = column(nf + i);
    for (int r = nf + i; r < nt; ++r) Gc[r] = 0.0;
    double b = rhs(a);
    for (int t = 0; t < qb; ++t) {
      const int j = W_[bound_pos[t]].k - m;
      b -= a.sign * C[a.k + static_cast<std::ptrdiff_t>(j) * m] * x_[j];
    }
    Gc[nt] = b;
  }

  // G = L D Lᵀ, D = +1 on the nf columns of H_FF, -1 on the qr of the Schur complement, in one
  // left-looking pass (four columns per pass). L(j,j) = √|pivot| is kept; column j below the
  // diagonal is scaled by D_j / L(j,j), which makes the border row ŷ = D L⁻¹ r.
  double* linv = eqp_linv_.data();
  for (int j = 0; j < nt; ++j) {
    double* Gj = column(j);
    // G(j:, j) - Σ_k D_k L(j,k) L(j:, k): - over the columns of H_FF, + over those of S
    update_from_left_columns(G, G, j, ld, 0, std::min(j, nf), j, nt + 1, Gj);
    if (j < nf) {
      // [NUMERIC] the pivot test of factorize()
      if (!(Gj[j] > 1e-14 * hmax)) return false;
      const double ljj = std::sqrt(Gj[j]);
      Gj[j] = ljj;
      linv[j] = 1.0 / ljj;
      for (int i = j + 1; i <= nt; ++i) Gj[i] *= linv[j];
    } else {
      // G(j,j) = 0 less Σ_{k<nf} L(j,k)² = ‖L_F⁻¹n‖²: S's diagonal, the squared length of the
      // row's normal in H's metric
      const double s_jj = -Gj[j];
      update_from_left_columns<+1>(G, G, j, ld, nf, j, j, nt + 1, Gj);
      // the pivot is -(squared distance of L_F⁻¹n from the span of the rows of W before it).
      // [NUMERIC] below kDirectPivot of its length (the normal equations square the condition
      // number) the working set is left to the Goldfarb–Idnani factorisation
      if (!(-Gj[j] > kDirectPivot * s_jj)) return false;
      const double ljj = std::sqrt(-Gj[j]);
      Gj[j] = ljj;
      linv[j] = 1.0 / ljj;
      for (int i = j + 1; i <= nt; ++i) Gj[i] *= -linv[j];
    }
  }
  // z = [x_F; -u_rows] = L⁻ᵀŷ (back substitution on the columns of L)
  double* z = eqp_z_.data();
  for (int j = nt - 1; j >= 0; --j) {
    const double* Gj = column(j);
    z[j] = (Gj[nt] - dot(Gj + j + 1, z + j + 1, nt - j - 1)) * linv[j];
  }
  double* ur = z + nf;
  for (int i = 0; i < qr; ++i) ur[i] = -ur[i];
  for (int r = 0; r < nf; ++r) x_[F[r]] = z[r];

  // multipliers in W's order: the rows' from z; a bound's (sign σ, variable j) from row j of
  // Hx + g = Σ u_i n_i, u = σ((Hx + g)_j - Σ_rows u_i n_ij) (H symmetric: its column j)
  for (int i = 0; i < qr; ++i) u_[row_pos[i]] = ur[i];
  for (int t = 0; t < qb; ++t) {
    const Active& a = W_[bound_pos[t]];
    const int j = a.k - m;
    double grad = dot(H + static_cast<std::ptrdiff_t>(j) * n, x_.data(), n) + p.g[j];
    const double* Cj = C + static_cast<std::ptrdiff_t>(j) * m;
    for (int i = 0; i < qr; ++i) grad -= ur[i] * row_sign[i] * Cj[row_k[i]];
    u_[bound_pos[t]] = a.sign * grad;
  }
  // dual feasibility (u ≥ 0 on the inequalities, as the full solve's start requires)
  for (int w = 0; w < q; ++w) {
    if (!std::isfinite(u_[w]) || (!W_[w].equality && u_[w] < 0.0)) return false;
  }
  if (!all_finite(x_.data(), n)) return false;
  // primal feasibility: no constraint outside W violated, and W's rows hold (the normal equations
  // lose accuracy there first). [NUMERIC] to a tenth of the scan's tolerance, scaled alike
  Active add;
  if (most_violated(p, add) != 0.0) return false;
  const double tol = 0.1 * settings.feasibility_tol;
  for (int i = 0; i < qr; ++i) {
    const Active& a = W_[row_pos[i]];
    const double sc = row_scale_[a.k];
    const double b = rhs(a) * sc;
    if (!(std::abs(a.sign * s_[a.k] * sc - b) <= tol * (1.0 + std::abs(b)))) return false;
  }
  return true;
}

void Solver::finish(const Problem& p, Status status, int iterations, bool objective_known) {
  const int n = p.n(), m = p.m();
  Result& res = result_;
  res.status = status;
  res.iterations = iterations;
  if (res.x.size() != n) res.x.resize(n);
  if (res.y_rows.size() != m) res.y_rows.resize(m);
  if (res.y_bounds.size() != n) res.y_bounds.resize(n);
  res.y_rows.setZero();
  res.y_bounds.setZero();
  res.active.clear();
  res.active_rows = res.active_bounds = 0;
  if (status == Status::Invalid || status == Status::NumericalFailure) {
    res.x.setConstant(std::numeric_limits<double>::quiet_NaN());
    res.objective = std::numeric_limits<double>::quiet_NaN();
  } else {
    res.x = x_.head(n);
    if (status == Status::Optimal && objective_known) {
      res.objective = eqp_objective_;
    } else if (status == Status::Optimal) {
      // at the optimum Hx + g = Σ u_j n_j and n_jᵀx = b_j on W, so xᵀHx = Σ u_j b_j - gᵀx and
      // ½xᵀHx + gᵀx = ½(gᵀx + Σ u_j b_j): no product with H
      double ub = 0.0;
      for (int j = 0; j < static_cast<int>(W_.size()); ++j) ub += u_[j] * rhs(W_[j]);
      res.objective = 0.5 * (dot(p.g.data(), x_.data(), n) + ub);
    } else {
      gemv_axpy(p.H.data(), n, n, 0, n, x_.data(), w_.data());
      res.objective = 0.5 * dot(x_.data(), w_.data(), n) + dot(p.g.data(), x_.data(), n);
    }
  }
  const int q = static_cast<int>(W_.size());
  for (int j = 0; j < q; ++j) {
    Active& a = W_[j];
    // an equality with a negative multiplier is the same constraint seen from its other side:
    // flip it so that every member of W carries u ≥ 0 into the next warm start
    if (status == Status::Optimal && a.equality && u_[j] < 0.0) {
      a.sign = -a.sign;
      u_[j] = -u_[j];
      if (factor_valid_) {  // R_ describes W (not after a direct solve)
        double* Rj = R_.data() + static_cast<std::ptrdiff_t>(j) * np_;
        for (int i = 0; i <= j; ++i) Rj[i] = -Rj[i];
        rinv_[j] = -rinv_[j];
        rinv_matrix_valid_ = false;
      }
    }
    // Hx + g = Σ u_j n_j = Σ u_j sign_j c_j, and the contract's y = -u·sign
    const double y = -u_[j] * a.sign;
    if (a.k < m) {
      res.y_rows[a.k] = y;
      ++res.active_rows;
    } else {
      res.y_bounds[a.k - m] = y;
      ++res.active_bounds;
    }
    res.active.push_back(a.k);
  }
  if (status != Status::Optimal) {
    // an infeasible or unfinished solve must not seed the next one
    reset();
    if (status == Status::NumericalFailure || status == Status::Invalid) factor_valid_ = false;
  } else {
    keep_working_set_ = true;
  }
}

const Result& Solver::solve(const Problem& p, Changes changes) {
  switch (pad4(p.n())) {
    case 4: return solve_padded<4>(p, changes);
    case 8: return solve_padded<8>(p, changes);
    case 12: return solve_padded<12>(p, changes);
    case 16: return solve_padded<16>(p, changes);
    case 20: return solve_padded<20>(p, changes);
    case 24: return solve_padded<24>(p, changes);
    case 28: return solve_padded<28>(p, changes);
    case 32: return solve_padded<32>(p, changes);
    default: return solve_padded<0>(p, changes);
  }
}

template <int NP>
const Result& Solver::solve_padded(const Problem& p, Changes changes) {
  const int n = p.n(), m = p.m();
  const int np = len<NP>(pad4(n));
  if (n > nmax_ || m > mmax_) resize(std::max(n, nmax_), std::max(m, mmax_));
  result_.warm_started = false;
  result_.direct = false;
  const auto invalid = [&]() -> const Result& {
    reset();
    x_.setZero();
    finish(p, Status::Invalid, 0);
    return result_;
  };
  if (!validate(p)) return invalid();
  const bool sizes_match = n == n_ && m == m_;
  const bool warm = keep_working_set_ && sizes_match;
  if (!warm) reset();
  const std::size_t hbytes = sizeof(double) * static_cast<std::size_t>(n) * n;
  const std::size_t cbytes = sizeof(double) * static_cast<std::size_t>(m) * n;
  const auto matrices_seen = [&] {
    return std::memcmp(H_seen_.data(), p.H.data(), hbytes) == 0 &&
           (m == 0 || std::memcmp(C_seen_.data(), p.C.data(), cbytes) == 0);
  };
  // (a caller's Changes::vectors_only stands for the comparison; a debug build makes it anyway)
  const bool same_matrices = factor_valid_ && sizes_match &&
                             updates_since_factorization_ < kRefactorAfterUpdates &&
                             (changes == Changes::vectors_only || matrices_seen());
  assert(!same_matrices || matrices_seen());
  if (!same_matrices) {
    factor_valid_ = false;
    float_rows_valid_ = false;
    rinv_matrix_valid_ = false;
    double_scans_ = 0;
    // new matrices: H finite, and C in compute_row_scale's pass over it (the rest was validated)
    if (!all_finite(p.H.data(), p.H.size()) || !compute_row_scale(p) || !compute_thresholds(p)) return invalid();
    n_ = n;
    m_ = m;
    // the previous W (empty too: the unconstrained minimum) may still be the optimal one: then no
    // J is needed (Result::direct)
    if (warm && solve_working_set_directly(p)) {
      result_.direct = true;
      result_.warm_started = !W_.empty();
      finish(p, Status::Optimal, 0);
      return result_;
    }
    if (n > 0) std::memcpy(H_seen_.data(), p.H.data(), hbytes);
    if (m > 0) std::memcpy(C_seen_.data(), p.C.data(), cbytes);
    if (!factorize<NP>(p)) {
      reset();
      x_.setZero();
      finish(p, Status::NumericalFailure, 0);
      return result_;
    }
    factor_valid_ = true;
    if (warm) readd_working_set<NP>(p);
  } else {
    // same H and C: J and R still describe W; drop members whose side became unbounded
    if (!compute_thresholds(p)) return invalid();
    for (int j = static_cast<int>(W_.size()) - 1; j >= 0; --j) {
      if (!std::isfinite(rhs(W_[j]))) {
        drop<NP>(j);
      } else {
        W_[j].equality = is_equality(W_[j].k);
      }
    }
    // W carried over on the same R: its inverse serves this solve and, while W holds, the next ones
    if (!rinv_matrix_valid_ && !W_.empty()) invert_r<NP>();
  }
  result_.warm_started = warm && !W_.empty();

  // start: the minimiser on W; members with a negative multiplier leave until u ≥ 0 (the dual
  // method needs a dual-feasible start)
  int iterations = 0;
  for (;;) {
    primal_dual_from_working_set<NP>(p);
    int worst = -1;
    double most_negative = 0.0;
    for (int j = 0; j < static_cast<int>(W_.size()); ++j) {
      if (!W_[j].equality && u_[j] < most_negative) {
        most_negative = u_[j];
        worst = j;
      }
    }
    if (worst < 0) break;
    drop<NP>(worst);
  }

  bool x_fresh = true;  // x_ and u_ were just computed from W, not accumulated by steps
  for (;;) {
    // choose the most violated constraint (violation scaled by 1/‖c_i‖)
    Active add;
    const double worst = most_violated(p, add);
    if (worst == 0.0) {
      if (x_fresh) break;
      // recompute x and u from W to shed the rounding the steps accumulated, then check again
      primal_dual_from_working_set<NP>(p);
      for (int j = 0; j < static_cast<int>(W_.size()); ++j) {
        if (!W_[j].equality) u_[j] = std::max(u_[j], 0.0);
      }
      x_fresh = true;
      continue;
    }
    add.equality = is_equality(add.k);
    const double b_add = rhs(add);

    // add `add` to W: partial (dual) steps drop blocking members until the full step is possible
    // (Goldfarb–Idnani, step 2)
    double u_add = 0.0;
    compute_d<NP>(p, add);  // and after each drop below, turned with J by drop()
    for (bool first_pass = true;; first_pass = false) {
      const int q = static_cast<int>(W_.size());
      const double d2 = q < n ? reflector<NP>(n, q) : 0.0;
      const double d1 = dot(d_.data(), d_.data(), q);
      const bool dependent = !(d2 > settings.pivot_tol * std::sqrt(d1 + d2 * d2));
      // r = R⁻¹ d₁
      for (int i = 0; i < q; ++i) r_[i] = d_[i];
      back_substitute(R_.data(), np, rinv_.data(), q, r_.data());
      // t1: the largest dual step that keeps u ≥ 0 on the inequalities of W
      double t1 = kInf;
      int block = -1;
      for (int j = 0; j < q; ++j) {
        if (W_[j].equality || !(r_[j] > 0.0)) continue;
        const double t = u_[j] / r_[j];
        if (t < t1) {
          t1 = t;
          block = j;
        }
      }
      // t2: the primal step that satisfies `add`; z = J₂ d₂ (from the reflector's w), nᵀz = ‖d₂‖²
      double t2 = kInf;
      if (!dependent) {
        const double a = hscale_ * hsigma_;
        const double* Jq = J_.data() + static_cast<std::ptrdiff_t>(q) * np;
        for (int i = 0; i < np; ++i) z_[i] = hscale_ * w_[i] + a * Jq[i];
        const double zn = d2 * d2;
        // nᵀx: from the scan's s = C x on the first pass (x unchanged since), else recomputed
        const double nx = first_pass ? add.sign * (add.k < m ? s_[add.k] : x_[add.k - m])
                                     : normal_dot(p, add, x_.data());
        const double slack = nx - b_add;
        if (zn > 0.0) t2 = std::max(0.0, -slack / zn);
      }
      const double t = std::min(t1, t2);
      if (t == kInf) {
        // no step increases the dual along a direction that keeps it feasible: the dual is
        // unbounded, the primal infeasible (Goldfarb–Idnani, step 2(c)(i))
        finish(p, Status::Infeasible, iterations);
        return result_;
      }
      if (++iterations > settings.max_iterations) {
        finish(p, Status::IterationLimit, iterations - 1);
        return result_;
      }
      for (int j = 0; j < q; ++j) u_[j] -= t * r_[j];
      u_add += t;
      if (t2 < kInf) {
        axpy(t, z_.data(), x_.data(), np);
        x_fresh = false;
      }
      if (t2 <= t1) {
        add_column<NP>(n);
        W_.push_back(add);
        free_[add.k] = 0.0;
        u_[q] = u_add;
        break;
      }
      u_[block] = 0.0;
      drop<NP>(block);
    }
  }
  // x_ and eqp_objective_ are from the last primal_dual_from_working_set
  finish(p, Status::Optimal, iterations, true);
  return result_;
}

}  // namespace duet::qp
