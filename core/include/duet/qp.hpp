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
};

class Solver {
 public:
  Settings settings;

  Solver() = default;
  Solver(int n, int m) { resize(n, m); }
  // Sizes every workspace for problems up to n variables and m rows; storage only grows.
  void resize(int n, int m);
  // Solves p. Warm-starts from the working set of the previous call when the sizes match (also when
  // H and C have changed), cold otherwise or after reset(). Allocates nothing once sized.
  const Result& solve(const Problem& p);
  // Forget the working set: the next solve starts cold.
  void reset();
  const Result& result() const { return result_; }

 private:
  Result result_;
  // the implementation's workspace follows (see qp.cpp)
};

}  // namespace duet::qp
