// solve() allocates nothing once the solver is sized: every malloc/calloc/realloc of the process
// is counted (glibc's allocator is wrapped below), around warmed-up cold, warm and drifting solves.
// Eigen's own guard is on too in this translation unit (EIGEN_RUNTIME_NO_MALLOC).

#define EIGEN_RUNTIME_NO_MALLOC
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <vector>

#include "qp_file.hpp"

#include "malloc_counter.hpp"
using duet::test::g_allocations;
using duet::test::g_counting;

namespace duet::qp {
namespace {

struct CountAllocations {
  CountAllocations() {
#if DUET_COUNT_MALLOC
    g_allocations = 0;
    g_counting = true;
#endif
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~CountAllocations() { stop(); }
  long stop() {
    Eigen::internal::set_is_malloc_allowed(true);
#if DUET_COUNT_MALLOC
    g_counting = false;
    return g_allocations;
#else
    return 0;
#endif
  }
};

TEST(QpNoMalloc, TheCounterSeesAnAllocation) {
#if !DUET_COUNT_MALLOC
  GTEST_SKIP() << "malloc is not counted under the sanitizers";
#else
  CountAllocations count;
  std::vector<int>* v = new std::vector<int>(100);
  const long n = count.stop();
  delete v;
  EXPECT_GE(n, 2);
#endif
}

TEST(QpNoMalloc, SolveAllocatesNothingOnceSized) {
  app::IkShapedQp cold_gen(3), seq(4);
  Solver solver(app::IkShapedQp::kN, app::IkShapedQp::kRows);
  // warm up: one solve of each kind sizes the result vectors
  solver.solve(cold_gen.problem());
  long allocations = 0;
  int optimal = 0;
  for (int step = 0; step < 200; ++step) {
    seq.step(step >= 100);  // 100 steps with g, l, u, lb, ub drifting, then H and C too
    const Problem& p = seq.problem();
    if (step % 50 == 0) solver.reset();  // cold solves as well
    CountAllocations count;
    const Result& r = solver.solve(p);
    allocations += count.stop();
    optimal += r.status == Status::Optimal;
  }
  // an infeasible problem (l > reachable) and an invalid one
  Problem bad = seq.problem();
  bad.lb[0] = 1e3;
  bad.ub[0] = 1e3 + 1;
  bad.C.row(0).setZero();
  bad.C(0, 0) = 1.0;
  bad.u[0] = 0.0;
  bad.l[0] = -1.0;
  {
    CountAllocations count;
    const Result& r = solver.solve(bad);
    allocations += count.stop();
    EXPECT_EQ(r.status, Status::Infeasible);
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(optimal, 200);
}

}  // namespace
}  // namespace duet::qp
