// The direct solve of a working set (Result::direct): a warm start on a new H or C first tries the
// previous working set W as the optimal one, by its own equality-constrained problem, before any
// J = L⁻ᵀ is built (docs/qp.md "Warm start").
//
// W's bounds fix their variables (x_B = b_B); on the free variables F its rows N_F (n = sign·c_k)
// leave the equality-constrained problem, Hx + g = N u and N_Wᵀx = b_W:
//
//   [H_FF  N_F] [  x_F ]   [ -g_F - H_FB x_B ]
//   [N_Fᵀ   0 ] [ -u_r ] = [ b_r - N_Bᵀ x_B  ]
//
// solved by one factorisation G = L D Lᵀ: the Cholesky factor of H_FF, then that of the Schur
// complement N_Fᵀ H_FF⁻¹ N_F (the range-space method); the bounds' multipliers come from the rows
// of Hx + g = N u that F does not cover. When every inequality of W has u ≥ 0, W's rows hold
// (to a tenth of the scan's tolerance) and the scan finds no violated constraint, (x, u)
// satisfies the KKT conditions: it is the optimum, for O((n_F + q_r)³/6) work instead of J = L⁻ᵀ and
// q reflections of it.

#include <algorithm>
#include <cmath>

#include "duet/qp.hpp"
#include "kernels.hpp"

namespace duet::qp::detail {
namespace {

// [NUMERIC] the direct solve accepts a row of W only when its squared distance from the rows before
// it, in H's metric, is above this fraction of its squared length (a distance above 1e-3 of the
// length)
constexpr double kDirectPivot = 1e-6;

}  // namespace

// The parts below are inlined into it (gnu::always_inline, as the parts of the solve in solve.cpp).
// True when (x_, u_) on W is the optimum. Otherwise (or on a nearly dependent row, a tiny pivot, an
// unbounded side) false: nothing the solve needs was changed but x_, u_, s_ and W's equality flags,
// which it recomputes.
bool Workspace::solve_working_set_directly(const Problem& p, const Settings& settings) {
  Eqp e;
  if (!gather_working_set(p, e)) return false;
  const double hmax = build_kkt_matrix(p, e);
  if (!factor_kkt_matrix(e, hmax)) return false;
  solve_kkt_system(p, e);
  return certify_kkt(p, settings, e);
}

// x_B from the bounds of W, the free variables F, and W's rows and bounds listed; false for an
// unbounded side or more rows than free variables
[[gnu::always_inline]] inline bool Workspace::gather_working_set(const Problem& p, Eqp& e) {
  const int n = p.n(), m = p.m();
  const int q = static_cast<int>(W_.size());
  e.F = eqp_free_.data();
  e.row_pos = eqp_row_pos_.data();
  e.row_k = eqp_row_k_.data();
  e.row_sign = eqp_row_sign_.data();
  e.bound_pos = eqp_bound_pos_.data();
  int* F = e.F;
  // F marked by 1 first, then listed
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
      e.bound_pos[qb++] = w;
    } else {
      e.row_pos[qr] = w;
      e.row_k[qr] = a.k;
      e.row_sign[qr++] = a.sign;
    }
  }
  int nf = 0;
  for (int j = 0; j < n; ++j) {
    if (F[j]) F[nf++] = j;  // nf ≤ j: overwrites only flags already read
  }
  if (qr > nf) return false;
  e.nf = nf;
  e.qr = qr;
  e.qb = qb;
  e.nt = nf + qr;
  e.ld = pad4(e.nt + 1);
  return true;
}

// G and the right-hand side r as a border row nt: only the lower triangle, column-major, leading
// dimension nt + 1 rounded up to 4 (aligned columns). Column c < nf is variable F[c].
[[gnu::always_inline]] inline double Workspace::build_kkt_matrix(const Problem& p, const Eqp& e) {
  const int n = p.n(), m = p.m();
  const int nf = e.nf, nt = e.nt;
  double* G = eqp_G_.data();
  const double* H = p.H.data();
  const double* C = p.C.data();
  const auto column = [G, &e](int j) { return G + static_cast<std::ptrdiff_t>(j) * e.ld; };
  double hmax = 0.0;
  for (int c = 0; c < nf; ++c) {
    const double* Hc = H + static_cast<std::ptrdiff_t>(e.F[c]) * n;  // H symmetric: row F[c] too
    const double* Cc = C + static_cast<std::ptrdiff_t>(e.F[c]) * m;
    double* Gc = column(c);
    for (int r = c; r < nf; ++r) Gc[r] = Hc[e.F[r]];
    for (int i = 0; i < e.qr; ++i) Gc[nf + i] = e.row_sign[i] * Cc[e.row_k[i]];
    double r = -p.g[e.F[c]];
    for (int t = 0; t < e.qb; ++t) {
      const int j = W_[e.bound_pos[t]].k - m;
      r -= Hc[j] * x_[j];
    }
    Gc[nt] = r;
    hmax = std::max(hmax, std::abs(Gc[c]));
  }
  for (int i = 0; i < e.qr; ++i) {
    const Active& a = W_[e.row_pos[i]];
    double* Gc = column(nf + i);
    for (int r = nf + i; r < nt; ++r) Gc[r] = 0.0;
    double b = rhs(a);
    for (int t = 0; t < e.qb; ++t) {
      const int j = W_[e.bound_pos[t]].k - m;
      b -= a.sign * C[a.k + static_cast<std::ptrdiff_t>(j) * m] * x_[j];
    }
    Gc[nt] = b;
  }
  return hmax;
}

// G = L D Lᵀ, D = +1 on the nf columns of H_FF, -1 on the qr of the Schur complement, in one
// left-looking pass (four columns per pass). L(j,j) = √|pivot| is kept; column j below the
// diagonal is scaled by D_j / L(j,j), which makes the border row ŷ = D L⁻¹ r. False on a pivot
// that fails its test (hmax: the largest |H_FF(j,j)|).
[[gnu::always_inline]] inline bool Workspace::factor_kkt_matrix(const Eqp& e, double hmax) {
  const int nf = e.nf, nt = e.nt, ld = e.ld;
  double* G = eqp_G_.data();
  double* linv = eqp_linv_.data();
  for (int j = 0; j < nt; ++j) {
    double* Gj = G + static_cast<std::ptrdiff_t>(j) * ld;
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
  return true;
}

// z = [x_F; -u_rows] = L⁻ᵀŷ (back substitution on the columns of L), then the multipliers in W's
// order: the rows' from z; a bound's (sign σ, variable j) from row j of Hx + g = Σ u_i n_i,
// u = σ((Hx + g)_j - Σ_rows u_i n_ij) (H symmetric: its column j)
[[gnu::always_inline]] inline void Workspace::solve_kkt_system(const Problem& p, const Eqp& e) {
  const int n = p.n(), m = p.m();
  const int nt = e.nt;
  const double* G = eqp_G_.data();
  const double* linv = eqp_linv_.data();
  double* z = eqp_z_.data();
  for (int j = nt - 1; j >= 0; --j) {
    const double* Gj = G + static_cast<std::ptrdiff_t>(j) * e.ld;
    z[j] = (Gj[nt] - dot(Gj + j + 1, z + j + 1, nt - j - 1)) * linv[j];
  }
  double* ur = z + e.nf;
  for (int i = 0; i < e.qr; ++i) ur[i] = -ur[i];
  for (int r = 0; r < e.nf; ++r) x_[e.F[r]] = z[r];

  const double* H = p.H.data();
  const double* C = p.C.data();
  for (int i = 0; i < e.qr; ++i) u_[e.row_pos[i]] = ur[i];
  for (int t = 0; t < e.qb; ++t) {
    const Active& a = W_[e.bound_pos[t]];
    const int j = a.k - m;
    double grad = dot(H + static_cast<std::ptrdiff_t>(j) * n, x_.data(), n) + p.g[j];
    const double* Cj = C + static_cast<std::ptrdiff_t>(j) * m;
    for (int i = 0; i < e.qr; ++i) grad -= ur[i] * e.row_sign[i] * Cj[e.row_k[i]];
    u_[e.bound_pos[t]] = a.sign * grad;
  }
}

// The KKT conditions at (x_, u_): dual feasibility (u ≥ 0 on the inequalities, as the full solve's
// start requires), no constraint outside W violated, and W's rows hold (the normal equations lose
// accuracy there first)
[[gnu::always_inline]] inline bool Workspace::certify_kkt(const Problem& p, const Settings& settings, const Eqp& e) {
  const int n = p.n();
  const int q = static_cast<int>(W_.size());
  for (int w = 0; w < q; ++w) {
    if (!std::isfinite(u_[w]) || (!W_[w].equality && u_[w] < 0.0)) return false;
  }
  if (!all_finite(x_.data(), n)) return false;
  Active add;
  if (most_violated(p, settings, add) != 0.0) return false;
  // [NUMERIC] W's rows to a tenth of the scan's tolerance, scaled alike
  const double tol = 0.1 * settings.feasibility_tol;
  for (int i = 0; i < e.qr; ++i) {
    const Active& a = W_[e.row_pos[i]];
    const double sc = row_scale_[a.k];
    const double b = rhs(a) * sc;
    if (!(std::abs(a.sign * s_[a.k] * sc - b) <= tol * (1.0 + std::abs(b)))) return false;
  }
  return true;
}

}  // namespace duet::qp::detail
