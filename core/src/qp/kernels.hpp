#pragma once
// The linear-algebra kernels of the QP solver: the packs of doubles (GCC/Clang vector extensions),
// dot products and axpys, the left-looking updates of the Cholesky factor and of J = L⁻ᵀ, the
// products with J (y = J x, y = Jᵀx) and the triangular solves with R. Plain loops on raw columns
// with no dynamic-size temporaries; the NP-templated ones have compile-time trip counts for a solve
// instantiated for NP (docs/qp.md "Code layout"). Header-only, so that they inline into their callers.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace duet::qp::detail {
// Internal linkage, as static functions: every file of the solver that includes this gets its own
// copy, which the compiler inlines by its heuristics for local functions (an inline function of
// external linkage is not inlined as readily: the per-step calls measured ~4 % on a warm solve).
namespace {

// Packs of W doubles in one register (GCC/Clang vector extensions): the row-blocked products keep
// their accumulators in registers, which an axpy form (a pass over y per group of columns) cannot
// for C's 50-odd rows. W = 2 is an SSE2 register (Pack); the kernels over C's rows and the products
// with J take the widest the build has, kWide = 8 with AVX-512, 4 with AVX, else 2. Rows go in
// packs of W, pack j at row o_j = min(jW, m − W): the last pack ends at row m and overlaps the one
// before when W does not divide m, its first rows computed twice to the same bits. Each row keeps
// one lane across all columns, so the sums (and every result) are the same whatever W.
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
}  // namespace duet::qp::detail
