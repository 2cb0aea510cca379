#include "core/thruster_allocation.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace valvesim {
namespace {

// Rows of the 6-D wrench that the allocation controls: X, Y, Z, N.
constexpr int kControlledRows[4] = {0, 1, 2, 5};

Eigen::Matrix<double, 4, Eigen::Dynamic> ControlledRows(
    const Eigen::Matrix<double, 6, Eigen::Dynamic>& T) {
  Eigen::Matrix<double, 4, Eigen::Dynamic> T4(4, T.cols());
  for (int r = 0; r < 4; ++r) T4.row(r) = T.row(kControlledRows[r]);
  return T4;
}

}  // namespace

double ThrustFromCommand(double u, double max_thrust_N) {
  const double c = std::clamp(u, -1.0, 1.0);
  return max_thrust_N * c * std::abs(c);
}

double CommandForThrust(double thrust_N, double max_thrust_N) {
  const double r = std::clamp(thrust_N / max_thrust_N, -1.0, 1.0);
  return std::copysign(std::sqrt(std::abs(r)), r);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> ConfigurationMatrix(
    const std::vector<ThrusterParams>& thrusters) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> T(6, static_cast<Eigen::Index>(thrusters.size()));
  for (std::size_t i = 0; i < thrusters.size(); ++i) {
    const Vec3& d = thrusters[i].direction_B;
    const Vec3& p = thrusters[i].position_B_m;
    T.col(static_cast<Eigen::Index>(i)) << d, p.cross(d);
  }
  return T;
}

int ControlledRank(const std::vector<ThrusterParams>& thrusters) {
  if (thrusters.empty()) return 0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(ControlledRows(ConfigurationMatrix(thrusters)));
  svd.setThreshold(1e-9);
  return static_cast<int>(svd.rank());
}

ThrusterAllocator::ThrusterAllocator(const std::vector<ThrusterParams>& thrusters)
    : T_(ConfigurationMatrix(thrusters)) {
  if (ControlledRank(thrusters) != 4) {
    std::fprintf(stderr,
                 "ThrusterAllocator: the thrusters cannot produce X, Y, Z, N independently\n");
    std::abort();
  }
  const Eigen::Matrix<double, 4, Eigen::Dynamic> T4 = ControlledRows(T_);
  // Full row rank: T4^+ = T4^T (T4 T4^T)^-1, the minimum-norm right inverse.
  const Eigen::Matrix4d gram = T4 * T4.transpose();
  T4_pinv_ = T4.transpose() * gram.inverse();
  for (const ThrusterParams& t : thrusters) max_thrust_N_.push_back(t.max_thrust_N);
}

AllocationResult ThrusterAllocator::Allocate(const Wrench4& tau,
                                             std::span<double> thrusts_N) const {
  AllocationResult result;
  double worst = 1.0;  // largest |f_i| / max_i, at least 1
  for (int i = 0; i < num_thrusters(); ++i) {
    const double f = T4_pinv_.row(i).dot(tau);
    thrusts_N[static_cast<std::size_t>(i)] = f;
    worst = std::max(worst, std::abs(f) / max_thrust_N_[static_cast<std::size_t>(i)]);
  }
  if (worst > 1.0) {
    result.saturated = true;
    result.scale = 1.0 / worst;
    for (double& f : thrusts_N) f *= result.scale;
  }
  return result;
}

AllocationResult ThrusterAllocator::AllocateCommands(const Wrench4& tau,
                                                     std::span<double> commands) const {
  const AllocationResult result = Allocate(tau, commands);
  for (std::size_t i = 0; i < commands.size(); ++i) {
    commands[i] = CommandForThrust(commands[i], max_thrust_N_[i]);
  }
  return result;
}

Vec6 ThrusterAllocator::WrenchOf(std::span<const double> thrusts_N) const {
  Vec6 w = Vec6::Zero();
  for (int i = 0; i < num_thrusters(); ++i) w += T_.col(i) * thrusts_N[static_cast<std::size_t>(i)];
  return w;
}

}  // namespace valvesim
