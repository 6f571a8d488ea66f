// Tiny problems (n ≤ 6, ≤ 10 rows) against an independent oracle: enumerate every active set of
// at most n constraints (each on either side), solve its KKT system by LU, keep the feasible
// candidates and take the one of least objective (the optimum is the solution of its own active
// set's KKT system, and no feasible point is below it).

#include <gtest/gtest.h>

#include <functional>

#include <Eigen/LU>

#include "random_qp.hpp"

namespace duet::qp::testing {
namespace {

struct Oracle {
  bool feasible = false;
  VectorXd x;
  double objective = kInf;
};

// The constraint rows: the m rows of C, then the identity rows of the bounds.
Oracle brute_force(const Problem& p) {
  const int n = p.n(), m = p.m(), total = m + n;
  MatrixXd A(total, n);
  A << p.C, MatrixXd::Identity(n, n);
  VectorXd lo(total), hi(total);
  lo << p.l, p.lb;
  hi << p.u, p.ub;
  std::vector<int> sides;  // candidate (constraint, side) pairs: side 0 lower, 1 upper
  for (int i = 0; i < total; ++i) {
    if (lo[i] > -kInf) sides.push_back(2 * i);
    if (hi[i] < kInf && hi[i] != lo[i]) sides.push_back(2 * i + 1);
  }
  Oracle best;
  const int s = static_cast<int>(sides.size());
  std::vector<int> pick;
  // depth-first over subsets of `sides` with at most n members, one side per constraint
  std::function<void(int)> visit = [&](int start) {
    const int k = static_cast<int>(pick.size());
    MatrixXd K = MatrixXd::Zero(n + k, n + k);
    VectorXd rhs(n + k);
    K.topLeftCorner(n, n) = p.H;
    rhs.head(n) = -p.g;
    for (int t = 0; t < k; ++t) {
      const int i = pick[t] / 2;
      K.block(0, n + t, n, 1) = A.row(i).transpose();
      K.block(n + t, 0, 1, n) = A.row(i);
      rhs[n + t] = pick[t] % 2 ? hi[i] : lo[i];
    }
    Eigen::FullPivLU<MatrixXd> lu(K);
    if (lu.isInvertible()) {
      const VectorXd sol = lu.solve(rhs);
      const VectorXd x = sol.head(n);
      // every feasible candidate bounds the optimum from above; the optimum is one of them
      bool ok = true;
      const VectorXd Ax = A * x;
      for (int i = 0; i < total && ok; ++i) {
        const double tol = 1e-10 * (1.0 + std::abs(Ax[i]));
        ok = Ax[i] >= lo[i] - tol && Ax[i] <= hi[i] + tol;
      }
      if (ok) {
        const double f = 0.5 * x.dot(p.H * x) + p.g.dot(x);
        if (f < best.objective) {
          best = {true, x, f};
        }
      }
    }
    if (k == n) return;
    for (int c = start; c < s; ++c) {
      bool taken = false;
      for (int q : pick) taken |= q / 2 == sides[c] / 2;
      if (taken) continue;
      pick.push_back(sides[c]);
      visit(c + 1);
      pick.pop_back();
    }
  };
  visit(0);
  return best;
}

TEST(QpBruteForce, TinyProblemsAgreeWithActiveSetEnumeration) {
  std::mt19937_64 rng(314159);
  Solver solver;
  int count = 0, infeasible = 0;
  for (int t = 0; t < 400; ++t) {
    RandomSpec s;
    s.n = uniform_int(rng, 1, 6);
    s.m = uniform_int(rng, 0, 6);
    s.finite_bounds = uniform_int(rng, 0, std::min(s.n, 10 - s.m));
    s.active_rows = uniform_int(rng, 0, std::min(s.m, s.n));
    s.active_bounds = std::min(s.finite_bounds, uniform_int(rng, 0, s.n - s.active_rows));
    s.equalities = uniform_int(rng, 0, s.active_rows);
    s.duplicates = s.m > 0 && s.m < 9 ? uniform_int(rng, 0, 1) : 0;
    s.condition = 1e2;
    Generated gen = random_qp(rng, s);
    // half of the problems: move the data so that x* is no longer the answer (the oracle decides)
    if (t % 2) {
      for (int j = 0; j < s.n; ++j) gen.p.g[j] += uniform(rng, -2.0, 2.0);
    }
    const Oracle oracle = brute_force(gen.p);
    const Result& r = solver.solve(gen.p);
    ++count;
    if (!oracle.feasible) {
      ++infeasible;
      EXPECT_EQ(r.status, Status::Infeasible) << "problem " << t;
      continue;
    }
    ASSERT_EQ(r.status, Status::Optimal) << "problem " << t;
    EXPECT_NEAR(r.objective, oracle.objective, 1e-9 * (1.0 + std::abs(oracle.objective))) << "problem " << t;
    EXPECT_LT((r.x - oracle.x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + oracle.x.lpNorm<Eigen::Infinity>()))
        << "problem " << t;
  }
  EXPECT_EQ(count, 400);
  EXPECT_LT(infeasible, 40);
}

}  // namespace
}  // namespace duet::qp::testing
