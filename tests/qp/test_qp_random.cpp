// The solver against KKT conditions and known optima on seeded random problems, infeasible
// problems built with a Farkas certificate, and warm starts against cold solves.

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "random_qp.hpp"

namespace duet::qp::testing {
namespace {

// DUET_QP_TEST_SCALE divides the problem counts (e.g. 4 under the sanitizers)
int scaled(int count) {
  const char* env = std::getenv("DUET_QP_TEST_SCALE");
  const int divisor = env ? std::max(1, std::atoi(env)) : 1;
  return std::max(1, count / divisor);
}

RandomSpec random_spec(std::mt19937_64& rng) {
  RandomSpec s;
  // sizes across the range, small ones more often
  const int size_class = uniform_int(rng, 0, 9);
  s.n = size_class < 5 ? uniform_int(rng, 1, 8) : (size_class < 8 ? uniform_int(rng, 9, 24) : uniform_int(rng, 25, 64));
  const int mmax = size_class < 8 ? std::min(256, 6 * s.n + 8) : 256;
  s.m = uniform_int(rng, 0, mmax);
  const int shape = uniform_int(rng, 0, 9);
  if (shape == 0) s.m = 0;  // bounds only
  s.finite_bounds = shape == 1 ? 0 : (shape == 2 ? uniform_int(rng, 0, s.n) : -1);  // rows only, some
  const int active = uniform_int(rng, 0, s.n);  // active sets of every size
  s.active_rows = std::min(s.m, s.finite_bounds == 0 ? active : uniform_int(rng, 0, active));
  s.active_bounds = std::min(active - s.active_rows, s.finite_bounds < 0 ? s.n : s.finite_bounds);
  s.equalities = uniform_int(rng, 0, 3) == 0 ? uniform_int(rng, 0, s.active_rows) : 0;
  if (s.m > 0 && uniform_int(rng, 0, 3) == 0) {
    s.duplicates = uniform_int(rng, 1, 4);
    s.combinations = uniform_int(rng, 0, 3);
    s.zero_rows = uniform_int(rng, 0, 1);
  }
  s.condition = std::pow(10.0, uniform(rng, 0.0, 4.0));
  return s;
}

TEST(QpRandom, KktHoldsAndOptimumIsFoundOnTenThousandProblems) {
  std::mt19937_64 rng(20261213);
  // the default solver (scanning in double: most cold solves end within Settings::float_scan_after
  // scans) and one on the float scan from each C's first scan on
  Solver solvers[2];
  solvers[1].settings.float_scan_after = 0;
  const int count = scaled(10000);
  double worst_kkt = 0.0, worst_x = 0.0;
  int failures = 0;
  for (int t = 0; t < count && failures <= 10; ++t) {
    const RandomSpec s = random_spec(rng);
    const Generated gen = random_qp(rng, s);
    const double f_star = 0.5 * gen.x_star.dot(gen.p.H * gen.x_star) + gen.p.g.dot(gen.x_star);
    for (Solver& solver : solvers) {
      const char* scan = solver.settings.float_scan_after == 0 ? "float scan" : "default";
      solver.reset();
      const Result& r = solver.solve(gen.p);
      ASSERT_EQ(r.status, Status::Optimal) << scan << " problem " << t << " n=" << s.n << " m=" << gen.p.m();
      const KktResidual k = kkt_residual(gen.p, r);
      const double dx = (r.x - gen.x_star).lpNorm<Eigen::Infinity>() / (1.0 + gen.x_star.lpNorm<Eigen::Infinity>());
      worst_kkt = std::max(worst_kkt, k.worst());
      worst_x = std::max(worst_x, dx);
      if (k.worst() > 1e-9) {
        ++failures;
        ADD_FAILURE() << scan << " problem " << t << " n=" << s.n << " m=" << gen.p.m() << " stat=" << k.stationarity
                      << " primal=" << k.primal << " dual=" << k.dual << " compl=" << k.complementarity;
      }
      // x* is the unique minimiser: the objective agrees to rounding, x to within the amplification
      // of the 1e-9 feasibility tolerance by the active set's conditioning
      EXPECT_NEAR(r.objective, f_star, 1e-9 * (1.0 + std::abs(f_star))) << scan << " problem " << t;
      EXPECT_LT(dx, 1e-5) << scan << " problem " << t;
    }
  }
  RecordProperty("worst_kkt", std::to_string(worst_kkt));
  std::printf("worst scaled KKT residual %.3g, worst relative x error %.3g over %d problems, both scans\n", worst_kkt,
              worst_x, count);
}

TEST(QpRandom, InfeasibleProblemsAreReportedInfeasible) {
  std::mt19937_64 rng(7);
  Solver solver;
  const int count = scaled(2000);
  for (int t = 0; t < count; ++t) {
    const int n = uniform_int(rng, 1, 40);
    const int k = uniform_int(rng, 1, std::min(n + 3, 12));
    const Problem p = infeasible_qp(rng, n, k, uniform_int(rng, 0, 60), uniform_int(rng, 0, 1) == 1);
    const Result& r = solver.solve(p);
    ASSERT_EQ(r.status, Status::Infeasible) << "problem " << t << " n=" << n << " k=" << k;
  }
}

TEST(QpRandom, InfeasibleBoundsAndEqualitiesAreReportedInfeasible) {
  Solver solver;
  // a row that no point of the box reaches: x ∈ [-1, 1]², x₀ + x₁ ≥ 2.5
  Problem box(2, 1);
  box.lb.setConstant(-1.0);
  box.ub.setConstant(1.0);
  box.C << 1.0, 1.0;
  box.l[0] = 2.5;
  EXPECT_EQ(solver.solve(box).status, Status::Infeasible);
  // two equalities that contradict each other: x₀ + x₁ = 1 and 2x₀ + 2x₁ = 3
  Problem eq(3, 2);
  eq.C << 1.0, 1.0, 0.0, 2.0, 2.0, 0.0;
  eq.l << 1.0, 3.0;
  eq.u = eq.l;
  EXPECT_EQ(solver.solve(eq).status, Status::Infeasible);
  // a zero row that asks 0 ≥ 1
  Problem zero(2, 1);
  zero.l[0] = 1.0;
  EXPECT_EQ(solver.solve(zero).status, Status::Infeasible);
  // and the next solve, on a feasible problem, is optimal (nothing was kept)
  Problem fine(2, 1);
  fine.C << 1.0, 1.0;
  fine.l[0] = 1.0;
  const Result& r = solver.solve(fine);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_NEAR(r.x[0], 0.5, 1e-14);
  EXPECT_NEAR(r.x[1], 0.5, 1e-14);
  EXPECT_NEAR(r.y_rows[0], -0.5, 1e-14);
}

// The solve runs in an np×np layout (n rounded up to 4) with zero padding, instantiated per padded
// size: one solver reused across sizes that share a padded size (17, 18, 19, 20), across the run-time
// path (n > 32) and back, warm and cold, gives bit for bit what a fresh solver gives.
TEST(QpRandom, ASolverReusedAcrossSizesMatchesAFreshOne) {
  std::mt19937_64 rng(4242);
  Solver reused;
  const int sizes[] = {19, 17, 20, 18, 19, 33, 5, 40, 19, 1, 4, 8, 19};
  int compared = 0;
  for (int round = 0; round < 3; ++round) {
    for (const int n : sizes) {
      RandomSpec s;
      s.n = n;
      s.m = uniform_int(rng, 0, 3 * n);
      s.active_rows = std::min(s.m, uniform_int(rng, 0, n / 2));
      s.active_bounds = uniform_int(rng, 0, n - s.active_rows);
      const Generated gen = random_qp(rng, s);
      if (round == 1) reused.reset();  // cold across sizes; warm attempts (sizes differ) otherwise
      const Result r = reused.solve(gen.p);
      Solver fresh;
      const Result& f = fresh.solve(gen.p);
      ASSERT_EQ(r.status, Status::Optimal) << "n " << n;
      ASSERT_EQ(f.status, Status::Optimal) << "n " << n;
      // the same operations in the same order: identical bits
      for (int j = 0; j < n; ++j) ASSERT_EQ(r.x[j], f.x[j]) << "n " << n << " x[" << j << "]";
      ASSERT_EQ(r.objective, f.objective) << "n " << n;
      ASSERT_EQ(r.iterations, f.iterations) << "n " << n;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 39);
}

// a problem for a warm-start sequence: n in [2, nmax], up to 3n rows, up to n/2 of them active
RandomSpec sequence_spec(std::mt19937_64& rng, int nmax) {
  RandomSpec s;
  s.n = uniform_int(rng, 2, nmax);
  s.m = uniform_int(rng, 0, 3 * s.n);
  s.active_rows = std::min(s.m, uniform_int(rng, 0, s.n / 2));
  s.active_bounds = uniform_int(rng, 0, s.n - s.active_rows);
  s.equalities = uniform_int(rng, 0, 1) ? std::min(1, s.active_rows) : 0;
  return s;
}

// one step of a sequence: g and the rows' sides move (an equality row stays one)
void drift_vectors(std::mt19937_64& rng, std::normal_distribution<double>& N01, Problem& p) {
  for (int j = 0; j < p.n(); ++j) p.g[j] += 0.05 * N01(rng);
  for (int i = 0; i < p.m(); ++i) {
    const double shift = 0.02 * N01(rng);
    p.l[i] += shift;
    p.u[i] += p.l[i] == p.u[i] - shift ? shift : 0.02 * std::abs(N01(rng)) + shift;
  }
}

// a sequence in which g, the bounds and (half of the time) H and C drift: every warm-started
// solve agrees with a cold solve of the same problem
TEST(QpRandom, WarmStartReturnsTheColdAnswer) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> N01;
  Solver warm, cold;
  const int sequences = scaled(60);
  int warm_solves = 0, infeasible = 0;
  for (int sq = 0; sq < sequences; ++sq) {
    const RandomSpec s = sequence_spec(rng, 30);
    Generated gen = random_qp(rng, s);
    const bool drift_matrices = sq % 2 == 1;
    warm.reset();
    for (int step = 0; step < 40; ++step) {
      Problem& p = gen.p;
      drift_vectors(rng, N01, p);
      if (drift_matrices) {
        MatrixXd E = MatrixXd::Random(p.n(), p.n()) * 0.01;
        p.H += E * E.transpose();
        p.C += MatrixXd::Random(p.m(), p.n()) * 0.01;
      }
      const Result rw = warm.solve(p);
      cold.reset();
      const Result& rc = cold.solve(p);
      // the drift may close the feasible set: then both must say so
      ASSERT_EQ(rw.status, rc.status) << "sequence " << sq << " step " << step;
      if (rc.status != Status::Optimal) {
        ASSERT_EQ(rc.status, Status::Infeasible);
        ++infeasible;
        continue;
      }
      warm_solves += rw.warm_started;
      EXPECT_LT((rw.x - rc.x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + rc.x.lpNorm<Eigen::Infinity>()))
          << "sequence " << sq << " step " << step;
      EXPECT_NEAR(rw.objective, rc.objective, 1e-9 * (1.0 + std::abs(rc.objective)));
      EXPECT_LT(kkt_residual(p, rw).worst(), 1e-9);
    }
  }
  EXPECT_GT(warm_solves, sequences * 20);
  EXPECT_LT(infeasible, sequences * 4);
}

// g, l, u drift and H, C stay: a solver told so (Changes::vectors_only, which skips comparing H and C
// with the factorised copies) takes the same path as one that compares them, to the bit.
TEST(QpRandom, VectorsOnlyPromiseGivesTheComparedAnswerBitForBit) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N01;
  Solver compared, told;
  const int sequences = scaled(30);
  int warm_solves = 0, changed_sets = 0;
  for (int sq = 0; sq < sequences; ++sq) {
    const RandomSpec s = sequence_spec(rng, 40);
    Generated gen = random_qp(rng, s);
    Problem& p = gen.p;
    compared.reset();
    told.reset();
    std::vector<int> previous;
    for (int step = 0; step < 30; ++step) {
      drift_vectors(rng, N01, p);
      const Result& rc = compared.solve(p);
      const Result& rt = told.solve(p, step > 0 ? Solver::Changes::vectors_only : Solver::Changes::detect);
      ASSERT_EQ(rt.status, rc.status) << "sequence " << sq << " step " << step;
      EXPECT_EQ(rt.active, rc.active) << "sequence " << sq << " step " << step;
      EXPECT_EQ(rt.iterations, rc.iterations);
      EXPECT_EQ(rt.warm_started, rc.warm_started);
      if (rc.status != Status::Optimal) continue;
      EXPECT_TRUE(rt.x == rc.x) << "sequence " << sq << " step " << step;
      EXPECT_TRUE(rt.y_rows == rc.y_rows && rt.y_bounds == rc.y_bounds) << "sequence " << sq << " step " << step;
      EXPECT_EQ(rt.objective, rc.objective);
      EXPECT_LT(kkt_residual(p, rt).worst(), 1e-9);
      warm_solves += rt.warm_started;
      changed_sets += step > 0 && rc.active != previous;
      previous = rc.active;
    }
  }
  EXPECT_GT(warm_solves, sequences * 15);  // the promise was exercised on warm solves
  EXPECT_GT(changed_sets, sequences);      // and across changes of the working set
}

// H and C drift, the working set mostly stays: the warm start takes the direct path (the previous
// working set's own KKT system, Result::direct) on most steps, and every solve, direct or not,
// agrees with a cold solve in x, the objective and every multiplier, with bounds, equalities and
// duplicated rows in the working sets. (The direct path refuses what it cannot certify, so a wrong
// multiplier there shows as too few direct solves: the counts below are part of the test.)
TEST(QpRandom, DirectWarmStartOnNewMatricesAgreesWithColdSolves) {
  std::mt19937_64 rng(2026);
  Solver warm, cold;
  const int sequences = scaled(40);
  int solves = 0, direct = 0, with_bounds = 0, with_equalities = 0;
  for (int sq = 0; sq < sequences; ++sq) {
    RandomSpec s;
    s.n = uniform_int(rng, 3, 40);
    s.m = uniform_int(rng, 1, 3 * s.n);
    s.active_rows = std::min(s.m, uniform_int(rng, 1, s.n / 2 + 1));
    s.active_bounds = uniform_int(rng, 0, s.n - s.active_rows);
    s.equalities = uniform_int(rng, 0, 1) ? std::min(2, s.active_rows) : 0;
    s.duplicates = sq % 4 == 0 ? 2 : 0;
    s.degenerate = 0.0;
    Generated gen = random_qp(rng, s);
    Problem& p = gen.p;
    const MatrixXd H0 = p.H, C0 = p.C;
    MatrixXd E = MatrixXd::Random(p.n(), p.n());
    const MatrixXd dH = 0.02 * E * E.transpose() / p.n();
    const MatrixXd dC = 0.01 * MatrixXd::Random(p.m(), p.n());
    warm.reset();
    for (int step = 0; step < 30; ++step) {
      const double t = 0.05 * step;
      p.H = H0 + (1.0 - std::cos(t)) * dH;
      p.C = C0 + std::sin(t) * dC;
      const Result rw = warm.solve(p);
      cold.reset();
      const Result& rc = cold.solve(p);
      ASSERT_EQ(rc.status, Status::Optimal) << "sequence " << sq << " step " << step;
      ASSERT_EQ(rw.status, Status::Optimal) << "sequence " << sq << " step " << step;
      ++solves;
      if (rw.direct) {
        ++direct;
        EXPECT_EQ(rw.warm_started, !rw.active.empty());
        EXPECT_EQ(rw.iterations, 0);
        with_bounds += rw.active_bounds > 0;
        with_equalities += s.equalities > 0;
      }
      const double xs = 1.0 + rc.x.lpNorm<Eigen::Infinity>();
      const double ys = 1.0 + std::max(rc.y_rows.lpNorm<Eigen::Infinity>(), rc.y_bounds.lpNorm<Eigen::Infinity>());
      EXPECT_LT((rw.x - rc.x).lpNorm<Eigen::Infinity>(), 1e-9 * xs) << "sequence " << sq << " step " << step;
      EXPECT_NEAR(rw.objective, rc.objective, 1e-9 * (1.0 + std::abs(rc.objective)));
      // the multipliers are unique only for independent active normals: a duplicated row of C0,
      // perturbed by dC, becomes a nearly parallel one, and how y splits between the two depends on
      // the rounding (the KKT check below holds either way)
      if (s.duplicates == 0) {
        EXPECT_LT((rw.y_rows - rc.y_rows).lpNorm<Eigen::Infinity>(), 1e-8 * ys) << "sequence " << sq << " step " << step;
        EXPECT_LT((rw.y_bounds - rc.y_bounds).lpNorm<Eigen::Infinity>(), 1e-8 * ys)
            << "sequence " << sq << " step " << step;
      }
      EXPECT_LT(kkt_residual(p, rw).worst(), 1e-9) << "sequence " << sq << " step " << step;
    }
  }
  // the first solve of each sequence is cold, and a changed working set takes the full path
  // (at scale 1: 1,053 of 1,200 direct, 867 of them with bounds in W)
  EXPECT_GT(direct, solves * 3 / 4);
  EXPECT_GT(with_bounds, direct / 2);
  EXPECT_GT(with_equalities, 0);
}

// Two active rows at an angle θ: the direct path takes them while their distance in H's metric is
// well above kDirectPivot's 1e-3 of their length (θ = 1e-1), leaves them to the Goldfarb–Idnani
// factorisation below it (θ = 1e-4: 1.4e-4 of the length), and either way the answer is x*.
TEST(QpRandom, NearlyParallelRowsInTheWorkingSetGoTheFullWay) {
  for (const double theta : {1e-1, 1e-4}) {
    Problem p(3, 2);
    p.H = Eigen::Vector3d(2.0, 1.0, 3.0).asDiagonal();
    p.C.row(0) << 1.0, 0.0, 0.0;
    p.C.row(1) << std::cos(theta), std::sin(theta), 0.0;
    // both upper sides bind at x* = (1, 0.5, 0) with multipliers y = (1, 1): Hx* + g + Cᵀy = 0.
    // The change of H below moves y to (0.9, 1): the working set stays.
    const Eigen::Vector3d x_star(1.0, 0.5, 0.0);
    p.u = p.C * x_star;
    p.g = -(p.H * x_star + p.C.transpose() * Eigen::Vector2d(1.0, 1.0));
    Solver warm;
    ASSERT_EQ(warm.solve(p).status, Status::Optimal);
    ASSERT_EQ(warm.result().active_rows, 2) << "theta " << theta;
    p.H(0, 0) = 2.1;  // new H: the next solve is a warm start on changed matrices
    const Result rw = warm.solve(p);
    Solver cold;
    const Result& rc = cold.solve(p);
    ASSERT_EQ(rw.status, Status::Optimal);
    ASSERT_EQ(rc.status, Status::Optimal);
    EXPECT_EQ(rw.direct, theta > 1e-3) << "theta " << theta;
    EXPECT_TRUE(rw.warm_started);
    EXPECT_LT((rw.x - x_star).lpNorm<Eigen::Infinity>(), 1e-9) << "theta " << theta;
    EXPECT_LT((rw.x - rc.x).lpNorm<Eigen::Infinity>(), 1e-9) << "theta " << theta;
    EXPECT_NEAR(rw.y_rows[0], 0.9, 1e-6) << "theta " << theta;
    EXPECT_NEAR(rw.y_rows[1], 1.0, 1e-6) << "theta " << theta;
    EXPECT_LT(kkt_residual(p, rw).worst(), 1e-9) << "theta " << theta;
  }
}

// NaN or ±∞ anywhere in the data is `invalid`, and leaves no working set behind; finite entries
// too large to square (1e200) are valid.
TEST(QpRandom, NonFiniteDataIsInvalidAndHugeFiniteRowsAreNot) {
  std::mt19937_64 rng(7);
  RandomSpec s;
  s.n = 6;
  s.m = 8;
  s.active_rows = 2;
  s.active_bounds = 1;
  const Generated gen = random_qp(rng, s);
  Solver solver;
  ASSERT_EQ(solver.solve(gen.p).status, Status::Optimal);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double bad : {nan, kInf, -kInf}) {
    for (int where = 0; where < 3; ++where) {
      Problem p = gen.p;
      if (where == 0) p.H(2, 3) = bad;
      if (where == 1) p.C(5, 1) = bad;
      if (where == 2) p.g[4] = bad;
      EXPECT_EQ(solver.solve(p).status, Status::Invalid) << "value " << bad << " in part " << where;
      EXPECT_TRUE(solver.result().active.empty());
      // the next solve is cold and right
      const Result& r = solver.solve(gen.p);
      EXPECT_EQ(r.status, Status::Optimal);
      EXPECT_FALSE(r.warm_started);
    }
  }
  // a row scaled by 1e200 is the same constraint: the same x
  Problem big = gen.p;
  big.C.row(3) *= 1e200;
  big.l[3] *= 1e200;
  big.u[3] *= 1e200;
  solver.reset();
  const Result& r = solver.solve(big);
  ASSERT_EQ(r.status, Status::Optimal);
  Solver fresh;
  EXPECT_LT((r.x - fresh.solve(gen.p).x).lpNorm<Eigen::Infinity>(), 1e-9);
}

// The float scan (Settings::float_scan, the default) against every scan in double, on the random
// problems of the 10,000 (duplicated, combined and zero rows among them: the rows its bound leaves in
// doubt), each solved cold and then warm on the same H and C with moved vectors (where Ĉ is kept):
// the same status and, at the optimum, KKT to 1e-9 for both and the same x to 1e-9. Then a problem
// scaled so that x passes 1e30, where the float scan must stand aside.
TEST(QpRandom, FloatScanAgreesWithTheDoubleScan) {
  std::mt19937_64 rng(31);
  std::normal_distribution<double> N01;
  Solver with_float, in_double;
  with_float.settings.float_scan_after = 0;  // Ĉ from the first scan of each C on
  in_double.settings.float_scan = false;
  const int count = scaled(3000);
  int identical = 0, compared = 0;
  const auto compare = [&](const Problem& p, const char* what, int t) {
    const Result rf = with_float.solve(p);
    const Result& rd = in_double.solve(p);
    ASSERT_EQ(rf.status, rd.status) << what << " problem " << t;
    if (rd.status != Status::Optimal) return;
    ++compared;
    identical += rf.x == rd.x;
    EXPECT_LT(kkt_residual(p, rf).worst(), 1e-9) << what << " problem " << t;
    EXPECT_LT(kkt_residual(p, rd).worst(), 1e-9) << what << " problem " << t;
    EXPECT_LT((rf.x - rd.x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + rd.x.lpNorm<Eigen::Infinity>()))
        << what << " problem " << t;
  };
  for (int t = 0; t < count; ++t) {
    const RandomSpec s = random_spec(rng);
    Generated gen = random_qp(rng, s);
    with_float.reset();
    in_double.reset();
    compare(gen.p, "cold", t);
    for (int step = 0; step < 3; ++step) {
      drift_vectors(rng, N01, gen.p);
      compare(gen.p, "warm", t);
    }
  }
  std::printf("x bit for bit the same in %d of %d optimal solves\n", identical, compared);
  EXPECT_GT(compared, count * 3);
  // x beyond 1e30: g and the sides scaled by 1e32 scale x* alike
  RandomSpec s;
  s.n = 9;
  s.m = 12;
  s.active_rows = 3;
  s.active_bounds = 2;
  Generated gen = random_qp(rng, s);
  Problem big = gen.p;
  for (VectorXd* v : {&big.g, &big.l, &big.u, &big.lb, &big.ub}) *v *= 1e32;
  with_float.reset();
  in_double.reset();
  const Result rf = with_float.solve(big);
  const Result& rd = in_double.solve(big);
  ASSERT_EQ(rf.status, Status::Optimal);
  ASSERT_EQ(rd.status, Status::Optimal);
  EXPECT_GT(rd.x.lpNorm<Eigen::Infinity>(), 1e30);
  EXPECT_LT((rf.x - rd.x).lpNorm<Eigen::Infinity>(), 1e-9 * rd.x.lpNorm<Eigen::Infinity>());
  EXPECT_LT((rf.x / 1e32 - gen.x_star).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + gen.x_star.lpNorm<Eigen::Infinity>()));
}

// Sides that admit no x are `invalid`, on the path of a warm solve with the same H and C (only the
// vectors checked) and on that of new matrices alike: l > u, a NaN, l = +∞ or u = -∞, in a row or a
// bound, in the first pair of sides (the two-at-a-time pass) or the last (its tail); l = u and
// infinities on the open sides are valid.
TEST(QpRandom, SidesThatAdmitNoPointAreInvalidOnEveryPath) {
  std::mt19937_64 rng(11);
  RandomSpec s;
  s.n = 7;  // odd: the bounds' pass has a tail
  s.m = 9;  // and so has the rows'
  s.active_rows = 2;
  s.active_bounds = 1;
  const Generated gen = random_qp(rng, s);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    double lo, hi;
  };
  const Bad bads[] = {{1.0, 0.5}, {nan, 1.0}, {0.0, nan}, {kInf, kInf}, {-kInf, -kInf}, {kInf, 1e300}};
  for (const bool new_matrices : {false, true}) {
    for (const int where : {0, s.m - 1, s.m, s.m + s.n - 1}) {  // rows' first and last, bounds' first and last
      for (const Bad& bad : bads) {
        Solver solver;
        ASSERT_EQ(solver.solve(gen.p).status, Status::Optimal);
        Problem p = gen.p;
        if (new_matrices) p.H(0, 0) *= 1.5;
        double& lo = where < s.m ? p.l[where] : p.lb[where - s.m];
        double& hi = where < s.m ? p.u[where] : p.ub[where - s.m];
        lo = bad.lo;
        hi = bad.hi;
        EXPECT_EQ(solver.solve(p).status, Status::Invalid)
            << "sides " << bad.lo << ", " << bad.hi << " at " << where << (new_matrices ? ", new H" : "");
        EXPECT_TRUE(solver.result().active.empty());
        const Result& r = solver.solve(gen.p);  // the next solve is cold and right
        EXPECT_EQ(r.status, Status::Optimal);
        EXPECT_FALSE(r.warm_started);
      }
      // valid: an equality, and a side open to infinity
      for (const Bad good : {Bad{0.25, 0.25}, Bad{-kInf, kInf}, Bad{-kInf, 0.5}, Bad{0.5, kInf}}) {
        Solver solver;
        Problem p = gen.p;
        if (new_matrices) p.H(0, 0) *= 1.5;
        (where < s.m ? p.l[where] : p.lb[where - s.m]) = good.lo;
        (where < s.m ? p.u[where] : p.ub[where - s.m]) = good.hi;
        EXPECT_NE(solver.solve(p).status, Status::Invalid) << "sides " << good.lo << ", " << good.hi;
      }
    }
  }
}

}  // namespace
}  // namespace duet::qp::testing
