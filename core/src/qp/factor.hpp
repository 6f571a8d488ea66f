#pragma once
// J and R of the Goldfarb–Idnani factorisation (1983, §3-4): J = L⁻ᵀ from H = L Lᵀ, then updated
// as constraints enter W (one Householder reflection of J₂, a new column of R) and leave it (Givens
// rotations of R's rows and J's columns), and the minimiser on W from them. Templates on the padded
// size NP, instantiated by solve.cpp, the one file that includes this one.

#include <algorithm>
#include <cmath>

#include "duet/qp.hpp"
#include "kernels.hpp"
#include "row_kernels.hpp"

namespace duet::qp::detail {

// factorize() over whole columns of NP rows (twice the multiply-adds of the triangles, with no
// run-time trip counts) where packs of four or more doubles make that cheaper: with AVX, not SSE2
template <int NP>
constexpr bool kWholeColumns = NP > 0 && kWide >= 4;

// H = L Lᵀ (L lower triangular, kept in R_ as scratch; left-looking, four columns of L per pass),
// then J = L⁻ᵀ, upper triangular (Goldfarb–Idnani's starting J for the empty working set), in the
// np×np layout with zero padding.
template <int NP>
bool Workspace::factorize(const Problem& p) {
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


inline double Workspace::normal_dot(const Problem& p, const Active& a, const double* v) const {
  const int m = p.m();
  if (a.k >= m) return a.sign * v[a.k - m];
  return a.sign * row_dot(p, a.k, v);
}

// d = Jᵀ n. A bound's normal is ±e_j: d is ± row j of J (np loads instead of np² multiply-adds).
template <int NP>
void Workspace::compute_d(const Problem& p, const Active& a) {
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
double Workspace::reflector(int n, int q) {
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
void Workspace::add_column(int n) {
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
void Workspace::drop(int pos) {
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
void Workspace::readd_working_set(const Problem& p, double pivot_tol) {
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
    if (!(d2 > pivot_tol * std::sqrt(d1 + d2 * d2))) continue;
    add_column<NP>(n);
    W_.push_back(a);
    free_[a.k] = 0.0;
  }
}

// The minimiser of ½xᵀHx + gᵀx on {N_Wᵀx = b_W} and its multipliers:
//   v = R⁻ᵀ b_W,  x = J₁ v - J₂ J₂ᵀ g,  u = R⁻¹ (v + J₁ᵀ g).
template <int NP>
void Workspace::primal_dual_from_working_set(const Problem& p) {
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
void Workspace::invert_r() {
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
inline void Workspace::multiply_rinv_transposed(int q, const double* b, double* v) const {
  const int np = np_;
  int j = 0;
  for (; j + 4 <= q; j += 4) {
    const double* T0 = T_.data() + static_cast<std::ptrdiff_t>(j) * np;
    dot4(T0, T0 + np, T0 + 2 * np, T0 + 3 * np, b, j + 4, v + j);
  }
  for (; j < q; ++j) v[j] = dot(T_.data() + static_cast<std::ptrdiff_t>(j) * np, b, j + 1);
}

}  // namespace duet::qp::detail
