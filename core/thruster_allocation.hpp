#pragma once
// Thruster law and allocation, pure math (no state but the precomputed matrices).
//
// Thrust law: a thruster commanded with u in [-1, 1] settles at thrust max_thrust_N * u |u|
// (quadratic in the propeller speed, saturating at max_thrust_N). The first-order lag between
// command and thrust lives in sim/thrusters.hpp.
//
// Allocation: the configuration matrix T (6 x n) maps thrusts f (N, one per thruster, in the
// order of VehicleParams::thrusters) to the body wrench (X, Y, Z, K, M, N) about the B origin
// in B axes: column i = [d_i; p_i x d_i]. The vehicle controls four degrees of freedom —
// surge X, sway Y, heave Z and yaw N — and leaves roll and pitch to the passive restoring
// moment, so the allocator inverts the 4 x n rows (X, Y, Z, N) of T with the Moore-Penrose
// pseudo-inverse (minimum-norm thrusts). Saturation keeps the wrench direction: when some
// |f_i| would exceed its max_thrust_N, the whole thrust vector is scaled down by one factor.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/frames.hpp"
#include "core/named_vector.hpp"
#include "core/vehicle_model.hpp"

namespace valvesim {

// Wrench4 (core/named_vector.hpp): the controlled wrench (X, Y, Z, N), surge, sway and heave
// forces (N, B axes) and the yaw moment about z_B (N m), about the B origin.

/// Thrust (N) of a thruster commanded with u (clamped to [-1, 1]): max_thrust_N * u |u|.
double ThrustFromCommand(double u, double max_thrust_N);

/// The command in [-1, 1] whose steady thrust is thrust_N (clamped to +-max_thrust_N).
double CommandForThrust(double thrust_N, double max_thrust_N);

/// 6 x n configuration matrix: wrench (X, Y, Z, K, M, N) about the B origin per newton of
/// each thruster.
Eigen::Matrix<double, 6, Eigen::Dynamic> ConfigurationMatrix(
    const std::vector<ThrusterParams>& thrusters);

/// Rank of the controlled rows (X, Y, Z, N) of the configuration matrix; allocation needs 4.
int ControlledRank(const std::vector<ThrusterParams>& thrusters);

struct AllocationResult {
  double scale = 1.0;  // 1 when nothing saturated, else the factor applied (0, 1)
  bool saturated = false;
};

class ThrusterAllocator {
 public:
  /// Precomputes T and the pseudo-inverse of its (X, Y, Z, N) rows. Precondition:
  /// ControlledRank(thrusters) == 4 (ValidateScenario checks it); aborts otherwise.
  explicit ThrusterAllocator(const std::vector<ThrusterParams>& thrusters);

  int num_thrusters() const { return static_cast<int>(max_thrust_N_.size()); }

  /// Thrusts (N) that produce `tau` (scaled down uniformly if any thruster would saturate).
  /// `thrusts_N` must have num_thrusters() elements. No allocation.
  AllocationResult Allocate(const Wrench4& tau, std::span<double> thrusts_N) const;

  /// Same, as commands in [-1, 1] (through CommandForThrust).
  AllocationResult AllocateCommands(const Wrench4& tau, std::span<double> commands) const;

  /// Full 6-D wrench about the B origin (B axes) of the given thrusts (N).
  Vec6 WrenchOf(std::span<const double> thrusts_N) const;

  const Eigen::Matrix<double, 6, Eigen::Dynamic>& configuration() const { return T_; }
  const Eigen::Matrix<double, Eigen::Dynamic, 4>& pseudo_inverse() const { return T4_pinv_; }

 private:
  Eigen::Matrix<double, 6, Eigen::Dynamic> T_;
  Eigen::Matrix<double, Eigen::Dynamic, 4> T4_pinv_;
  std::vector<double> max_thrust_N_;
};

}  // namespace valvesim
