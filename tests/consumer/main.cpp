#include <duet/qp.hpp>
#include <duet/sim/plant.hpp>
#include <cstdio>
#include <string>
int main() {
  duet::qp::Problem p(2, 1);
  p.g << -1, -1;
  p.C << 1, 1;
  p.u << 1;
  duet::qp::Solver s(2, 1);
  const auto& r = s.solve(p);
  std::printf("%s %.3f %.3f\n", std::string(duet::qp::to_string(r.status)).c_str(), r.x[0], r.x[1]);
  // the installed models: <prefix>/share/duet/models
  auto plant = duet::sim::Plant::load(std::string(DUET_PREFIX) + "/share/duet/models/duet_scene.xml");
  if (r.status != duet::qp::Status::Optimal || plant.actuated().size() != 34) return 1;
  std::printf("%d actuated joints\n", plant.actuated().size());
}
