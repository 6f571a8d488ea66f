#pragma once
// A scenario's expect: lines against a run's summary.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "scenario.hpp"

namespace duet::app {

// Reads and checks the scenario file `path` with the overrides applied, its expect: lines against
// the figures the run's summary writes (summary_metrics()). Throws InputError (file:line:column, key).
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

// The node at a dotted path of a summary ("qp.solve_us.median"), or nullptr.
const nlohmann::json* find_figure(const nlohmann::json& summary, const std::string& path);

// Evaluates the scenario's expect: lines against a summary; writes summary["verdict"] and
// summary["pass"] and returns true when every line holds.
bool evaluate_expectations(const Scenario& scenario, nlohmann::json& summary);

}  // namespace duet::app
