#include "sim/record.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace heavekit::sim {

double regular_time_step(const std::vector<double>& t, const std::string& file, const std::string& column) {
  if (t.size() < 100) throw std::invalid_argument(file + ": " + std::to_string(t.size()) + " rows, at least 100 needed");
  std::vector<double> steps(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) {
    steps[k - 1] = t[k] - t[k - 1];
    if (!(steps[k - 1] > 0.0))
      throw std::invalid_argument(file + ": row " + std::to_string(k + 2) + ", column '" + column + "': time " +
                                  std::to_string(t[k]) + " does not increase");
  }
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double dt = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < steps.size(); ++k)
    if (std::fabs(steps[k] - dt) > 0.01 * dt)
      throw std::invalid_argument(file + ": row " + std::to_string(k + 3) + ", column '" + column + "': time step " +
                                  std::to_string(steps[k]) + " s differs from the median " + std::to_string(dt) +
                                  " s by more than 1 % (irregular sampling)");
  return dt;
}

}  // namespace heavekit::sim
