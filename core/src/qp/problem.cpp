#include "duet/qp.hpp"

namespace duet::qp {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::Optimal: return "optimal";
    case Status::Infeasible: return "infeasible";
    case Status::IterationLimit: return "iteration_limit";
    case Status::NumericalFailure: return "numerical_failure";
    case Status::Invalid: return "invalid";
  }
  return "invalid";
}

void Problem::resize(int n, int m) {
  H.setIdentity(n, n);
  g.setZero(n);
  C.setZero(m, n);
  l.setConstant(m, -kInf);
  u.setConstant(m, kInf);
  lb.setConstant(n, -kInf);
  ub.setConstant(n, kInf);
}

}  // namespace duet::qp
