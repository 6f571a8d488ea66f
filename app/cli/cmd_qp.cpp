// duet qp solve FILE...   solve problem files (docs/qp.md), warm-starting each from the previous
// duet bench qp           cold / warm / drift solve times on IK-shaped problems

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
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
      const nlohmann::json j = {
          {"problem", q.where}, {"n", p.n()}, {"m", p.m()}, {"status", std::string(qp::to_string(r.status))},
          {"objective", r.objective}, {"x", vector_json(r.x)}, {"y_rows", vector_json(r.y_rows)},
          {"y_bounds", vector_json(r.y_bounds)}, {"active_rows", r.active_rows}, {"active_bounds", r.active_bounds},
          {"iterations", r.iterations}, {"warm_started", r.warm_started}, {"direct", r.direct}, {"solve_us", us}};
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

// The cold problems, each from an empty working set, with an Eigen LLT of the same 19×19 H and one
// solve as the reference measured in the same run
struct ColdTimes {
  std::vector<double> llt_us, us, iterations;
  int optimal = 0;
  double active_sum = 0.0;
};
ColdTimes time_cold(std::uint64_t seed) {
  ColdTimes t;
  qp::Solver solver(IkShapedQp::kN, IkShapedQp::kRows);
  Eigen::LLT<MatrixXd> llt(IkShapedQp::kN);
  VectorXd x(IkShapedQp::kN);
  for_each_bench_cold_problem(seed, IkShapedQp::kColdProblems, [&](int, const qp::Problem& p) {
    auto t0 = Clock::now();
    llt.compute(p.H);
    x = llt.solve(p.g);
    t.llt_us.push_back(microseconds(Clock::now() - t0));
    solver.reset();
    t0 = Clock::now();
    const qp::Result& r = solver.solve(p);
    t.us.push_back(microseconds(Clock::now() - t0));
    t.iterations.push_back(r.iterations);
    t.optimal += r.status == qp::Status::Optimal;
    t.active_sum += r.active_rows + r.active_bounds;
  });
  return t;
}

// One sequence, each solve warm-started from the previous, with `changes` said of every solve but
// the first; how often the final active set changed and how many solves took the direct path
struct SequenceTimes {
  std::vector<double> us;
  int optimal = 0, active_set_changes = 0, direct = 0;
};
SequenceTimes time_sequence(std::uint64_t seed, bool drift, qp::Solver::Changes changes) {
  SequenceTimes t;
  qp::Solver solver(IkShapedQp::kN, IkShapedQp::kRows);
  std::vector<int> previous, active;
  for_each_bench_sequence_problem(seed, drift, IkShapedQp::kSequenceSteps, [&](int step, const qp::Problem& p) {
    // the first solve is cold: nothing to promise about
    const auto t0 = Clock::now();
    const qp::Result& r = solver.solve(p, step > 0 ? changes : qp::Solver::Changes::detect);
    t.us.push_back(microseconds(Clock::now() - t0));
    t.optimal += r.status == qp::Status::Optimal;
    t.direct += r.direct;
    active = r.active;
    std::sort(active.begin(), active.end());
    if (step > 0 && active != previous) ++t.active_set_changes;
    previous = active;
  });
  return t;
}

void print_bench(bool as_json, std::uint64_t seed, const ColdTimes& c, const SequenceTimes& w, const SequenceTimes& t,
                 const SequenceTimes& d) {
  constexpr int kCold = IkShapedQp::kColdProblems, kSteps = IkShapedQp::kSequenceSteps;
  const Figure llt = summarize(c.llt_us), cold = summarize(c.us), warm = summarize(w.us), drift = summarize(d.us);
  const Figure told = summarize(t.us);
  const Figure iters = summarize(c.iterations);
  const double mean_active = c.active_sum / kCold;
  const double warm_changes = 100.0 * w.active_set_changes / (kSteps - 1);
  const double drift_changes = 100.0 * d.active_set_changes / (kSteps - 1);
  const double drift_direct = 100.0 * d.direct / kSteps;
  const int optimal = c.optimal + w.optimal + t.optimal + d.optimal;
  const int total = kCold + 3 * kSteps;
  if (as_json) {
    nlohmann::json j = {{"reference_llt_median_us", llt.median}, {"cold_median_iterations", iters.median},
                        {"cold_mean_active", mean_active}, {"warm_active_set_change_percent", warm_changes},
                        {"drift_active_set_change_percent", drift_changes}, {"drift_direct_percent", drift_direct},
                        {"optimal", optimal}, {"solves", total}, {"build_isa", build_isa()}};
    // each timed set's median and p99
    const std::pair<const char*, const Figure*> timed[] = {
        {"cold", &cold}, {"warm", &warm}, {"warm_vectors_only", &told}, {"drift", &drift}};
    for (const auto& [name, f] : timed) {
      j[std::string(name) + "_median_us"] = f->median;
      j[std::string(name) + "_p99_us"] = f->p99;
    }
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("QP shaped like the IK: n = %d, %d two-sided rows, %d two-sided bounds (seed %llu)\n", IkShapedQp::kN,
              IkShapedQp::kRows, IkShapedQp::kN, static_cast<unsigned long long>(seed));
  std::printf("  cold   %4d problems      median %7.2f us   p99 %7.2f us   (median %g iterations, %.1f active)\n", kCold,
              cold.median, cold.p99, iters.median, mean_active);
  std::printf("  warm   %4d-step sequence median %7.2f us   p99 %7.2f us   (active set changed on %.1f%% of steps)\n",
              kSteps, warm.median, warm.p99, warm_changes);
  std::printf("  warm, told only the vectors changed     median %7.2f us   p99 %7.2f us   (Solver::Changes::vectors_only)\n",
              told.median, told.p99);
  std::printf("  drift  %4d-step sequence median %7.2f us   p99 %7.2f us   (H and C drift too; changes %.1f%%, direct %.1f%%)\n",
              kSteps, drift.median, drift.p99, drift_changes, drift_direct);
  std::printf("  reference: Eigen LLT of H + one solve, median %.2f us\n", llt.median);
  std::printf("  %d of %d solves optimal; built for %s\n", optimal, total, build_isa());
}

// cold, then the warm sequence twice (the solver comparing H and C itself, then told that only the
// vectors changed: Solver::Changes::vectors_only), then the drift sequence
void run_bench(bool as_json, std::uint64_t seed) {
  const ColdTimes cold = time_cold(seed);
  const SequenceTimes warm = time_sequence(seed, false, qp::Solver::Changes::detect);
  const SequenceTimes told = time_sequence(seed, false, qp::Solver::Changes::vectors_only);
  const SequenceTimes drift = time_sequence(seed, true, qp::Solver::Changes::detect);
  print_bench(as_json, seed, cold, warm, told, drift);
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
