#pragma once
// Checks and figures of a recorded acceleration, shared by `replay` and its fuzz target.
#include <string>
#include <vector>

namespace heavekit::sim {

// The sample period of a time column: strictly increasing, at least 100 rows, and regular
// within 1 % of the median step. std::invalid_argument names the file, row (file line
// number: header = 1) and column of the first problem.
double regular_time_step(const std::vector<double>& time_s, const std::string& file, const std::string& column);


}  // namespace heavekit::sim
