#pragma once
// The figures of summary.json an expect: line can name (numbers, booleans or lists of numbers; the
// object.* figures exist with an object, faults.* with faults): the names of the run metrics'
// figure table (run_metrics.cpp) that are marked for expect:. load_scenario (expect.hpp) refuses
// other names.

#include <string>
#include <vector>

namespace duet::app {

const std::vector<std::string>& summary_metrics();

}  // namespace duet::app
