// The 15 strictly convex Maros–Meszaros problems of shared/data/maros_meszaros reach their
// published optimum (1e-6 relative, floor 1), and their KKT conditions hold.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "qp_file.hpp"
#include "random_qp.hpp"

namespace duet::qp::testing {
namespace {

const std::filesystem::path kFolder = DUET_SHARED_DIR "/data/maros_meszaros";

TEST(QpMarosMeszaros, EveryProblemReachesItsPublishedOptimum) {
  if (!std::filesystem::exists(kFolder / "index.json")) GTEST_SKIP() << kFolder << " is absent";
  std::ifstream in(kFolder / "index.json");
  const nlohmann::json index = nlohmann::json::parse(in);
  int solved = 0;
  for (const auto& entry : index.at("problems")) {
    const std::string name = entry.at("name");
    const auto problems = app::read_qp_file(kFolder / (name + ".json"));
    ASSERT_EQ(problems.size(), 1u);
    const Problem& p = problems[0].problem;
    Solver solver;
    const Result& r = solver.solve(p);
    ASSERT_EQ(r.status, Status::Optimal) << name;
    // the files leave out the objective constant: compare with the value without it
    const double published = entry.at("published_objective_without_constant");
    EXPECT_LE(std::abs(r.objective - published), 1e-6 * std::max(1.0, std::abs(published)))
        << name << ": " << r.objective << " vs " << published;
    const double reference = entry.at("reference_objective");
    EXPECT_LE(std::abs(r.objective - reference), 1e-8 * std::max(1.0, std::abs(reference))) << name;
    const KktResidual k = kkt_residual(p, r);
    EXPECT_LT(k.worst(), 1e-9) << name << " stat=" << k.stationarity << " primal=" << k.primal
                               << " dual=" << k.dual << " compl=" << k.complementarity;
    std::printf("%-9s n=%3d m=%4d iterations %4d objective %.10g (published %.10g)\n", name.c_str(), p.n(), p.m(),
                r.iterations, r.objective, published);
    ++solved;
  }
  EXPECT_EQ(solved, 15);
}

}  // namespace
}  // namespace duet::qp::testing
