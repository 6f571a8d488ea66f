#pragma once
// The QP solver's kernels over the rows of C: the scan (s = C x and each row's scaled excess over
// its thresholds, in packs of rows held in registers across the columns), the row norms, the
// thresholds of the sides and the single-precision product of the float scan (docs/qp.md "The float
// scan"). Header-only, so that they inline into their callers.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "duet/qp.hpp"
#include "kernels.hpp"

namespace duet::qp::detail {
// internal linkage, as in kernels.hpp
namespace {

// packs held in registers across the columns by one pass: 13 (26 accumulators would not fit 16
// SSE or AVX registers beside the broadcast x_c and the loads)
constexpr int kPacksPerPass = 13;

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

// acc[k] = Σ_c term(c, pack k of column c) for the packs j0 … j0 + K − 1 of the column-major m×n C
// (leading dimension m), with their first rows in off: K accumulators in registers across the n
// columns, summed in column order
template <int W, int K, class Term>
inline void accumulate_row_packs(const double* C, int m, int n, int j0, int (&off)[K], Vec<W> (&acc)[K], Term term) {
  const int last = pack_rows<W>(j0, m, off);
#pragma GCC unroll 16
  for (int k = 0; k < K; ++k) acc[k] = Vec<W>{};
  for (int c = 0; c < n; ++c) {
    const double* Cc = C + static_cast<std::ptrdiff_t>(c) * m + off[0];
#pragma GCC unroll 16
    for (int k = 0; k < K - 1; ++k) acc[k] += term(c, load_vec<W>(Cc + W * k));
    acc[K - 1] += term(c, load_vec<W>(Cc + last));
  }
}

// The scan's packs j0 … j0 + K − 1 in one pass: s = C x with K accumulators over all n columns (C
// column-major, leading dimension m), then the scaled excess of each row over its thresholds,
// max(lo − s/‖c‖, s/‖c‖ − hi, 0)·free, into cand, and the group's largest into `best`.
template <int W, int K>
inline void scan_rows(const double* C, int m, int n, const double* x, const double* scale, const double* lo,
                      const double* hi, const double* free, double* s, double* cand, int j0, ScanBest& best) {
  using V = Vec<W>;
  int off[K];
  V acc[K];
  accumulate_row_packs<W>(C, m, n, j0, off, acc, [x](int c, V v) { return splat<W>(x[c]) * v; });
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
  V acc[K];
  accumulate_row_packs<W>(C, m, n, j0, off, acc, [](int, V v) { return v * v; });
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

// c_kᵀx in the order of the double scan's sums (to its bits)
inline double row_dot(const Problem& p, int k, const double* x) {
  const int n = p.n(), m = p.m();
  const double* c = p.C.data() + k;
  double sum = 0.0;
  for (int j = 0; j < n; ++j) sum += c[static_cast<std::ptrdiff_t>(j) * m] * x[j];
  return sum;
}

}  // namespace
}  // namespace duet::qp::detail
