#pragma once
// Seeded random QPs with a known solution, and an independent KKT check, for the QP tests.
//
// A problem is built backwards from its answer: pick x*, the active constraints and their
// multipliers y (signed as in qp.hpp), then g = -(H x* + Cᵀy + y_b) makes x* the unique minimiser
// (H is positive definite). Redundant rows (duplicates, scaled copies, combinations of active rows,
// zero rows) are added without changing x*.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/QR>

#include "duet/qp.hpp"

namespace duet::qp::testing {

struct RandomSpec {
  int n = 5;
  int m = 5;                // rows before duplicates and combinations
  int active_rows = 2;      // of the m rows, active at x* (the first `equalities` of them equalities)
  int equalities = 0;
  int active_bounds = 1;    // bounds active at x*
  int finite_bounds = -1;   // variables with finite bounds (-1: all); the active ones always are
  int duplicates = 0;       // copies of existing rows (exact or scaled by ±factor)
  int combinations = 0;     // rows that are positive combinations of two active rows, active too
  int zero_rows = 0;        // c = 0 with l ≤ 0 ≤ u
  double condition = 1e3;   // eigenvalue spread of H
  double degenerate = 0.1;  // chance that an active constraint has a zero multiplier
};

struct Generated {
  Problem p;
  VectorXd x_star;
};

inline double uniform(std::mt19937_64& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}
inline int uniform_int(std::mt19937_64& rng, int a, int b) {  // [a, b]
  return std::uniform_int_distribution<int>(a, b)(rng);
}

inline MatrixXd random_spd(std::mt19937_64& rng, int n, double condition) {
  std::normal_distribution<double> N01;
  MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = N01(rng);
  const MatrixXd Q = Eigen::HouseholderQR<MatrixXd>(A).householderQ();
  VectorXd lambda(n);
  const double scale = std::pow(10.0, uniform(rng, -1.0, 1.0));
  for (int i = 0; i < n; ++i) lambda[i] = scale * std::pow(condition, uniform(rng, 0.0, 1.0));
  MatrixXd H = Q * lambda.asDiagonal() * Q.transpose();
  return 0.5 * (H + H.transpose());
}

inline Generated random_qp(std::mt19937_64& rng, const RandomSpec& s) {
  std::normal_distribution<double> N01;
  const int n = s.n;
  const int m_total = s.m + s.duplicates + s.combinations + s.zero_rows;
  Generated out;
  Problem& p = out.p;
  p.resize(n, m_total);
  p.H = random_spd(rng, n, s.condition);
  VectorXd x(n);
  for (int j = 0; j < n; ++j) x[j] = N01(rng);
  out.x_star = x;

  VectorXd y_rows = VectorXd::Zero(m_total);
  VectorXd y_bounds = VectorXd::Zero(n);
  auto multiplier = [&]() { return uniform(rng, 0.0, 1.0) < s.degenerate ? 0.0 : uniform(rng, 0.1, 3.0); };

  // rows: the first active_rows are active, the first `equalities` of those equalities
  for (int i = 0; i < s.m; ++i) {
    const double row_scale = std::pow(10.0, uniform(rng, -1.0, 1.0));
    for (int j = 0; j < n; ++j) p.C(i, j) = row_scale * N01(rng);
    const double cx = p.C.row(i).dot(x);
    const double norm = p.C.row(i).norm();
    if (i < s.equalities) {
      p.l[i] = p.u[i] = cx;
      y_rows[i] = (uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * multiplier();
    } else if (i < s.active_rows) {
      const bool upper = uniform(rng, 0.0, 1.0) < 0.5;
      const double other = uniform(rng, 0.0, 1.0) < 0.3 ? kInf : uniform(rng, 0.1, 3.0) * norm;
      if (upper) {
        p.u[i] = cx;
        p.l[i] = cx - other;
        y_rows[i] = multiplier();
      } else {
        p.l[i] = cx;
        p.u[i] = cx + other;
        y_rows[i] = -multiplier();
      }
    } else {
      p.l[i] = uniform(rng, 0.0, 1.0) < 0.2 ? -kInf : cx - uniform(rng, 0.05, 3.0) * norm;
      p.u[i] = uniform(rng, 0.0, 1.0) < 0.2 ? kInf : cx + uniform(rng, 0.05, 3.0) * norm;
    }
  }
  // bounds: the first active_bounds of a random permutation are active
  std::vector<int> order(n);
  for (int j = 0; j < n; ++j) order[j] = j;
  std::shuffle(order.begin(), order.end(), rng);
  const int finite = s.finite_bounds < 0 ? n : std::max(s.finite_bounds, s.active_bounds);
  for (int t = 0; t < n; ++t) {
    const int j = order[t];
    if (t < s.active_bounds) {
      if (uniform(rng, 0.0, 1.0) < 0.1) {
        p.lb[j] = p.ub[j] = x[j];  // fixed variable
        y_bounds[j] = (uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * multiplier();
      } else if (uniform(rng, 0.0, 1.0) < 0.5) {
        p.ub[j] = x[j];
        p.lb[j] = x[j] - uniform(rng, 0.1, 3.0);
        y_bounds[j] = multiplier();
      } else {
        p.lb[j] = x[j];
        p.ub[j] = x[j] + uniform(rng, 0.1, 3.0);
        y_bounds[j] = -multiplier();
      }
    } else if (t < finite) {
      p.lb[j] = uniform(rng, 0.0, 1.0) < 0.2 ? -kInf : x[j] - uniform(rng, 0.05, 3.0);
      p.ub[j] = uniform(rng, 0.0, 1.0) < 0.2 ? kInf : x[j] + uniform(rng, 0.05, 3.0);
    }
  }
  int i = s.m;
  // duplicates: c' = α c_k with the bounds mapped (α < 0 swaps the sides); multiplier 0
  for (int t = 0; t < s.duplicates && s.m > 0; ++t, ++i) {
    const int k = uniform_int(rng, 0, s.m - 1);
    const double alpha = uniform(rng, 0.0, 1.0) < 0.5 ? 1.0 : (uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * uniform(rng, 0.2, 5.0);
    p.C.row(i) = alpha * p.C.row(k);
    if (alpha > 0) {
      p.l[i] = alpha * p.l[k];
      p.u[i] = alpha * p.u[k];
    } else {
      p.l[i] = alpha * p.u[k];
      p.u[i] = alpha * p.l[k];
    }
  }
  // combinations of two inequality-active rows on their active sides: implied, active, dependent
  for (int t = 0; t < s.combinations; ++t, ++i) {
    if (s.active_rows - s.equalities < 1) {
      p.C.row(i) = p.C.row(0) * 0.0;
      p.l[i] = -1.0;
      p.u[i] = 1.0;
      continue;
    }
    const int a = uniform_int(rng, s.equalities, s.active_rows - 1);
    const int b = uniform_int(rng, s.equalities, s.active_rows - 1);
    const double alpha = uniform(rng, 0.2, 2.0), beta = uniform(rng, 0.2, 2.0);
    // write each as an upper-side constraint σ c x ≤ σ b, σ = +1 for upper-active, -1 for lower
    const double sa = p.u[a] == p.C.row(a).dot(x) ? 1.0 : -1.0;
    const double sb = p.u[b] == p.C.row(b).dot(x) ? 1.0 : -1.0;
    p.C.row(i) = alpha * sa * p.C.row(a) + beta * sb * p.C.row(b);
    p.u[i] = p.C.row(i).dot(x);
    p.l[i] = -kInf;
  }
  for (int t = 0; t < s.zero_rows; ++t, ++i) {
    p.C.row(i).setZero();
    p.l[i] = -uniform(rng, 0.0, 1.0);
    p.u[i] = uniform(rng, 0.0, 1.0);
  }
  // stationarity (signed multipliers of qp.hpp): H x + g + Cᵀ y + y_b = 0
  p.g = -(p.H * x + p.C.transpose() * y_rows + y_bounds);
  return out;
}

// Builds a problem with no feasible point: rows c_1..c_k (lower sides l_i) and
// c_{k+1} = -Σ w_i c_i with l_{k+1} = -Σ w_i l_i + δ; summing w_i c_i x ≥ w_i l_i contradicts it
// (a Farkas certificate). Random extra rows and bounds are added around a point they all contain.
inline Problem infeasible_qp(std::mt19937_64& rng, int n, int k, int extra_rows, bool with_bounds) {
  std::normal_distribution<double> N01;
  const int m = k + 1 + extra_rows;
  Problem p(n, m);
  p.H = random_spd(rng, n, 1e2);
  for (int j = 0; j < n; ++j) p.g[j] = N01(rng);
  VectorXd x0(n);
  for (int j = 0; j < n; ++j) x0[j] = N01(rng);
  Eigen::RowVectorXd combo = Eigen::RowVectorXd::Zero(n);
  double combo_l = 0.0;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < n; ++j) p.C(i, j) = N01(rng);
    p.l[i] = p.C.row(i).dot(x0) - uniform(rng, 0.0, 1.0);
    p.u[i] = uniform(rng, 0.0, 1.0) < 0.5 ? kInf : p.l[i] + uniform(rng, 0.5, 3.0);
    const double w = uniform(rng, 0.2, 2.0);
    combo += w * p.C.row(i);
    combo_l += w * p.l[i];
  }
  p.C.row(k) = -combo;
  p.l[k] = -combo_l + uniform(rng, 0.05, 1.0) * (1.0 + combo.norm());
  p.u[k] = kInf;
  for (int i = k + 1; i < m; ++i) {
    for (int j = 0; j < n; ++j) p.C(i, j) = N01(rng);
    const double cx = p.C.row(i).dot(x0);
    p.l[i] = cx - uniform(rng, 0.1, 2.0);
    p.u[i] = cx + uniform(rng, 0.1, 2.0);
  }
  if (with_bounds) {
    for (int j = 0; j < n; ++j) {
      p.lb[j] = x0[j] - uniform(rng, 0.5, 3.0);
      p.ub[j] = x0[j] + uniform(rng, 0.5, 3.0);
    }
  }
  return p;
}

struct KktResidual {
  double stationarity = 0.0;     // ‖Hx + g + Cᵀy + y_b‖∞ / scale
  double primal = 0.0;           // largest scaled violation of a row or bound
  double dual = 0.0;             // largest multiplier of the wrong sign (scaled)
  double complementarity = 0.0;  // largest |y|·slack (scaled)
  double objective = 0.0;        // |Result::objective - (½xᵀHx + gᵀx)|, scaled by its terms
  double worst() const { return std::max({stationarity, primal, dual, complementarity, objective}); }
};

// The KKT conditions of qp.hpp's sign convention, each scaled by the size of its terms.
inline KktResidual kkt_residual(const Problem& p, const Result& r) {
  KktResidual k;
  const int n = p.n(), m = p.m();
  const VectorXd& x = r.x;
  const VectorXd Hx = p.H * x;
  const VectorXd Cty = p.C.transpose() * r.y_rows;
  const VectorXd grad = Hx + p.g + Cty + r.y_bounds;
  const double scale = 1.0 + std::max({Hx.lpNorm<Eigen::Infinity>(), p.g.lpNorm<Eigen::Infinity>(),
                                       (p.C.cwiseAbs().transpose() * r.y_rows.cwiseAbs()).lpNorm<Eigen::Infinity>(),
                                       r.y_bounds.lpNorm<Eigen::Infinity>()});
  k.stationarity = grad.lpNorm<Eigen::Infinity>() / scale;
  const double quadratic = 0.5 * x.dot(Hx), linear = p.g.dot(x);
  k.objective = std::abs(r.objective - (quadratic + linear)) / (1.0 + std::abs(quadratic) + std::abs(linear));
  const double xnorm = x.lpNorm<Eigen::Infinity>();
  const double ynorm = 1.0 + std::max(r.y_rows.size() ? r.y_rows.lpNorm<Eigen::Infinity>() : 0.0,
                                      r.y_bounds.lpNorm<Eigen::Infinity>());
  auto side = [&](double value, double lo, double hi, double y, double term) {
    const double t = 1.0 + term;
    if (lo > -kInf) k.primal = std::max(k.primal, (lo - value) / (t + std::abs(lo)));
    if (hi < kInf) k.primal = std::max(k.primal, (value - hi) / (t + std::abs(hi)));
    // y > 0 needs the upper side, y < 0 the lower side, and that side must be tight
    if (y > 0.0) {
      if (hi == kInf) k.dual = std::max(k.dual, y / ynorm);
      else k.complementarity = std::max(k.complementarity, y * std::abs(hi - value) / (ynorm * (t + std::abs(hi))));
    } else if (y < 0.0) {
      if (lo == -kInf) k.dual = std::max(k.dual, -y / ynorm);
      else k.complementarity = std::max(k.complementarity, -y * std::abs(value - lo) / (ynorm * (t + std::abs(lo))));
    }
  };
  for (int i = 0; i < m; ++i) {
    side(p.C.row(i).dot(x), p.l[i], p.u[i], r.y_rows[i], p.C.row(i).cwiseAbs().sum() * xnorm);
  }
  for (int j = 0; j < n; ++j) side(x[j], p.lb[j], p.ub[j], r.y_bounds[j], std::abs(x[j]));
  return k;
}

}  // namespace duet::qp::testing
