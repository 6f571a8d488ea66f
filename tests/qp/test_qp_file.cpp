// The problem file: what it reads, what it refuses (with file, line and key), and that the
// writer's output reads back as the same problem.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "duet/error.hpp"
#include "qp_file.hpp"
#include "random_qp.hpp"

namespace duet::qp::testing {
namespace {

const std::filesystem::path kData = DUET_TEST_DATA_DIR "/qp";

// q holds p's data bit for bit
void expect_same_problem(const Problem& q, const Problem& p) {
  EXPECT_EQ(q.H, p.H);
  EXPECT_EQ(q.g, p.g);
  EXPECT_EQ(q.C, p.C);
  EXPECT_EQ(q.l, p.l);
  EXPECT_EQ(q.u, p.u);
  EXPECT_EQ(q.lb, p.lb);
  EXPECT_EQ(q.ub, p.ub);
}

TEST(QpFile, Hs21ReadsAndSolvesToItsKnownOptimum) {
  const auto problems = app::read_qp_file(kData / "hs21.json");
  ASSERT_EQ(problems.size(), 1u);
  const Problem& p = problems[0].problem;
  EXPECT_EQ(p.n(), 2);
  EXPECT_EQ(p.m(), 1);
  EXPECT_EQ(p.u[0], kInf);
  Solver solver;
  const Result& r = solver.solve(p);
  ASSERT_EQ(r.status, Status::Optimal);
  // HS21: x* = (2, 0), f* = 0.04 without the constant -100
  EXPECT_NEAR(r.objective, 0.04, 1e-12);
  EXPECT_NEAR(r.x[0], 2.0, 1e-12);
  EXPECT_NEAR(r.x[1], 0.0, 1e-12);
}

TEST(QpFile, JsonLinesHoldOneProblemPerLineAndBigValuesAreInfinite) {
  const auto problems = app::read_qp_file(kData / "sequence.jsonl");
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[1].where, (kData / "sequence.jsonl").string() + ":2");
  EXPECT_EQ(problems[1].problem.l[0], -kInf);
  EXPECT_EQ(problems[2].problem.u[0], kInf);
  EXPECT_EQ(problems[2].problem.ub[1], 1.0);
  EXPECT_EQ(problems[0].problem.lb[0], -kInf);  // a missing key: no such part
  Solver solver;
  // line 1: x = (0.5, 1.5) is where x₀ + x₁ ≤ 2 cuts the unconstrained (1, 2.5)
  const Result& r = solver.solve(problems[0].problem);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_NEAR(r.x[0], 0.25, 1e-12);
  EXPECT_NEAR(r.x[1], 1.75, 1e-12);
  // line 3 asks x₀ + x₁ ≥ 3 with x ≤ 1: infeasible
  EXPECT_EQ(solver.solve(problems[2].problem).status, Status::Infeasible);
}

TEST(QpFile, MalformedFilesNameTheFileTheLineAndTheKey) {
  try {
    app::read_qp_file(kData / "bad_row.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "C");
    EXPECT_EQ(e.where(), (kData / "bad_row.json").string() + ":4");
    EXPECT_NE(std::string(e.what()).find("row 0"), std::string::npos) << e.what();
  }
  try {
    app::read_qp_file(kData / "bad_line.jsonl");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "g");
    EXPECT_EQ(e.where(), (kData / "bad_line.jsonl").string() + ":2");
  }
  EXPECT_THROW(app::parse_qp_json("{\"H\": [[1]], \"q\": [1]}", "x.json"), InputError);   // unknown key
  EXPECT_THROW(app::parse_qp_json("{\"H\": [[1, 2], [3, 1]]}", "x.json"), InputError);    // not symmetric
  EXPECT_THROW(app::parse_qp_json("{\"H\": [[1]], \"g\": [1, 2]}", "x.json"), InputError);  // sizes
  try {
    app::parse_qp_json("{\n\"H\": [[1]],\n\"g\": [1,]}", "x.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().substr(0, 8), "x.json:3");
  }
}

TEST(QpFile, WrittenProblemsReadBackBitForBit) {
  std::mt19937_64 rng(5);
  for (int t = 0; t < 20; ++t) {
    RandomSpec s;
    s.n = uniform_int(rng, 1, 12);
    s.m = uniform_int(rng, 0, 20);
    s.active_rows = std::min(s.m, 2);
    s.finite_bounds = uniform_int(rng, 0, s.n);
    const Problem p = random_qp(rng, s).p;
    std::ostringstream out;
    app::write_qp_json(out, p);
    const std::string text = out.str();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
    expect_same_problem(app::parse_qp_json(text, "written"), p);
  }
}

// Sides at the wrong infinity (l or lb at +∞, u or ub at -∞: no point satisfies them, and the solver
// says `invalid`) are written so that they read back as they were, not as the open side that null
// stands for (found by fuzz_qp_file; the input is in tests/fuzz/regressions/fuzz_qp_file)
TEST(QpFile, SidesAtTheWrongInfinityReadBackAsThemselves) {
  Problem p(2, 2);
  p.H << 2.0, 0.0, 0.0, 2.0;
  p.g << -2.0, -5.0;
  p.C << 1.0, 1.0, 1.0, -1.0;
  p.l << kInf, -kInf;
  p.u << 2.0, -kInf;
  p.lb << -kInf, kInf;
  p.ub << -kInf, kInf;
  std::ostringstream out;
  app::write_qp_json(out, p);
  const Problem q = app::parse_qp_json(out.str(), "written");
  EXPECT_EQ(q.l, p.l) << out.str();
  EXPECT_EQ(q.u, p.u) << out.str();
  EXPECT_EQ(q.lb, p.lb) << out.str();
  EXPECT_EQ(q.ub, p.ub) << out.str();
  EXPECT_EQ(Solver().solve(q).status, Status::Invalid);
}

// `duet bench qp --write-problems`: the files hold the bench's problems bit for bit, in its order
// (cold: IkShapedQp(seed + k); warm and drift: IkShapedQp(seed) after k + 1 steps), and a folder that
// cannot be made is a RuntimeFailure that names it
TEST(QpFile, BenchProblemsWrittenAreTheOnesTheBenchTimes) {
  const auto dir = std::filesystem::temp_directory_path() / "duet_test_bench_problems";
  std::filesystem::remove_all(dir);
  constexpr std::uint64_t kSeed = 7;
  app::write_bench_qp_problems(dir, kSeed, 3, 4);
  const auto cold = app::read_qp_file(dir / "cold.jsonl");
  ASSERT_EQ(cold.size(), 3u);
  for (int k = 0; k < 3; ++k) expect_same_problem(cold[k].problem, app::IkShapedQp(kSeed + k).problem());
  for (const bool drift : {false, true}) {
    const auto steps = app::read_qp_file(dir / (drift ? "drift.jsonl" : "warm.jsonl"));
    ASSERT_EQ(steps.size(), 4u);
    app::IkShapedQp gen(kSeed);
    for (int k = 0; k < 4; ++k) {
      gen.step(drift);
      expect_same_problem(steps[k].problem, gen.problem());
    }
    // the drift sequence moves H and C, the warm one does not
    EXPECT_EQ(steps[3].problem.H == steps[0].problem.H, !drift);
  }
  std::filesystem::remove_all(dir);
  const auto file = std::filesystem::temp_directory_path() / "duet_test_bench_problems_file";
  { std::ofstream(file) << "x"; }
  try {
    app::write_bench_qp_problems(file / "sub", kSeed, 1, 1);
    ADD_FAILURE() << "no error for a folder under a file";
  } catch (const RuntimeFailure& e) {
    EXPECT_NE(std::string(e.what()).find((file / "sub").string()), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace duet::qp::testing
