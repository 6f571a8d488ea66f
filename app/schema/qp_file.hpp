#pragma once
// The plain QP problem file (docs/qp.md): one JSON object
//   {"H": [[...], ...], "g": [...], "C": [[...], ...], "l": [...], "u": [...], "lb": [...], "ub": [...]}
// with H and C as lists of rows. A missing key means no such part; null or a magnitude ≥ 1e20 in
// l, u, lb, ub means unbounded on that side. A JSON-lines file (.jsonl) holds one object per line.
// Also: the seeded generator of IK-shaped problems behind `duet bench qp` and the benchmarks.

#include <filesystem>
#include <iosfwd>
#include <random>
#include <string>
#include <vector>

#include "duet/qp.hpp"

namespace duet::app {

struct QpFileProblem {
  std::string where;  // "path" or "path:line" for a JSON-lines file
  qp::Problem problem;
};

// Parses one problem object from `text`; `where` names it in errors (InputError, with the key).
qp::Problem parse_qp_json(const std::string& text, const std::string& where);
// Reads a .json file (one object) or a .jsonl file (one object per non-empty line).
std::vector<QpFileProblem> read_qp_file(const std::filesystem::path& path);
// Files given, in order; a folder stands for its *.json and *.jsonl files, sorted by name.
std::vector<std::filesystem::path> expand_qp_paths(const std::vector<std::string>& args);

// Writes p as one JSON object on one line (infinite sides as null), readable by parse_qp_json.
void write_qp_json(std::ostream& out, const qp::Problem& p);
void write_qp_json(const std::filesystem::path& path, const qp::Problem& p);

// Problems shaped like the IK's QP: n = 19, 50 two-sided rows, 19 two-sided bounds, 4–16 active
// at the optimum. `duet bench qp` times kColdProblems of them, IkShapedQp(seed + k), cold, and two
// kSequenceSteps-step sequences of IkShapedQp(seed), each problem after one step(false) (warm) or
// step(true) (drift). step() moves g, l, u, lb, ub (and, with drift_matrices, H and C) slowly along
// smooth seeded paths, so that the active set changes on a few percent of the steps.
class IkShapedQp {
 public:
  static constexpr int kN = 19;
  static constexpr int kRows = 50;
  static constexpr int kColdProblems = 500;
  static constexpr int kSequenceSteps = 1000;
  explicit IkShapedQp(std::uint64_t seed);
  const qp::Problem& problem() const { return p_; }
  void step(bool drift_matrices);

 private:
  std::mt19937_64 rng_;
  qp::Problem base_, p_;
  MatrixXd dH_, dC_;
  VectorXd phase_g_, phase_b_;
  int t_ = 0;
};

// The problems of `duet bench qp`, in the order it times them (and write_bench_qp_problems writes
// them): f(k, problem) for the cold problems IkShapedQp(seed + k), k < count.
template <class F>
void for_each_bench_cold_problem(std::uint64_t seed, int count, F&& f) {
  for (int k = 0; k < count; ++k) {
    const IkShapedQp gen(seed + static_cast<std::uint64_t>(k));
    f(k, gen.problem());
  }
}
// f(step, problem) along one of its sequences: IkShapedQp(seed), each problem after one
// step(drift) (the warm sequence without drift, the drift sequence with it).
template <class F>
void for_each_bench_sequence_problem(std::uint64_t seed, bool drift, int steps, F&& f) {
  IkShapedQp gen(seed);
  for (int step = 0; step < steps; ++step) {
    gen.step(drift);
    f(step, gen.problem());
  }
}

// The problems `duet bench qp` times, as JSON-lines files in `dir` (created if missing): cold.jsonl
// (the first `cold` of the cold problems), warm.jsonl and drift.jsonl (the first `steps` of the two
// sequences), so that another solver can be timed on exactly them. RuntimeFailure naming the path
// when a file cannot be written.
void write_bench_qp_problems(const std::filesystem::path& dir, std::uint64_t seed,
                             int cold = IkShapedQp::kColdProblems, int steps = IkShapedQp::kSequenceSteps);

}  // namespace duet::app
