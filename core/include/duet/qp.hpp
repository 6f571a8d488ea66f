#pragma once
// Dense convex QP (SPEC §3):
//
//   minimize    ½ xᵀ H x + gᵀ x
//   subject to  l  ≤ C x ≤ u        (m two-sided rows; l_i = u_i is an equality; ±∞ allowed)
//               lb ≤   x ≤ ub       (n simple bounds; ±∞ allowed)
//
// H (n×n) symmetric positive definite. The solver knows nothing of robots.
//
// CONTRACT (shared with the controller; extend, do not break):
//   qp::Problem   holds the data; resize(n, m) sizes it once (H = I, g = 0, C = 0, l = lb = -∞,
//                 u = ub = +∞ after a resize).
//   qp::Solver    sized once (constructor or resize); solve() allocates nothing once sized;
//                 keeps its working set between calls and warm-starts from it unless told not to.
//   qp::Result    status, x, objective, multipliers, active set, iterations.

#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "duet/types.hpp"

namespace duet::qp {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Status {
  Optimal,           // KKT conditions hold
  Infeasible,        // no x satisfies the constraints (proven by the dual ray)
  IterationLimit,    // Settings::max_iterations reached; x is the last iterate (not feasible)
  NumericalFailure,  // factorisation broke down (H not positive definite, ...)
  Invalid,           // inconsistent sizes, l > u, NaN in the data
};
std::string_view to_string(Status s);

struct Problem {
  MatrixXd H;  // n×n
  VectorXd g;  // n
  MatrixXd C;  // m×n
  VectorXd l, u;    // m
  VectorXd lb, ub;  // n

  Problem() = default;
  Problem(int n, int m) { resize(n, m); }
  void resize(int n, int m);
  int n() const { return static_cast<int>(H.rows()); }
  int m() const { return static_cast<int>(C.rows()); }
};

struct Settings {
  int max_iterations = 1000;
  double feasibility_tol = 1e-9;  // [NUMERIC] a constraint violated by less counts as satisfied
  double pivot_tol = 1e-12;       // [NUMERIC] below this a new active row is linearly dependent
  // judge the rows of the scan from C x in single precision with a proven bound on its error, and
  // only the rows the bound leaves in doubt in double (docs/qp.md "The float scan"); false: every
  // scan in double. Either way every constraint added is violated, and every optimum declared
  // passes, by the double scan's test.
  bool float_scan = true;
  // the scans of one C in double before its float copy is built (~0.5 µs for 50×19, paid back at
  // ~30 ns a scan): a warm sequence on unchanged H and C builds it once, a cold solve (~16 scans of
  // its C) does not
  int float_scan_after = 32;
};

struct Result {
  Status status = Status::Invalid;
  VectorXd x;        // n
  double objective = 0.0;
  // multipliers, signed: H x + g + Cᵀ y_rows + y_bounds = 0 at the optimum, with y_i ≥ 0 where the
  // upper side is active, y_i ≤ 0 where the lower side is, 0 where inactive.
  VectorXd y_rows;   // m
  VectorXd y_bounds; // n
  int iterations = 0;
  int active_rows = 0;    // rows in the final working set
  int active_bounds = 0;  // bounds in the final working set
  // the final working set in the order it was built: row i as i, bound j as m + j (capacity n,
  // reserved by Solver::resize)
  std::vector<int> active;
  bool warm_started = false;  // the solve began from the previous working set
  // H or C had changed and the previous working set's own equality-constrained problem (for an
  // empty one, the unconstrained minimum) gave the optimum directly: no J = L⁻ᵀQ built,
  // iterations = 0; see docs/qp.md "Warm start"
  bool direct = false;
};

class Solver {
 public:
  Settings settings;

  Solver() = default;
  Solver(int n, int m) { resize(n, m); }
  // Sizes every workspace for problems up to n variables and m rows; storage only grows.
  void resize(int n, int m);
  // What the caller knows of p against the previous call. `detect`: H and C are compared bit for bit
  // with the matrices the factorisation was built from. `vectors_only`: the caller promises that H and
  // C are those of the previous call (only g, l, u, lb, ub moved, as in qpOASES' hotstart on vectors
  // or DAQP's update flags), which skips that comparison; a broken promise gives a wrong answer (a
  // debug build checks it). When the promise holds the result is bit for bit the same either way.
  enum class Changes { detect, vectors_only };

  // Solves p. Warm-starts from the working set of the previous call when the sizes match (also when
  // H and C have changed), cold otherwise or after reset(). Allocates nothing once sized.
  const Result& solve(const Problem& p, Changes changes = Changes::detect);
  // Forget the working set: the next solve starts cold.
  void reset();
  const Result& result() const { return result_; }

 private:
  // One member of the working set: the constraint nᵀx ≥ b with n = sign·c_k, b = l_k (sign +1) or
  // n = -c_k, b = -u_k (sign -1); k < m is a row of C, k ≥ m the bound of x_{k-m}.
  struct Active {
    int k = 0;
    int sign = 1;
    bool equality = false;  // l = u: never dropped, multiplier of either sign
  };

  // The solve is instantiated for the padded size NP = n rounded up to a multiple of 4 (4 ... 32),
  // so that the loops over J's columns have compile-time trip counts; NP = 0 is the run-time size.
  template <int NP> const Result& solve_padded(const Problem& p, Changes changes);
  bool validate(const Problem& p) const;
  // l = u for row k < m, lb = ub for bound k - m (from sides_: valid after compute_thresholds)
  bool is_equality(int k) const { return sides_[k] == -sides_[k + sides_stride_]; }
  template <int NP> bool factorize(const Problem& p);  // L Lᵀ = H, J = L⁻ᵀ
  bool compute_row_scale(const Problem& p);   // 1/‖c_i‖; false for a NaN or ±∞ in C
  double normal_dot(const Problem& p, const Active& a, const double* v) const;  // nᵀv
  // b of nᵀx ≥ b: l_k or -u_k for a row, lb or -ub for a bound; an index, not a branch (W mixes
  // rows, bounds and sides unpredictably)
  double rhs(const Active& a) const { return sides_[a.k + ((1 - a.sign) >> 1) * sides_stride_]; }
  template <int NP> void compute_d(const Problem& p, const Active& a);           // d = Jᵀn
  template <int NP> double reflector(int n, int q);  // Householder vector of d₂, w = J₂v; ‖d₂‖
  template <int NP> void add_column(int n);          // J₂ ← J₂P, R(:,q) = [d₁; ‖d₂‖]
  template <int NP> void drop(int pos);               // remove W[pos], re-triangularise R, rotate J
  template <int NP> void readd_working_set(const Problem& p);  // warm start on new H, C
  template <int NP> void primal_dual_from_working_set(const Problem& p);  // x, u on W (EQP)
  template <int NP> void invert_r();  // T_ = R⁻¹ for the EQP of an unchanged W
  void multiply_rinv_transposed(int q, const double* b, double* v) const;  // v = R⁻ᵀb with T_
  bool compute_thresholds(const Problem& p);  // lo_, hi_, sides_; false for an invalid l, u, lb or ub
  // s = C x and the scan; 0 when none is violated. allow_float: the rows may be judged by Ĉ in float
  double most_violated(const Problem& p, Active& add, bool allow_float = true);
  // the rows' upper bounds from Ĉ in float, with the largest and the first row of its block
  bool float_scan_rows(int n, int m, double& best_value, int& best_first);
  void build_float_rows(const Problem& p);             // Ĉ = float(diag(1/‖c_i‖) C), ‖ĉ_i‖₁
  bool solve_working_set_directly(const Problem& p);    // Result::direct
  // Result from x_, u_ and W; objective_known: eqp_objective_ is the objective at x_
  void finish(const Problem& p, Status s, int iterations, bool objective_known = false);

  Result result_;
  int nmax_ = 0, mmax_ = 0;  // sized capacity
  int n_ = -1, m_ = -1;      // sizes of the last factorised problem
  bool factor_valid_ = false;   // J_, R_ hold the factorisation of H_seen_, C_seen_ and W_
  bool keep_working_set_ = false;
  int updates_since_factorization_ = 0;

  // J_ and R_ are np×np with leading dimension np = n rounded up to a multiple of 4; the padding
  // rows and columns of J_ are zero, and so are the padding entries of x_, d_, z_, w_, g_.
  int np_ = 0;
  VectorXd J_;  // J = L⁻ᵀQ (Goldfarb–Idnani 1983, §3), column-major np×np
  VectorXd R_;  // upper triangular: Qᵀ L⁻¹ N_W = [R; 0], column-major, leading dimension np
  VectorXd rinv_;             // 1 / R(j, j)
  // R⁻¹ (leading dimension np) while rinv_matrix_valid_: built when a warm start finds W on the same
  // R, dropped by any change of R; the EQP then multiplies by it instead of substituting
  VectorXd T_;
  bool rinv_matrix_valid_ = false;
  VectorXd H_seen_, C_seen_;  // the matrices J_ was built from, to detect an unchanged H, C
  VectorXd row_scale_;        // m: 1/‖c_i‖ (1 for a zero row)
  VectorXd x_, s_, d_, z_, r_, u_, v_, w_, g_;  // iterate, C x, Jᵀn, step, R⁻¹d, multipliers, scratch, g
  VectorXd hv_;               // the Householder vector of the pending add (scaled)
  double eqp_objective_ = 0.0;  // ½xᵀHx + gᵀx at the x of primal_dual_from_working_set
  double hbeta_ = 0.0, hscale_ = 1.0, hsigma_ = 0.0;  // its β, scale and ‖d₂‖/scale
  VectorXd lo_, hi_;          // m + n: the scan's thresholds, l/‖c‖ - tol(1 + |l|/‖c‖), u/‖c‖ + ...
  // 2(m + n): b of either side of constraint k, l_k (or lb) at k, -u_k (or -ub) at k + m + n
  VectorXd sides_;
  int sides_stride_ = 0;  // m + n
  VectorXd free_;             // m + n: 1 outside the working set, 0 in it
  VectorXd scan_;             // m + n: the scaled excess of each constraint over its threshold
  // the float scan's rows: Ĉ (pad4(m)×n, built for the C of J after Settings::float_scan_after
  // double scans of it), ‖ĉ_i‖₁, Ĉx and x in float
  Eigen::VectorXf float_rows_, float_s_, float_x_;
  VectorXd float_row_l1_;
  bool float_rows_valid_ = false;  // float_rows_ is Ĉ of the C that J was built with
  int double_scans_ = 0;           // scans of this C in double so far, up to Settings::float_scan_after
  std::vector<Active> W_;            // the working set, capacity n
  std::vector<Active> W_old_;        // scratch for readd_working_set
  // solve_working_set_directly: G = [H_FF N_F; N_Fᵀ 0] with its border row, overwritten by L of
  // G = L D Lᵀ; 1/L(j,j); z = [x_F; -u_rows]
  VectorXd eqp_G_, eqp_linv_, eqp_z_;
  std::vector<int> eqp_free_, eqp_row_pos_, eqp_bound_pos_;  // F; the positions in W of its rows, its bounds
  std::vector<int> eqp_row_k_;  // the rows of W: their index in C and side
  VectorXd eqp_row_sign_;
};

}  // namespace duet::qp
