#include "qp_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "duet/error.hpp"
#include "paths.hpp"

namespace duet::app {
namespace {

using nlohmann::json;
constexpr double kInfinityThreshold = 1e20;  // |v| ≥ 1e20 means unbounded (the MPS/QPS convention)
constexpr int kMaxSize = 10000;              // variables or rows: a dense H of 10000² is 800 MB

// "path:line" of the first line that mentions "key" (the single-object file case), or `where`
std::string locate(const std::string& text, const std::string& where, const std::string& key) {
  if (where.find(':') != std::string::npos || key.empty()) return where;
  const std::size_t pos = text.find("\"" + key + "\"");
  if (pos == std::string::npos) return where + ":1";
  return where + ":" + std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

// "[i]" or "[i][k]": the element named in a message
std::string element(std::size_t i) {
  std::string s = "[";
  s += std::to_string(i);
  s += ']';
  return s;
}

struct Reader {
  const std::string& text;
  const std::string& where;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(locate(text, where, key), key, what);
  }
  // `at` names the element in the message, e.g. "[2]" or "[1][0]"
  double number(const json& v, const std::string& key, const std::string& at = "") const {
    if (!v.is_number()) fail(key, key + at + ": expected a number, got " + std::string(v.type_name()));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(key, key + at + ": the number is not finite");
    return x;
  }
  // a bound: null or |v| ≥ 1e20 is unbounded on that side
  double bound(const json& v, const std::string& key, double infinity, const std::string& at) const {
    if (v.is_null()) return infinity;
    if (!v.is_number()) fail(key, key + at + ": expected a number or null (no bound), got " + std::string(v.type_name()));
    const double b = number(v, key, at);
    if (std::abs(b) >= kInfinityThreshold) return b > 0 ? qp::kInf : -qp::kInf;
    return b;
  }
  VectorXd vector(const json& j, const std::string& key, int size, bool is_bound, double infinity) const {
    const json& v = j.at(key);
    if (!v.is_array()) fail(key, "expected a list of numbers");
    if (size >= 0 && static_cast<int>(v.size()) != size)
      fail(key, "expected " + std::to_string(size) + " values, got " + std::to_string(v.size()));
    VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i)
      out[static_cast<Eigen::Index>(i)] = is_bound ? bound(v[i], key, infinity, element(i)) : number(v[i], key, element(i));
    return out;
  }
  MatrixXd matrix(const json& j, const std::string& key, int rows, int cols) const {
    const json& v = j.at(key);
    if (!v.is_array()) fail(key, "expected a list of rows");
    if (rows >= 0 && static_cast<int>(v.size()) != rows)
      fail(key, "expected " + std::to_string(rows) + " rows, got " + std::to_string(v.size()));
    MatrixXd out(static_cast<Eigen::Index>(v.size()), cols);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const json& row = v[i];
      if (!row.is_array() || static_cast<int>(row.size()) != cols)
        fail(key, "row " + std::to_string(i) + ": expected a list of " + std::to_string(cols) + " numbers");
      for (int c = 0; c < cols; ++c)
        out(static_cast<Eigen::Index>(i), c) =
            number(row[static_cast<std::size_t>(c)], key, element(i) + element(static_cast<std::size_t>(c)));
    }
    return out;
  }
};

int row_length(const json& j, const std::string& key) {
  if (!j.contains(key) || !j.at(key).is_array() || j.at(key).empty() || !j.at(key)[0].is_array()) return -1;
  return static_cast<int>(j.at(key)[0].size());
}

}  // namespace

qp::Problem parse_qp_json(const std::string& text, const std::string& where) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is 1-based; report line and column (a JSON-lines `where` already names the line)
    const std::size_t byte = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(byte), '\n');
    const std::size_t line_start = byte == 0 ? std::string::npos : text.rfind('\n', byte - 1);
    const std::size_t column = line_start == std::string::npos ? byte + 1 : byte - line_start;
    const std::string at = where.find(':') != std::string::npos ? where + ":" + std::to_string(column)
                                                                 : where + ":" + std::to_string(line) + ":" + std::to_string(column);
    // nlohmann's text repeats the place: keep what it found ("syntax error while parsing ...")
    std::string what = e.what();
    if (const std::size_t p = what.find(": syntax error"); p != std::string::npos) what = what.substr(p + 2);
    throw InputError(at, "", "not valid JSON: " + what);
  } catch (const json::exception& e) {  // e.g. out_of_range.406: a number too large for a double
    std::string what = e.what();
    if (const std::size_t p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    throw InputError(where, "", "not a valid QP file: " + what + " (numbers must be finite doubles; null for no bound)");
  }
  const Reader r{text, where};
  if (!j.is_object()) r.fail("", "expected one JSON object with keys H, g, C, l, u, lb, ub");
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (key != "H" && key != "g" && key != "C" && key != "l" && key != "u" && key != "lb" && key != "ub")
      r.fail(key, "unknown key (expected H, g, C, l, u, lb, ub)");
  }
  // n from the first key that fixes it
  int n = -1;
  if (j.contains("H")) {
    if (!j["H"].is_array()) r.fail("H", "expected a list of rows");
    n = static_cast<int>(j["H"].size());
  } else if (j.contains("g") && j["g"].is_array()) {
    n = static_cast<int>(j["g"].size());
  } else if (row_length(j, "C") >= 0) {
    n = row_length(j, "C");
  } else if (j.contains("lb") && j["lb"].is_array()) {
    n = static_cast<int>(j["lb"].size());
  } else if (j.contains("ub") && j["ub"].is_array()) {
    n = static_cast<int>(j["ub"].size());
  }
  if (n <= 0) r.fail("H", "cannot tell the number of variables: give H (or g)");
  if (n > kMaxSize) r.fail("H", std::to_string(n) + " variables: the dense solver takes at most " + std::to_string(kMaxSize));
  int m = 0;
  if (j.contains("C")) {
    if (!j["C"].is_array()) r.fail("C", "expected a list of rows");
    if (j["C"].size() > static_cast<std::size_t>(kMaxSize))
      r.fail("C", std::to_string(j["C"].size()) + " rows: the dense solver takes at most " + std::to_string(kMaxSize));
    m = static_cast<int>(j["C"].size());
  }
  qp::Problem p(n, m);
  // a missing H is no quadratic term (the solver then reports numerical_failure: H must be PD)
  if (j.contains("H")) {
    p.H = r.matrix(j, "H", n, n);
    const double scale = std::max(1.0, p.H.cwiseAbs().maxCoeff());
    Eigen::Index i = 0, k = 0;
    if ((p.H - p.H.transpose()).cwiseAbs().maxCoeff(&i, &k) > 1e-12 * scale) {
      std::ostringstream what;
      what.precision(17);
      what << "H is not symmetric: H[" << i << "][" << k << "] = " << p.H(i, k) << " but H[" << k << "][" << i
           << "] = " << p.H(k, i);
      r.fail("H", what.str());
    }
  } else {
    p.H.setZero();
  }
  if (j.contains("g")) p.g = r.vector(j, "g", n, false, 0.0);
  if (j.contains("C")) p.C = r.matrix(j, "C", m, n);
  if (j.contains("l")) {
    if (!j.contains("C")) r.fail("l", "l given without C");
    p.l = r.vector(j, "l", m, true, -qp::kInf);
  }
  if (j.contains("u")) {
    if (!j.contains("C")) r.fail("u", "u given without C");
    p.u = r.vector(j, "u", m, true, qp::kInf);
  }
  if (j.contains("lb")) p.lb = r.vector(j, "lb", n, true, -qp::kInf);
  if (j.contains("ub")) p.ub = r.vector(j, "ub", n, true, qp::kInf);
  return p;
}

std::vector<QpFileProblem> read_qp_file(const std::filesystem::path& path) {
  const std::string text = read_text(path, "cannot open the file");
  std::vector<QpFileProblem> out;
  const std::string ext = path.extension().string();
  if (ext == ".jsonl" || ext == ".ndjson") {
    std::istringstream lines(text);
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const std::string where = path.string() + ":" + std::to_string(number);
      out.push_back({where, parse_qp_json(line, where)});
    }
    if (out.empty()) throw InputError(path.string(), "", "no problem in the file");
  } else {
    out.push_back({path.string(), parse_qp_json(text, path.string())});
  }
  return out;
}

std::vector<std::filesystem::path> expand_qp_paths(const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  std::vector<fs::path> out;
  for (const std::string& a : args) {
    const fs::path p(a);
    if (fs::is_directory(p)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(p)) {
        const std::string ext = e.path().extension().string();
        if (e.is_regular_file() && (ext == ".json" || ext == ".jsonl" || ext == ".ndjson")) files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
      if (files.empty()) throw InputError(a, "", "the folder holds no .json or .jsonl file");
      out.insert(out.end(), files.begin(), files.end());
    } else if (fs::exists(p)) {
      out.push_back(p);
    } else {
      throw InputError(a, "", "no such file or folder");
    }
  }
  return out;
}

void write_qp_json(std::ostream& out, const qp::Problem& p) {
  auto rows = [](const MatrixXd& M) {
    json a = json::array();
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      json row = json::array();
      for (Eigen::Index c = 0; c < M.cols(); ++c) row.push_back(M(i, c));
      a.push_back(std::move(row));
    }
    return a;
  };
  // `open`: the infinity that null stands for in this list (-∞ for l and lb, +∞ for u and ub). The
  // other one (a lower side at +∞, an upper at -∞: sides that admit no point, which a file may hold
  // and the solver reports invalid) is written as ±1e20, which reads back as it
  auto list = [](const VectorXd& v, double open) {
    json a = json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (std::isfinite(v[i])) a.push_back(v[i]);
      else if (v[i] == open) a.push_back(nullptr);
      else a.push_back(v[i] > 0 ? kInfinityThreshold : -kInfinityThreshold);
    }
    return a;
  };
  json j;
  j["H"] = rows(p.H);
  j["g"] = list(p.g, qp::kInf);  // (g is finite in any problem read)
  if (p.m() > 0) {
    j["C"] = rows(p.C);
    j["l"] = list(p.l, -qp::kInf);
    j["u"] = list(p.u, qp::kInf);
  }
  j["lb"] = list(p.lb, -qp::kInf);
  j["ub"] = list(p.ub, qp::kInf);
  out << j.dump() << '\n';
}

void write_qp_json(const std::filesystem::path& path, const qp::Problem& p) {
  std::ofstream out(path);
  if (!out) throw RuntimeFailure("cannot write " + path.string());
  write_qp_json(out, p);
  if (!out) throw RuntimeFailure("cannot write " + path.string());
}

// --- IK-shaped problems -------------------------------------------------------------------------

IkShapedQp::IkShapedQp(std::uint64_t seed) : rng_(seed) {
  std::normal_distribution<double> N01;
  std::uniform_real_distribution<double> U01;
  const int n = kN, m = kRows;
  base_.resize(n, m);
  // H = JᵀJ + damping, as the IK's weighted task Jacobians make it
  MatrixXd Jt(24, n);
  for (Eigen::Index i = 0; i < Jt.size(); ++i) Jt.data()[i] = N01(rng_);
  base_.H = Jt.transpose() * Jt / 24.0 + 0.05 * MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < base_.C.size(); ++i) base_.C.data()[i] = N01(rng_);
  VectorXd x(n);
  for (int j = 0; j < n; ++j) x[j] = 0.5 * N01(rng_);
  // k active constraints at x*, 4 ≤ k ≤ 16, about two thirds of them rows
  const int k = 4 + static_cast<int>(U01(rng_) * 13.0);
  std::vector<int> order(m + n);
  for (int i = 0; i < m + n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng_);
  std::vector<int> state(m + n, 0);  // +1 upper active, -1 lower active
  for (int t = 0; t < k; ++t) state[order[t]] = U01(rng_) < 0.5 ? 1 : -1;
  VectorXd y_rows = VectorXd::Zero(m), y_bounds = VectorXd::Zero(n);
  for (int i = 0; i < m + n; ++i) {
    const double value = i < m ? base_.C.row(i).dot(x) : x[i - m];
    const double scale = i < m ? base_.C.row(i).norm() : 1.0;
    double lo = value - scale * (0.2 + 1.3 * U01(rng_));
    double hi = value + scale * (0.2 + 1.3 * U01(rng_));
    const double y = state[i] * (0.2 + 1.8 * U01(rng_));
    if (state[i] > 0) hi = value;
    if (state[i] < 0) lo = value;
    if (i < m) {
      base_.l[i] = lo;
      base_.u[i] = hi;
      y_rows[i] = y;
    } else {
      base_.lb[i - m] = lo;
      base_.ub[i - m] = hi;
      y_bounds[i - m] = y;
    }
  }
  base_.g = -(base_.H * x + base_.C.transpose() * y_rows + y_bounds);
  p_ = base_;
  // smooth drift directions: a PSD change of H, a change of C, phases for g and the bounds
  MatrixXd B(n, n);
  for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = N01(rng_);
  dH_ = 0.02 * B * B.transpose() / n;
  dC_.resize(m, n);
  for (Eigen::Index i = 0; i < dC_.size(); ++i) dC_.data()[i] = 0.02 * N01(rng_);
  phase_g_.resize(n);
  for (int j = 0; j < n; ++j) phase_g_[j] = 6.283185307179586 * U01(rng_);
  phase_b_.resize(m + n);
  for (int i = 0; i < m + n; ++i) phase_b_[i] = 6.283185307179586 * U01(rng_);
}

void IkShapedQp::step(bool drift_matrices) {
  ++t_;
  const int n = kN, m = kRows;
  const double w = 6.283185307179586 / 500.0;  // one period every 500 steps
  const double g_scale = 0.05 * (1.0 + base_.g.lpNorm<Eigen::Infinity>());
  for (int j = 0; j < n; ++j) p_.g[j] = base_.g[j] + g_scale * std::sin(w * t_ + phase_g_[j]);
  for (int i = 0; i < m + n; ++i) {
    const double shift = 0.03 * std::sin(w * t_ + phase_b_[i]);
    if (i < m) {
      p_.l[i] = base_.l[i] + shift;
      p_.u[i] = base_.u[i] + shift;
    } else {
      p_.lb[i - m] = base_.lb[i - m] + shift;
      p_.ub[i - m] = base_.ub[i - m] + shift;
    }
  }
  if (drift_matrices) {
    p_.H = base_.H + (1.0 + std::sin(w * t_)) * dH_;
    p_.C = base_.C + std::sin(w * t_ + 1.0) * dC_;
  }
}

void write_bench_qp_problems(const std::filesystem::path& dir, std::uint64_t seed, int cold, int steps) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RuntimeFailure("cannot create the folder " + dir.string() + ": " + ec.message());
  // for_each(f) calls f(index, problem) for each problem of the file, in order
  const auto write_file = [](const std::filesystem::path& path, auto&& for_each) {
    std::ofstream out(path);
    for_each([&out](int, const qp::Problem& p) {
      if (out) write_qp_json(out, p);
    });
    if (!out) throw RuntimeFailure("cannot write " + path.string());
  };
  write_file(dir / "cold.jsonl", [&](auto&& f) { for_each_bench_cold_problem(seed, cold, f); });
  for (const bool drift : {false, true}) {
    write_file(dir / (drift ? "drift.jsonl" : "warm.jsonl"),
               [&](auto&& f) { for_each_bench_sequence_problem(seed, drift, steps, f); });
  }
}

}  // namespace duet::app
