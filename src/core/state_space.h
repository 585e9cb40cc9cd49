#pragma once
// State-space realization x' = A x + B u, y = C x + D u of a proper transfer function.
#include <Eigen/Core>

#include "core/transfer_function.h"

namespace heavekit {

struct StateSpace {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0.0;
  int order() const { return static_cast<int>(A.rows()); }
};

// Controllable canonical form of a proper transfer function, then diagonally balanced
// (Parlett-Reinsch scaling) so that widely spread coefficients do not cost accuracy in
// Lyapunov or ODE computations. Throws std::invalid_argument if improper.
StateSpace realize(const TransferFunction& h);

}  // namespace heavekit
