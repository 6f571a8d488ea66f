#pragma once
// The state of a qp::Solver between and during solves: the factorisation J, R of the working set,
// the scan's thresholds, the float scan's rows, the direct solve's KKT matrix and the scratch
// vectors, all sized by resize() and reused. Not part of the API: the routines declared here are
// defined in core/src/qp/ (docs/qp.md "Code layout").

#include <vector>

#include "duet/types.hpp"

namespace duet::qp {

struct Problem;
struct Settings;
struct Result;
enum class Status;

namespace detail {

// One member of the working set: the constraint nᵀx ≥ b with n = sign·c_k, b = l_k (sign +1) or
// n = -c_k, b = -u_k (sign -1); k < m is a row of C, k ≥ m the bound of x_{k-m}.
struct Active {
  int k = 0;
  int sign = 1;
  bool equality = false;  // l = u: never dropped, multiplier of either sign
};

class Workspace {
 public:
  // Sizes every buffer (and result's active set) for problems up to n variables and m rows; only grows.
  void resize(int n, int m, Result& result);
  // Forget the working set: the next solve starts cold.
  void reset();
  // Solver::solve for n padded to NP = pad4(n) ≤ 32 (compile-time trip counts over J's columns), or
  // NP = 0 for any n; vectors_only is Solver::Changes::vectors_only (core/src/qp/solve.cpp)
  template <int NP>
  const Result& solve(const Problem& p, bool vectors_only, const Settings& settings, Result& result);

 private:
  // How an attempt to add a constraint to W ended (add_constraint)
  enum class Added { yes, infeasible, iteration_limit };
  // The direct solve's KKT system (solve_working_set_directly): its sizes, and W's members by kind
  // in the eqp_ lists
  struct Eqp {
    int nf = 0, qr = 0, qb = 0;  // free variables, rows and bounds of W
    int nt = 0, ld = 0;          // nf + qr, and G's leading dimension pad4(nt + 1)
    int* F = nullptr;            // the free variables
    int* row_pos = nullptr;      // the position in W of its i-th row
    int* row_k = nullptr;        // and that row's index in C
    double* row_sign = nullptr;  // and its side
    int* bound_pos = nullptr;    // the position in W of its t-th bound
  };

  // --- the solve (solve.cpp) ---
  bool validate(const Problem& p) const;
  bool matrices_unchanged(const Problem& p, bool sizes_match, bool vectors_only) const;
  bool matrices_seen(const Problem& p) const;  // H, C bit for bit H_seen_, C_seen_
  template <int NP> bool start_on_new_matrices(const Problem& p, const Settings& settings, Result& res, bool warm);
  template <int NP> bool start_on_same_matrices(const Problem& p, const Settings& settings);
  template <int NP> void make_dual_feasible(const Problem& p);
  template <int NP> Status iterate(const Problem& p, const Settings& settings, int& iterations);
  template <int NP> Added add_constraint(const Problem& p, const Settings& settings, const Active& add, int& iterations,
                                         bool& x_fresh);
  double dual_step_limit(int q, int& block) const;  // t1 and the member that blocks it
  const Result& fail(const Problem& p, Result& res, Status status);  // Invalid or NumericalFailure
  // Result from x_, u_ and W; objective_known: eqp_objective_ is the objective at x_
  void finish(const Problem& p, Result& res, Status status, int iterations, bool objective_known = false);

  // --- J and R: factorised, updated, solved with (factor.hpp) ---
  template <int NP> bool factorize(const Problem& p);  // L Lᵀ = H, J = L⁻ᵀ
  double normal_dot(const Problem& p, const Active& a, const double* v) const;  // nᵀv
  template <int NP> void compute_d(const Problem& p, const Active& a);           // d = Jᵀn
  template <int NP> double reflector(int n, int q);  // Householder vector of d₂, w = J₂v; ‖d₂‖
  template <int NP> void add_column(int n);          // J₂ ← J₂P, R(:,q) = [d₁; ‖d₂‖]
  template <int NP> void drop(int pos);               // remove W[pos], re-triangularise R, rotate J
  template <int NP> void readd_working_set(const Problem& p, double pivot_tol);  // warm start on new H, C
  template <int NP> void primal_dual_from_working_set(const Problem& p);  // x, u on W (EQP)
  template <int NP> void invert_r();  // T_ = R⁻¹ for the EQP of an unchanged W
  void multiply_rinv_transposed(int q, const double* b, double* v) const;  // v = R⁻ᵀb with T_

  // --- the scan (scan.cpp) ---
  bool compute_row_scale(const Problem& p);  // 1/‖c_i‖; false for a NaN or ±∞ in C
  // lo_, hi_, sides_; false for an invalid l, u, lb or ub
  bool compute_thresholds(const Problem& p, double feasibility_tol);
  // s = C x and the scan; 0 when none is violated. allow_float: the rows may be judged by Ĉ in float
  double most_violated(const Problem& p, const Settings& settings, Active& add, bool allow_float = true);
  // the rows' upper bounds from Ĉ in float, with the largest and the first row of its block
  bool float_scan_rows(int n, int m, double& best_value, int& best_first);
  void build_float_rows(const Problem& p);  // Ĉ = float(diag(1/‖c_i‖) C), ‖ĉ_i‖₁

  // --- the direct solve of W's own equality-constrained problem (direct.cpp) ---
  bool solve_working_set_directly(const Problem& p, const Settings& settings);  // Result::direct
  bool gather_working_set(const Problem& p, Eqp& e);
  double build_kkt_matrix(const Problem& p, const Eqp& e);  // G with its border row; max |H_FF(j,j)|
  bool factor_kkt_matrix(const Eqp& e, double hmax);        // G = L D Lᵀ
  void solve_kkt_system(const Problem& p, const Eqp& e);    // x, u from L D Lᵀ
  bool certify_kkt(const Problem& p, const Settings& settings, const Eqp& e);

  // b of nᵀx ≥ b: l_k or -u_k for a row, lb or -ub for a bound; an index, not a branch (W mixes
  // rows, bounds and sides unpredictably)
  double rhs(const Active& a) const { return sides_[a.k + ((1 - a.sign) >> 1) * sides_stride_]; }
  // l = u for row k < m, lb = ub for bound k - m (from sides_: valid after compute_thresholds)
  bool is_equality(int k) const { return sides_[k] == -sides_[k + sides_stride_]; }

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

}  // namespace detail
}  // namespace duet::qp
