#pragma once
// The thrusters' dynamics: command u in [-1, 1] -> steady thrust max_thrust_N * u |u|
// (core/thruster_allocation.hpp), reached through a first-order lag of time_constant_s
// (discretised exactly, so a step reaches 1 - 1/e of its value after tau), plus optional
// seeded white noise (noise_std_N, stream "thruster_noise"), scaled by the thruster's health
// (SetThrustFactors: a failed thruster gives a fraction of it, 0 when dead; the lag state is
// unaffected), the result clamped to +-max_thrust_N. Positive thrust pushes the vehicle along
// the thruster's direction_B.
#include <cstdint>
#include <span>
#include <vector>

#include "core/frames.hpp"
#include "core/rng.hpp"
#include "core/thruster_allocation.hpp"
#include "core/vehicle_model.hpp"

namespace valvesim {

class Thrusters {
 public:
  Thrusters(const VehicleParams& vehicle, std::uint64_t seed, double dt_s);

  int size() const { return static_cast<int>(commands_.size()); }
  /// Commands in [-1, 1] (clamped), one per thruster in VehicleParams::thrusters order.
  /// Precondition: u.size() == size().
  void SetCommands(std::span<const double> u);
  /// Fraction of its thrust each thruster gives from the next Step on, in [0, 1] (1: healthy,
  /// the default). Precondition: factors.size() == size().
  void SetThrustFactors(std::span<const double> factors);
  /// Advances the lag one step from the current commands.
  void Step();

  std::span<const double> commands() const { return commands_; }
  std::span<const double> thrusts_N() const { return thrusts_N_; }
  /// Wrench of the present thrusts about the B origin, B axes.
  Vec6 Wrench_B() const { return allocator_.WrenchOf(thrusts_N_); }
  const ThrusterAllocator& allocator() const { return allocator_; }

 private:
  std::vector<ThrusterParams> params_;
  ThrusterAllocator allocator_;
  std::vector<double> lag_factor_;
  std::vector<double> commands_;
  std::vector<double> lagged_N_;   // the noiseless lag state
  std::vector<double> thrusts_N_;  // what acts on the vehicle
  std::vector<double> factors_;    // health per thruster
  Rng noise_;
};

}  // namespace valvesim
