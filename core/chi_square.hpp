#pragma once
// Chi-square statistics for the navigation filter's gates and consistency checks (NEES).
#include <Eigen/Dense>

namespace valvesim {

/// P(X <= x) for X ~ chi-square with `dof` >= 1 degrees of freedom.
double ChiSquareCdf(double x, int dof);
/// The x with ChiSquareCdf(x, dof) = probability, probability in (0, 1). Not for the hot path.
double ChiSquareQuantile(double probability, int dof);
/// Normalised estimation error squared e^T P^-1 e of an error e with covariance P (PD).
template <int N>
double Nees(const Eigen::Matrix<double, N, 1>& error, const Eigen::Matrix<double, N, N>& cov) {
  return error.dot(cov.llt().solve(error));
}

}  // namespace valvesim
