// libFuzzer target: the QP problem file reader (app/schema/qp_file.cpp, docs/qp.md). An input is a .json
// file, and each of its lines is also read as a line of a .jsonl file. The only exception allowed
// out of the reader is InputError. A problem that reads must write (write_qp_json) and read back to
// the same problem, and small ones are solved: the solver must return a status, never throw or
// trip a sanitizer, whatever the bounds (l > u, infinite sides, an indefinite H). docs/reliability.md.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "duet/error.hpp"
#include "duet/qp.hpp"
#include "qp_file.hpp"

namespace {

[[noreturn]] void broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_qp_file: %s: %s\n", what, detail.c_str());
  std::abort();
}

bool same(const duet::VectorXd& a, const duet::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i])) return false;  // both infinite on the same side compare equal
  return true;
}

bool same(const duet::MatrixXd& a, const duet::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.size() == 0 || a == b);
}

void check(const std::string& text, const std::string& where) {
  duet::qp::Problem p;
  try {
    p = duet::app::parse_qp_json(text, where);
  } catch (const duet::InputError&) {
    return;
  } catch (const std::exception& e) {
    broken("an exception other than InputError", e.what());
  }
  // write and read back: the same problem
  std::ostringstream out;
  duet::app::write_qp_json(out, p);
  duet::qp::Problem q;
  try {
    q = duet::app::parse_qp_json(out.str(), "written");
  } catch (const std::exception& e) {
    broken("the written problem is refused", std::string(e.what()) + "\n" + out.str());
  }
  if (!same(p.H, q.H) || !same(p.g, q.g) || !same(p.C, q.C) || !same(p.l, q.l) || !same(p.u, q.u) ||
      !same(p.lb, q.lb) || !same(p.ub, q.ub))
    broken("the written problem reads back differently", out.str());
  // solve the small ones
  if (p.n() > 40 || p.m() > 80) return;
  duet::qp::Solver solver(p.n(), p.m());
  solver.settings.max_iterations = 200;
  const duet::qp::Result& r = solver.solve(p);
  if (r.status == duet::qp::Status::Optimal)
    for (Eigen::Index i = 0; i < r.x.size(); ++i)
      if (!std::isfinite(r.x[i])) broken("an optimal solution that is not finite", out.str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check(text, "fuzz.json");
  int line = 0;
  for (std::size_t p = 0; p < text.size();) {
    std::size_t end = text.find('\n', p);
    if (end == std::string::npos) end = text.size();
    ++line;
    const std::string one = text.substr(p, end - p);
    if (one.find_first_not_of(" \t\r") != std::string::npos && one != text) check(one, "fuzz.jsonl:" + std::to_string(line));
    p = end + 1;
  }
  return 0;
}
