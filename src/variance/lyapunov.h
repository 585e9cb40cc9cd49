#pragma once
#include <Eigen/Core>

namespace heavekit {
// Solves A P + P Aᵀ + Q = 0 for a Hurwitz A (Bartels-Stewart on the complex Schur form).
Eigen::MatrixXd solve_continuous_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);
}  // namespace heavekit
