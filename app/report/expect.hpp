#pragma once
// A scenario's expect: lines against a run's summary.

#include <nlohmann/json.hpp>

#include <string>

#include "scenario.hpp"

namespace duet::app {

// The node at a dotted path of a summary ("qp.solve_us.median"), or nullptr.
const nlohmann::json* find_figure(const nlohmann::json& summary, const std::string& path);

// Evaluates the scenario's expect: lines against a summary; writes summary["verdict"] and
// summary["pass"] and returns true when every line holds.
bool evaluate_expectations(const Scenario& scenario, nlohmann::json& summary);

}  // namespace duet::app
