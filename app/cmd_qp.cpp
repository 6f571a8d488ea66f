// duet qp solve FILE...   solve problem files (docs/qp.md), warm-starting each from the previous
// duet bench qp           cold / warm / drift solve times on IK-shaped problems

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "build_info.hpp"
#include "commands.hpp"
#include "qp_file.hpp"

namespace duet::app {
namespace {

using Clock = std::chrono::steady_clock;

double microseconds(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

nlohmann::json vector_json(const VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);  // NaN/inf print as null
  return a;
}

void run_solve(const std::vector<std::string>& args, bool as_json, bool cold, int max_iterations) {
  // read everything first: a malformed file stops the command before any output
  std::vector<QpFileProblem> problems;
  for (const auto& path : expand_qp_paths(args)) {
    auto more = read_qp_file(path);
    for (auto& q : more) problems.push_back(std::move(q));
  }
  qp::Solver solver;
  solver.settings.max_iterations = max_iterations;
  for (const QpFileProblem& q : problems) {
    const qp::Problem& p = q.problem;
    solver.resize(p.n(), p.m());
    if (cold) solver.reset();
    const auto t0 = Clock::now();
    const qp::Result& r = solver.solve(p);
    const double us = microseconds(Clock::now() - t0);
    if (as_json) {
      nlohmann::json j;
      j["problem"] = q.where;
      j["n"] = p.n();
      j["m"] = p.m();
      j["status"] = std::string(qp::to_string(r.status));
      j["objective"] = r.objective;
      j["x"] = vector_json(r.x);
      j["y_rows"] = vector_json(r.y_rows);
      j["y_bounds"] = vector_json(r.y_bounds);
      j["active_rows"] = r.active_rows;
      j["active_bounds"] = r.active_bounds;
      j["iterations"] = r.iterations;
      j["warm_started"] = r.warm_started;
      j["direct"] = r.direct;
      j["solve_us"] = us;
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%s: n=%d m=%d  %s  objective %.10g  iterations %d  active %d rows + %d bounds%s  %.1f us\n",
                  q.where.c_str(), p.n(), p.m(), std::string(qp::to_string(r.status)).c_str(), r.objective, r.iterations,
                  r.active_rows, r.active_bounds, r.direct ? " (warm, direct)" : (r.warm_started ? " (warm)" : ""), us);
      if (p.n() <= 12 && r.status != qp::Status::Invalid && r.status != qp::Status::NumericalFailure) {
        std::printf("  x =");
        for (Eigen::Index i = 0; i < r.x.size(); ++i) std::printf(" %.10g", r.x[i]);
        std::printf("\n");
      }
    }
  }
}

struct Figure {
  double median = 0.0, p99 = 0.0;
};
Figure summarize(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Figure f;
  if (v.empty()) return f;
  f.median = v[v.size() / 2];
  f.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())))];
  return f;
}

void run_bench(bool as_json, std::uint64_t seed) {
  constexpr int kCold = IkShapedQp::kColdProblems, kSteps = IkShapedQp::kSequenceSteps;
  // reference in the same run: an Eigen LLT of the same 19×19 H and one solve
  std::vector<double> llt_us, cold_us, warm_us, told_us, drift_us, cold_iterations;
  int changes_warm = 0, changes_drift = 0, direct_drift = 0, optimal = 0, total = 0;
  double active_sum = 0.0;
  {
    qp::Solver solver(IkShapedQp::kN, IkShapedQp::kRows);
    Eigen::LLT<MatrixXd> llt(IkShapedQp::kN);
    VectorXd x(IkShapedQp::kN);
    for (int k = 0; k < kCold; ++k) {
      IkShapedQp gen(seed + static_cast<std::uint64_t>(k));
      const qp::Problem& p = gen.problem();
      auto t0 = Clock::now();
      llt.compute(p.H);
      x = llt.solve(p.g);
      llt_us.push_back(microseconds(Clock::now() - t0));
      solver.reset();
      t0 = Clock::now();
      const qp::Result& r = solver.solve(p);
      cold_us.push_back(microseconds(Clock::now() - t0));
      cold_iterations.push_back(r.iterations);
      optimal += r.status == qp::Status::Optimal;
      active_sum += r.active_rows + r.active_bounds;
      ++total;
    }
  }
  // pass 0: warm, the solver comparing H and C with the previous ones; pass 1: the same sequence with
  // the caller saying only the vectors changed (Solver::Changes::vectors_only); pass 2: drift
  for (int pass = 0; pass < 3; ++pass) {
    const bool drift = pass == 2, told = pass == 1;
    const auto changes = told ? qp::Solver::Changes::vectors_only : qp::Solver::Changes::detect;
    std::vector<double>& times = drift ? drift_us : (told ? told_us : warm_us);
    IkShapedQp gen(seed);
    qp::Solver solver(IkShapedQp::kN, IkShapedQp::kRows);
    std::vector<int> previous;
    for (int step = 0; step < kSteps; ++step) {
      gen.step(drift);
      // the first solve is cold: nothing to promise about
      const auto t0 = Clock::now();
      const qp::Result& r = solver.solve(gen.problem(), step > 0 ? changes : qp::Solver::Changes::detect);
      times.push_back(microseconds(Clock::now() - t0));
      optimal += r.status == qp::Status::Optimal;
      direct_drift += drift && r.direct;
      ++total;
      if (told) continue;
      std::vector<int> active = r.active;
      std::sort(active.begin(), active.end());
      if (step > 0 && active != previous) ++(drift ? changes_drift : changes_warm);
      previous = active;
    }
  }
  const Figure llt = summarize(llt_us), cold = summarize(cold_us), warm = summarize(warm_us), drift = summarize(drift_us);
  const Figure told = summarize(told_us);
  const Figure iters = summarize(cold_iterations);
  const double mean_active = active_sum / kCold;
  if (as_json) {
    nlohmann::json j;
    j["cold_median_us"] = cold.median;
    j["cold_p99_us"] = cold.p99;
    j["warm_median_us"] = warm.median;
    j["warm_p99_us"] = warm.p99;
    j["warm_vectors_only_median_us"] = told.median;
    j["warm_vectors_only_p99_us"] = told.p99;
    j["drift_median_us"] = drift.median;
    j["drift_p99_us"] = drift.p99;
    j["reference_llt_median_us"] = llt.median;
    j["cold_median_iterations"] = iters.median;
    j["cold_mean_active"] = mean_active;
    j["warm_active_set_change_percent"] = 100.0 * changes_warm / (kSteps - 1);
    j["drift_active_set_change_percent"] = 100.0 * changes_drift / (kSteps - 1);
    j["drift_direct_percent"] = 100.0 * direct_drift / kSteps;
    j["optimal"] = optimal;
    j["solves"] = total;
    j["build_isa"] = build_isa();
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("QP shaped like the IK: n = %d, %d two-sided rows, %d two-sided bounds (seed %llu)\n", IkShapedQp::kN,
              IkShapedQp::kRows, IkShapedQp::kN, static_cast<unsigned long long>(seed));
  std::printf("  cold   %4d problems      median %7.2f us   p99 %7.2f us   (median %g iterations, %.1f active)\n", kCold,
              cold.median, cold.p99, iters.median, mean_active);
  std::printf("  warm   %4d-step sequence median %7.2f us   p99 %7.2f us   (active set changed on %.1f%% of steps)\n",
              kSteps, warm.median, warm.p99, 100.0 * changes_warm / (kSteps - 1));
  std::printf("  warm, told only the vectors changed     median %7.2f us   p99 %7.2f us   (Solver::Changes::vectors_only)\n",
              told.median, told.p99);
  std::printf("  drift  %4d-step sequence median %7.2f us   p99 %7.2f us   (H and C drift too; changes %.1f%%, direct %.1f%%)\n",
              kSteps, drift.median, drift.p99, 100.0 * changes_drift / (kSteps - 1), 100.0 * direct_drift / kSteps);
  std::printf("  reference: Eigen LLT of H + one solve, median %.2f us\n", llt.median);
  std::printf("  %d of %d solves optimal; built for %s\n", optimal, total, build_isa());
}

}  // namespace

void add_qp_commands(Commands& c) {
  CLI::App& qp = *c.root.add_subcommand("qp", "The dense QP solver");
  qp.require_subcommand(1);
  CLI::App& solve = *qp.add_subcommand("solve", "Solve QP problem files (JSON or JSON lines; folders too), in order");
  static std::vector<std::string> files;
  static bool as_json = false, cold = false;
  static int max_iterations = 1000;
  solve.add_option("files", files, "Problem files (.json, .jsonl) or folders of them")->required();
  solve.add_flag("--json", as_json, "One JSON object per problem, one per line");
  solve.add_flag("--cold", cold, "Do not warm-start a problem from the previous one");
  solve.add_option("--max-iterations", max_iterations, "Iteration limit of each solve")->check(CLI::PositiveNumber);
  solve.callback([&c] {
    run_solve(files, as_json, cold, max_iterations);
    c.exit_code = kExitOk;
  });

  CLI::App& bench = *c.bench.add_subcommand("qp", "QP solve times (cold, warm, drift) on IK-shaped problems");
  static bool bench_json = false;
  static std::uint64_t seed = 1;
  static std::string write_dir;
  bench.add_flag("--json", bench_json, "Print one JSON object of named figures");
  bench.add_option("--seed", seed, "Seed of the problem generator");
  bench.add_option("--write-problems", write_dir,
                   "Also write the problems it times to DIR as cold.jsonl, warm.jsonl, drift.jsonl (problem files, "
                   "docs/qp.md), to time another solver on exactly them");
  bench.callback([&c] {
    // (written first: a folder that cannot be made fails before the timing)
    if (!write_dir.empty()) {
      write_bench_qp_problems(write_dir, seed);
      std::fprintf(stderr, "wrote %d cold problems and two %d-step sequences to %s\n", IkShapedQp::kColdProblems,
                   IkShapedQp::kSequenceSteps, write_dir.c_str());
    }
    run_bench(bench_json, seed);
    c.exit_code = kExitOk;
  });
}

}  // namespace duet::app
