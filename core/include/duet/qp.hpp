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

#include "duet/detail/qp_workspace.hpp"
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
  Result result_;
  detail::Workspace ws_;  // the factorisation, the working set and every buffer (core/src/qp/)
};

}  // namespace duet::qp
