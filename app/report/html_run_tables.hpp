#pragma once
// The tables of a run's report page (html_report.hpp), from its summary.json.

#include <nlohmann/json.hpp>

#include <string>

namespace duet::app {

// one row per expect: line: the line, where, value, bound, pass / FAIL, the note
std::string verdict_table(const nlohmann::json& summary);
// the key figures (band margins, QP times, relaxed / held cycles, faults, ...) and, folded, every
// figure of the summary
std::string figure_tables(const nlohmann::json& summary);

}  // namespace duet::app
