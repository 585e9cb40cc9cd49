#pragma once
// The pole-zero problem solved by Ipopt (interior point, limited-memory Hessian), as an
// independent cross-check of the NLopt result.
#include <string>

#include "design/point_design.h"

namespace heavekit::design {

struct IpoptResult {
  double J = 0.0;
  PoleZeroVariables variables{};
  std::string status;  // "ok" or Ipopt's return status
  int iterations = 0;
};

// Multi-start like the NLopt path (the standard filter and the quasi-random starts), no
// warm start, best of all.
IpoptResult solve_pole_zero_ipopt(const SeaState& sea, const DesignOptions& options);

}  // namespace heavekit::design
