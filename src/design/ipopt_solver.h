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

// Thread-safe by serialization (Ipopt's sequential MUMPS is not reentrant).
// Multi-start (a perturbed standard filter and two Halton points), no warm start, best
// of all: independent of the NLopt result it checks.
IpoptResult solve_pole_zero_ipopt(const SeaState& sea, const DesignOptions& options);

}  // namespace heavekit::design
