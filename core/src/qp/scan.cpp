// The scan of the QP solver: the rows' scale 1/‖c_i‖ and the thresholds of every side, then on each
// step the most violated constraint outside the working set, from s = C x in double or, on a long
// run of scans of one C, from Ĉ x in single precision with a proven bound on its error
// (docs/qp.md "The float scan").

#include <algorithm>
#include <cmath>
#include <cstring>

#include "duet/qp.hpp"
#include "kernels.hpp"
#include "row_kernels.hpp"

namespace duet::qp::detail {
namespace {

// [NUMERIC] the float scan (Workspace::float_scan_rows) verifies in double at most this many rows
// whose upper bound says "maybe violated" before it leaves the call to the double scan
constexpr int kFloatScanRetries = 8;

}  // namespace

// 1/‖c_i‖ (1 for a zero row); false when C holds a NaN or ±∞. A sum of squares is finite exactly
// when its row is, unless a huge entry overflows it: such a row is measured again, scaled.
bool Workspace::compute_row_scale(const Problem& p) {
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


// Ĉ = float(diag(1/‖c_i‖) C) for the float scan, column-major with leading dimension pad4(m) (zero
// padding rows), and ‖ĉ_i‖₁ for its bound
void Workspace::build_float_rows(const Problem& p) {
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

// The thresholds of the scan, scaled by 1/‖c_i‖: side l of row i is violated when
// (l_i - c_iᵀx)/‖c_i‖ > tol (1 + |l_i|/‖c_i‖), i.e. when lo_i - c_iᵀx/‖c_i‖ > 0 (likewise u, lb, ub;
// an infinite side gives an infinite threshold and never passes). False when a pair of sides is
// invalid: l > u, a NaN, l = +∞ or u = -∞.
bool Workspace::compute_thresholds(const Problem& p, double tol) {
  const int n = p.n(), m = p.m();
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
double Workspace::most_violated(const Problem& p, const Settings& settings, Active& add, bool allow_float) {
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
      if (tries == kFloatScanRetries) return most_violated(p, settings, add, false);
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
bool Workspace::float_scan_rows(int n, int m, double& best_value, int& best_first) {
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

}  // namespace duet::qp::detail
