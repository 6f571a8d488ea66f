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
// r = R⁻¹ J₁ᵀ n (J₁: first q columns of J, J₂: the rest). J and R are updated by Givens rotations
// when a constraint enters or leaves W, never recomputed within a solve.

#include <algorithm>
#include <cmath>
#include <cstring>

#include "duet/qp.hpp"

namespace duet::qp {
namespace {

// [NUMERIC] after this many Givens updates on the same J, the next solve rebuilds it from H (the
// orthogonality of Q degrades by about one rounding error per rotation)
constexpr int kRefactorAfterUpdates = 20000;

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

// columns a, b of J (length n) <- (c·a + s·b, -s·a + c·b): J' = J G keeps J Jᵀ = H⁻¹
inline void rotate_columns(double* a, double* b, int n, const Givens& G) {
  for (int i = 0; i < n; ++i) {
    const double ai = a[i], bi = b[i];
    a[i] = G.c * ai + G.s * bi;
    b[i] = G.c * bi - G.s * ai;
  }
}

inline bool finite_or_inf(double v) { return !std::isnan(v); }

}  // namespace

void Solver::resize(int n, int m) {
  if (n <= nmax_ && m <= mmax_) return;
  nmax_ = std::max(nmax_, n);
  mmax_ = std::max(mmax_, m);
  J_.resize(nmax_, nmax_);
  R_.resize(nmax_, nmax_);
  H_seen_.resize(static_cast<Eigen::Index>(nmax_) * nmax_);
  C_seen_.resize(static_cast<Eigen::Index>(mmax_) * nmax_);
  row_scale_.resize(mmax_);
  x_.resize(nmax_);
  s_.resize(mmax_);
  d_.resize(nmax_);
  z_.resize(nmax_);
  r_.resize(nmax_);
  u_.resize(nmax_ + 1);
  v_.resize(nmax_);
  w_.resize(std::max(nmax_, 1));
  W_.reserve(nmax_);
  W_old_.reserve(nmax_);
  in_W_.assign(mmax_ + nmax_, 0);
  result_.active.reserve(nmax_);
  W_.clear();  // in_W_ was cleared by assign
  factor_valid_ = false;
  keep_working_set_ = false;
  n_ = m_ = -1;
}

void Solver::reset() {
  for (const Active& a : W_) in_W_[a.k] = 0;
  W_.clear();
  keep_working_set_ = false;
}

bool Solver::validate(const Problem& p, bool check_matrices) const {
  const int n = p.n(), m = p.m();
  if (p.H.cols() != n || p.g.size() != n || p.lb.size() != n || p.ub.size() != n) return false;
  if ((m > 0 && p.C.cols() != n) || p.l.size() != m || p.u.size() != m) return false;
  if (!p.g.allFinite()) return false;
  if (check_matrices && (!p.H.allFinite() || !p.C.allFinite())) return false;
  for (int i = 0; i < m; ++i) {
    if (!finite_or_inf(p.l[i]) || !finite_or_inf(p.u[i]) || p.l[i] > p.u[i] || p.l[i] == kInf || p.u[i] == -kInf)
      return false;
  }
  for (int j = 0; j < n; ++j) {
    if (!finite_or_inf(p.lb[j]) || !finite_or_inf(p.ub[j]) || p.lb[j] > p.ub[j] || p.lb[j] == kInf ||
        p.ub[j] == -kInf)
      return false;
  }
  return true;
}

// H = Uᵀ U (U = Lᵀ upper triangular, kept in R_ as scratch), then J = U⁻¹ = L⁻ᵀ.
bool Solver::factorize(const Problem& p) {
  const int n = p.n();
  const int ld = nmax_;
  double* U = R_.data();
  double* J = J_.data();
  double hmax = 0.0;
  for (int j = 0; j < n; ++j) hmax = std::max(hmax, std::abs(p.H(j, j)));
  for (int j = 0; j < n; ++j) {
    double* Uj = U + static_cast<std::ptrdiff_t>(j) * ld;
    for (int i = 0; i < j; ++i) {
      const double* Ui = U + static_cast<std::ptrdiff_t>(i) * ld;
      double sum = p.H(i, j);
      for (int k = 0; k < i; ++k) sum -= Ui[k] * Uj[k];
      Uj[i] = sum / Ui[i];
    }
    double sum = p.H(j, j);
    for (int k = 0; k < j; ++k) sum -= Uj[k] * Uj[k];
    // [NUMERIC] a pivot below 1e-14 of the largest diagonal: H is not (numerically) positive definite
    if (!(sum > 1e-14 * hmax)) return false;
    Uj[j] = std::sqrt(sum);
  }
  // U J = I, column by column (column-oriented back substitution)
  for (int j = 0; j < n; ++j) {
    double* Jj = J + static_cast<std::ptrdiff_t>(j) * ld;
    for (int i = 0; i < n; ++i) Jj[i] = 0.0;
    Jj[j] = 1.0;
    for (int k = j; k >= 0; --k) {
      const double* Uk = U + static_cast<std::ptrdiff_t>(k) * ld;
      const double xk = Jj[k] / Uk[k];
      Jj[k] = xk;
      for (int i = 0; i < k; ++i) Jj[i] -= xk * Uk[i];
    }
  }
  updates_since_factorization_ = 0;
  return true;
}

void Solver::compute_row_scale(const Problem& p) {
  const int n = p.n(), m = p.m();
  auto scale = row_scale_.head(m);
  scale.setZero();
  for (int j = 0; j < n; ++j) scale += p.C.col(j).cwiseAbs2();
  for (int i = 0; i < m; ++i) scale[i] = scale[i] > 0.0 ? 1.0 / std::sqrt(scale[i]) : 1.0;
}

double Solver::normal_dot(const Problem& p, const Active& a, const double* v) const {
  const int n = p.n(), m = p.m();
  if (a.k >= m) return a.sign * v[a.k - m];
  double sum = 0.0;
  for (int j = 0; j < n; ++j) sum += p.C(a.k, j) * v[j];
  return a.sign * sum;
}

double Solver::rhs(const Problem& p, const Active& a) const {
  const int m = p.m();
  if (a.k >= m) return a.sign > 0 ? p.lb[a.k - m] : -p.ub[a.k - m];
  return a.sign > 0 ? p.l[a.k] : -p.u[a.k];
}

bool Solver::is_equality(const Problem& p, int k) const {
  const int m = p.m();
  return k < m ? p.l[k] == p.u[k] : p.lb[k - m] == p.ub[k - m];
}

// d = Jᵀ n. A bound's normal is ±e_j: d is ± row j of J (n loads instead of n² flops).
void Solver::compute_d(const Problem& p, const Active& a) {
  const int n = p.n(), m = p.m();
  auto J = J_.topLeftCorner(n, n);
  if (a.k >= m) {
    const int j = a.k - m;
    for (int i = 0; i < n; ++i) d_[i] = a.sign * J(j, i);
    return;
  }
  for (int j = 0; j < n; ++j) w_[j] = a.sign * p.C(a.k, j);
  d_.head(n).noalias() = J.transpose() * w_.head(n);
}

// Adds the normal whose d = Jᵀn is in d_ as column q of R: rotations zero d[q+1..n-1] from the
// bottom up and are applied to the columns of J (Goldfarb–Idnani, §4 "adding a constraint").
void Solver::add_column(int n) {
  const int q = static_cast<int>(W_.size());
  const int ld = nmax_;
  double* J = J_.data();
  for (int i = n - 1; i > q; --i) {
    if (d_[i] == 0.0) continue;
    const Givens G = givens(d_[i - 1], d_[i]);
    d_[i - 1] = G.h;
    d_[i] = 0.0;
    rotate_columns(J + static_cast<std::ptrdiff_t>(i - 1) * ld, J + static_cast<std::ptrdiff_t>(i) * ld, n, G);
  }
  for (int i = 0; i <= q; ++i) R_(i, q) = d_[i];
  ++updates_since_factorization_;
}

// Removes W[pos]: its column leaves R, the Hessenberg part left behind is zeroed by rotations of
// rows (pos, pos+1), (pos+1, pos+2), ..., applied to the columns of J as well (§4 "dropping").
void Solver::drop(int n, int pos) {
  const int q = static_cast<int>(W_.size());
  const int ld = nmax_;
  in_W_[W_[pos].k] = 0;
  for (int j = pos; j < q - 1; ++j) {
    W_[j] = W_[j + 1];
    u_[j] = u_[j + 1];
    for (int i = 0; i <= j + 1; ++i) R_(i, j) = R_(i, j + 1);
  }
  W_.pop_back();
  double* J = J_.data();
  for (int j = pos; j < q - 1; ++j) {
    const Givens G = givens(R_(j, j), R_(j + 1, j));
    R_(j, j) = G.h;
    R_(j + 1, j) = 0.0;
    for (int k = j + 1; k < q - 1; ++k) {
      const double a = R_(j, k), b = R_(j + 1, k);
      R_(j, k) = G.c * a + G.s * b;
      R_(j + 1, k) = G.c * b - G.s * a;
    }
    rotate_columns(J + static_cast<std::ptrdiff_t>(j) * ld, J + static_cast<std::ptrdiff_t>(j + 1) * ld, n, G);
  }
  ++updates_since_factorization_;
}

// Warm start on a new H or C: J = L⁻ᵀ is fresh, the previous working set is added back in its order;
// a normal that is (numerically) a combination of those before it is left out.
void Solver::readd_working_set(const Problem& p) {
  const int n = p.n();
  W_old_.clear();
  for (const Active& a : W_) {
    W_old_.push_back(a);
    in_W_[a.k] = 0;
  }
  W_.clear();
  for (Active a : W_old_) {
    if (!std::isfinite(rhs(p, a))) continue;
    a.equality = is_equality(p, a.k);
    compute_d(p, a);
    const int q = static_cast<int>(W_.size());
    const double d2 = d_.segment(q, n - q).norm();
    if (!(d2 > settings.pivot_tol * d_.head(n).norm())) continue;
    add_column(n);
    W_.push_back(a);
    in_W_[a.k] = 1;
  }
}

// The minimiser of ½xᵀHx + gᵀx on {N_Wᵀx = b_W} and its multipliers:
//   v = R⁻ᵀ b_W,  x = J₁ v - J₂ J₂ᵀ g,  u = R⁻¹ (v + J₁ᵀ g).
void Solver::primal_dual_from_working_set(const Problem& p) {
  const int n = p.n();
  const int q = static_cast<int>(W_.size());
  auto J = J_.topLeftCorner(n, n);
  // v = R⁻ᵀ b (forward substitution, columns of R are contiguous)
  for (int j = 0; j < q; ++j) {
    double sum = rhs(p, W_[j]);
    for (int i = 0; i < j; ++i) sum -= R_(i, j) * v_[i];
    v_[j] = sum / R_(j, j);
  }
  // z = Jᵀ g; w = [v; -z₂]; x = J w
  z_.head(n).noalias() = J.transpose() * p.g;
  for (int i = 0; i < q; ++i) w_[i] = v_[i];
  for (int i = q; i < n; ++i) w_[i] = -z_[i];
  x_.head(n).noalias() = J * w_.head(n);
  // u = R⁻¹ (v + z₁) (back substitution)
  for (int i = 0; i < q; ++i) u_[i] = v_[i] + z_[i];
  for (int j = q - 1; j >= 0; --j) {
    u_[j] /= R_(j, j);
    for (int i = 0; i < j; ++i) u_[i] -= u_[j] * R_(i, j);
  }
}

void Solver::finish(const Problem& p, Status status, int iterations) {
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
    w_.head(n).noalias() = p.H * res.x;
    res.objective = 0.5 * res.x.dot(w_.head(n)) + p.g.dot(res.x);
  }
  const int q = static_cast<int>(W_.size());
  for (int j = 0; j < q; ++j) {
    Active& a = W_[j];
    // an equality with a negative multiplier is the same constraint seen from its other side:
    // flip it so that every member of W carries u ≥ 0 into the next warm start
    if (status == Status::Optimal && a.equality && u_[j] < 0.0) {
      a.sign = -a.sign;
      u_[j] = -u_[j];
      for (int i = 0; i <= j; ++i) R_(i, j) = -R_(i, j);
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

const Result& Solver::solve(const Problem& p) {
  const int n = p.n(), m = p.m();
  if (n > nmax_ || m > mmax_) resize(std::max(n, nmax_), std::max(m, mmax_));
  result_.warm_started = false;
  if (!validate(p, false)) {
    reset();
    x_.setZero();
    finish(p, Status::Invalid, 0);
    return result_;
  }
  const bool sizes_match = n == n_ && m == m_;
  const bool warm = keep_working_set_ && sizes_match;
  if (!warm) reset();
  const std::size_t hbytes = sizeof(double) * static_cast<std::size_t>(n) * n;
  const std::size_t cbytes = sizeof(double) * static_cast<std::size_t>(m) * n;
  const bool same_matrices = factor_valid_ && sizes_match &&
                             updates_since_factorization_ < kRefactorAfterUpdates &&
                             std::memcmp(H_seen_.data(), p.H.data(), hbytes) == 0 &&
                             (m == 0 || std::memcmp(C_seen_.data(), p.C.data(), cbytes) == 0);
  if (!same_matrices) {
    factor_valid_ = false;
    if (!validate(p, true)) {
      reset();
      x_.setZero();
      finish(p, Status::Invalid, 0);
      return result_;
    }
    if (n > 0) std::memcpy(H_seen_.data(), p.H.data(), hbytes);
    if (m > 0) std::memcpy(C_seen_.data(), p.C.data(), cbytes);
    n_ = n;
    m_ = m;
    compute_row_scale(p);
    if (!factorize(p)) {
      reset();
      x_.setZero();
      finish(p, Status::NumericalFailure, 0);
      return result_;
    }
    factor_valid_ = true;
    if (warm) readd_working_set(p);
  } else {
    // same H and C: J and R still describe W; drop members whose side became unbounded
    for (int j = static_cast<int>(W_.size()) - 1; j >= 0; --j) {
      if (!std::isfinite(rhs(p, W_[j]))) {
        drop(n, j);
      } else {
        W_[j].equality = is_equality(p, W_[j].k);
      }
    }
  }
  result_.warm_started = warm && !W_.empty();

  // start: the minimiser on W; members with a negative multiplier leave until u ≥ 0 (the dual
  // method needs a dual-feasible start)
  int iterations = 0;
  for (;;) {
    primal_dual_from_working_set(p);
    int worst = -1;
    double most_negative = 0.0;
    for (int j = 0; j < static_cast<int>(W_.size()); ++j) {
      if (!W_[j].equality && u_[j] < most_negative) {
        most_negative = u_[j];
        worst = j;
      }
    }
    if (worst < 0) break;
    drop(n, worst);
  }

  const double tol = settings.feasibility_tol;
  bool x_fresh = true;  // x_ and u_ were just computed from W, not accumulated by steps
  for (;;) {
    // choose the most violated constraint (violation scaled by 1/‖c_i‖)
    Active add;
    double worst = 0.0;
    if (m > 0) s_.head(m).noalias() = p.C * x_.head(n);
    for (int i = 0; i < m; ++i) {
      if (in_W_[i]) continue;
      const double sc = row_scale_[i];
      if (p.l[i] > -kInf) {
        const double viol = (p.l[i] - s_[i]) * sc;
        if (viol > tol * (1.0 + std::abs(p.l[i]) * sc) && viol > worst) {
          worst = viol;
          add = {i, 1, false};
        }
      }
      if (p.u[i] < kInf) {
        const double viol = (s_[i] - p.u[i]) * sc;
        if (viol > tol * (1.0 + std::abs(p.u[i]) * sc) && viol > worst) {
          worst = viol;
          add = {i, -1, false};
        }
      }
    }
    for (int j = 0; j < n; ++j) {
      if (in_W_[m + j]) continue;
      const double viol_low = p.lb[j] - x_[j];
      if (viol_low > tol * (1.0 + std::abs(p.lb[j])) && viol_low > worst) {
        worst = viol_low;
        add = {m + j, 1, false};
      }
      const double viol_up = x_[j] - p.ub[j];
      if (viol_up > tol * (1.0 + std::abs(p.ub[j])) && viol_up > worst) {
        worst = viol_up;
        add = {m + j, -1, false};
      }
    }
    if (worst == 0.0) {
      if (x_fresh) break;
      // recompute x and u from W to shed the rounding the steps accumulated, then check again
      primal_dual_from_working_set(p);
      for (int j = 0; j < static_cast<int>(W_.size()); ++j) {
        if (!W_[j].equality) u_[j] = std::max(u_[j], 0.0);
      }
      x_fresh = true;
      continue;
    }
    add.equality = is_equality(p, add.k);
    const double b_add = rhs(p, add);

    // add `add` to W: partial (dual) steps drop blocking members until the full step is possible
    double u_add = 0.0;
    for (;;) {
      compute_d(p, add);
      const int q = static_cast<int>(W_.size());
      const double d2 = d_.segment(q, n - q).norm();
      const bool dependent = !(d2 > settings.pivot_tol * d_.head(n).norm());
      // r = R⁻¹ d₁
      for (int i = 0; i < q; ++i) r_[i] = d_[i];
      for (int j = q - 1; j >= 0; --j) {
        r_[j] /= R_(j, j);
        for (int i = 0; i < j; ++i) r_[i] -= r_[j] * R_(i, j);
      }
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
      // t2: the primal step that satisfies `add`; z = J₂ d₂
      double t2 = kInf;
      if (!dependent) {
        z_.head(n).noalias() = J_.topLeftCorner(n, n).rightCols(n - q) * d_.segment(q, n - q);
        const double zn = normal_dot(p, add, z_.data());
        const double slack = normal_dot(p, add, x_.data()) - b_add;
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
        x_.head(n) += t * z_.head(n);
        x_fresh = false;
      }
      if (t2 <= t1) {
        add_column(n);
        W_.push_back(add);
        in_W_[add.k] = 1;
        u_[q] = u_add;
        break;
      }
      u_[block] = 0.0;
      drop(n, block);
    }
  }
  finish(p, Status::Optimal, iterations);
  return result_;
}

}  // namespace duet::qp
