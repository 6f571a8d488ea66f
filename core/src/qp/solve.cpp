// The QP solver's driver: qp::Solver's API, the sizing of its workspace, and the solve itself, the
// dual active-set method of Goldfarb & Idnani (1983), "A numerically stable dual method for solving
// strictly convex quadratic programs", Math. Programming 27:1-33 (docs/qp.md "Algorithm").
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
// within a solve (factor.hpp). J and R live in an np×np block (np = n rounded up to 4, zero padding)
// and the solve is instantiated per np up to 32, so the loops over J's columns have compile-time
// trip counts (kernels.hpp).
//
// A warm start on a new H or C first tries the previous W as it is (direct.cpp): its own KKT system,
// factorised once, without J; only when that answer fails the KKT checks does the solve build J and
// R and re-add W.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

#include "duet/qp.hpp"
#include "factor.hpp"
#include "kernels.hpp"

namespace duet::qp {

void Solver::resize(int n, int m) { ws_.resize(n, m, result_); }

void Solver::reset() { ws_.reset(); }

// The solve instantiated for the padded size NP = pad4(n) (4 ... 32), so that the loops over J's
// columns have compile-time trip counts; NP = 0 is the run-time size.
const Result& Solver::solve(const Problem& p, Changes changes) {
  const bool vectors_only = changes == Changes::vectors_only;
  switch (detail::pad4(p.n())) {
    case 4: return ws_.solve<4>(p, vectors_only, settings, result_);
    case 8: return ws_.solve<8>(p, vectors_only, settings, result_);
    case 12: return ws_.solve<12>(p, vectors_only, settings, result_);
    case 16: return ws_.solve<16>(p, vectors_only, settings, result_);
    case 20: return ws_.solve<20>(p, vectors_only, settings, result_);
    case 24: return ws_.solve<24>(p, vectors_only, settings, result_);
    case 28: return ws_.solve<28>(p, vectors_only, settings, result_);
    case 32: return ws_.solve<32>(p, vectors_only, settings, result_);
    default: return ws_.solve<0>(p, vectors_only, settings, result_);
  }
}

namespace detail {
namespace {

// [NUMERIC] after this many updates (reflections, rotations) of the same J, the next solve rebuilds
// it from H (the orthogonality of Q degrades by about one rounding error per update)
constexpr int kRefactorAfterUpdates = 20000;

}  // namespace

// The parts of Workspace::solve (matrices_unchanged ... dual_step_limit) are one function split for
// reading, marked gnu::always_inline so that the split costs nothing: as calls (a non-inline member
// of a -fPIC library is never inlined) they made a cold solve ~4 % slower, measured.

void Workspace::resize(int n, int m, Result& result) {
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
  result.active.reserve(nmax_);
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

void Workspace::reset() {
  for (const Active& a : W_) free_[a.k] = 1.0;
  W_.clear();
  rinv_matrix_valid_ = false;
  keep_working_set_ = false;
}

// sizes and g finite (l ≤ u and lb ≤ ub are checked by compute_thresholds, H's and C's finiteness
// only when they changed)
bool Workspace::validate(const Problem& p) const {
  const int n = p.n(), m = p.m();
  if (p.H.cols() != n || p.g.size() != n || p.lb.size() != n || p.ub.size() != n) return false;
  if ((m > 0 && p.C.cols() != n) || p.l.size() != m || p.u.size() != m) return false;
  return all_finite(p.g.data(), n);
}

// A solve: validation; the start, from the factorisation of the previous call (same H and C), from
// the direct solve of the previous working set, or from a new J with W re-added; then the dual
// active-set iteration.
template <int NP>
const Result& Workspace::solve(const Problem& p, bool vectors_only, const Settings& settings, Result& res) {
  const int n = p.n(), m = p.m();
  if (n > nmax_ || m > mmax_) resize(std::max(n, nmax_), std::max(m, mmax_), res);
  res.warm_started = false;
  res.direct = false;
  if (!validate(p)) return fail(p, res, Status::Invalid);
  const bool sizes_match = n == n_ && m == m_;
  const bool warm = keep_working_set_ && sizes_match;
  if (!warm) reset();
  if (!matrices_unchanged(p, sizes_match, vectors_only)) {
    if (!start_on_new_matrices<NP>(p, settings, res, warm)) return res;
  } else if (!start_on_same_matrices<NP>(p, settings)) {
    return fail(p, res, Status::Invalid);
  }
  res.warm_started = warm && !W_.empty();
  make_dual_feasible<NP>(p);
  int iterations = 0;
  const Status status = iterate<NP>(p, settings, iterations);
  // on Optimal, x_ and eqp_objective_ are from the last primal_dual_from_working_set
  finish(p, res, status, iterations, status == Status::Optimal);
  return res;
}

// J and R still describe H and C: the sizes match, J has not taken too many updates, and H and C
// are bit for bit those J was built from (a caller's Changes::vectors_only stands for the
// comparison; a debug build makes it anyway)
[[gnu::always_inline]] inline bool Workspace::matrices_unchanged(const Problem& p, bool sizes_match,
                                                                 bool vectors_only) const {
  const bool same = factor_valid_ && sizes_match && updates_since_factorization_ < kRefactorAfterUpdates &&
                    (vectors_only || matrices_seen(p));
  assert(!same || matrices_seen(p));
  return same;
}

// H and C are bit for bit H_seen_ and C_seen_
[[gnu::always_inline]] inline bool Workspace::matrices_seen(const Problem& p) const {
  const int n = p.n(), m = p.m();
  const std::size_t hbytes = sizeof(double) * static_cast<std::size_t>(n) * n;
  const std::size_t cbytes = sizeof(double) * static_cast<std::size_t>(m) * n;
  return std::memcmp(H_seen_.data(), p.H.data(), hbytes) == 0 &&
         (m == 0 || std::memcmp(C_seen_.data(), p.C.data(), cbytes) == 0);
}

// New H or C: validated and measured; the previous W (empty too: the unconstrained minimum) may
// still be the optimal one, and then no J is needed (Result::direct); else J = L⁻ᵀ and W re-added.
// False when the solve ended here (res is its result).
template <int NP>
[[gnu::always_inline]] inline bool Workspace::start_on_new_matrices(const Problem& p, const Settings& settings,
                                                                    Result& res, bool warm) {
  const int n = p.n(), m = p.m();
  factor_valid_ = false;
  float_rows_valid_ = false;
  rinv_matrix_valid_ = false;
  double_scans_ = 0;
  // H finite, and C in compute_row_scale's pass over it (the rest was validated)
  if (!all_finite(p.H.data(), p.H.size()) || !compute_row_scale(p) ||
      !compute_thresholds(p, settings.feasibility_tol)) {
    fail(p, res, Status::Invalid);
    return false;
  }
  n_ = n;
  m_ = m;
  if (warm && solve_working_set_directly(p, settings)) {
    res.direct = true;
    res.warm_started = !W_.empty();
    finish(p, res, Status::Optimal, 0);
    return false;
  }
  if (n > 0) std::memcpy(H_seen_.data(), p.H.data(), sizeof(double) * static_cast<std::size_t>(n) * n);
  if (m > 0) std::memcpy(C_seen_.data(), p.C.data(), sizeof(double) * static_cast<std::size_t>(m) * n);
  if (!factorize<NP>(p)) {
    fail(p, res, Status::NumericalFailure);
    return false;
  }
  factor_valid_ = true;
  if (warm) readd_working_set<NP>(p, settings.pivot_tol);
  return true;
}

// Same H and C: J and R still describe W; members whose side became unbounded leave. False for
// invalid sides.
template <int NP>
[[gnu::always_inline]] inline bool Workspace::start_on_same_matrices(const Problem& p, const Settings& settings) {
  if (!compute_thresholds(p, settings.feasibility_tol)) return false;
  for (int j = static_cast<int>(W_.size()) - 1; j >= 0; --j) {
    if (!std::isfinite(rhs(W_[j]))) {
      drop<NP>(j);
    } else {
      W_[j].equality = is_equality(W_[j].k);
    }
  }
  // W carried over on the same R: its inverse serves this solve and, while W holds, the next ones
  if (!rinv_matrix_valid_ && !W_.empty()) invert_r<NP>();
  return true;
}

// The start: the minimiser on W; members with a negative multiplier leave (most negative first)
// until u ≥ 0 (the dual method needs a dual-feasible start)
template <int NP>
[[gnu::always_inline]] inline void Workspace::make_dual_feasible(const Problem& p) {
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
    if (worst < 0) return;
    drop<NP>(worst);
  }
}

// Goldfarb–Idnani's step 1: the most violated constraint (violation scaled by 1/‖c_i‖) is added to
// W, until none is violated at an x freshly computed from W. The status the solve ends with;
// iterations counts the adds and drops.
template <int NP>
[[gnu::always_inline]] inline Status Workspace::iterate(const Problem& p, const Settings& settings, int& iterations) {
  bool x_fresh = true;  // x_ and u_ were just computed from W, not accumulated by steps
  for (;;) {
    Active add;
    const double worst = most_violated(p, settings, add);
    if (worst == 0.0) {
      if (x_fresh) return Status::Optimal;
      // recompute x and u from W to shed the rounding the steps accumulated, then check again
      primal_dual_from_working_set<NP>(p);
      for (int j = 0; j < static_cast<int>(W_.size()); ++j) {
        if (!W_[j].equality) u_[j] = std::max(u_[j], 0.0);
      }
      x_fresh = true;
      continue;
    }
    add.equality = is_equality(add.k);
    switch (add_constraint<NP>(p, settings, add, iterations, x_fresh)) {
      case Added::yes: break;
      case Added::infeasible: return Status::Infeasible;
      case Added::iteration_limit: return Status::IterationLimit;
    }
  }
}

// Goldfarb–Idnani's step 2: adds `add` to W, partial (dual) steps dropping the blocking members
// until the full step is possible. Each step counts in iterations, up to Settings::max_iterations.
template <int NP>
[[gnu::always_inline]] inline Workspace::Added Workspace::add_constraint(const Problem& p, const Settings& settings,
                                                                          const Active& add, int& iterations,
                                                                          bool& x_fresh) {
  const int n = p.n(), m = p.m();
  const int np = len<NP>(pad4(n));
  const double b_add = rhs(add);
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
    int block = -1;
    const double t1 = dual_step_limit(q, block);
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
    // no step increases the dual along a direction that keeps it feasible: the dual is unbounded,
    // the primal infeasible (Goldfarb–Idnani, step 2(c)(i))
    if (t == kInf) return Added::infeasible;
    if (iterations >= settings.max_iterations) return Added::iteration_limit;
    ++iterations;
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
      return Added::yes;
    }
    u_[block] = 0.0;
    drop<NP>(block);
  }
}

// t1: the largest dual step that keeps u ≥ 0 on the inequalities of W, and the member that blocks
// it (-1 for none: t1 = ∞)
[[gnu::always_inline]] inline double Workspace::dual_step_limit(int q, int& block) const {
  double t1 = kInf;
  block = -1;
  for (int j = 0; j < q; ++j) {
    if (W_[j].equality || !(r_[j] > 0.0)) continue;
    const double t = u_[j] / r_[j];
    if (t < t1) {
      t1 = t;
      block = j;
    }
  }
  return t1;
}

// An invalid or numerically failed solve: no working set kept, x = NaN
const Result& Workspace::fail(const Problem& p, Result& res, Status status) {
  reset();
  x_.setZero();
  finish(p, res, status, 0);
  return res;
}

void Workspace::finish(const Problem& p, Result& res, Status status, int iterations, bool objective_known) {
  const int n = p.n(), m = p.m();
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
}  // namespace detail
}  // namespace duet::qp
