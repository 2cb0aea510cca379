#include "sim/thrusters.hpp"

#include <algorithm>

#include "core/hydrodynamics.hpp"

namespace valvesim {

Thrusters::Thrusters(const VehicleParams& vehicle, std::uint64_t seed, double dt_s)
    : params_(vehicle.thrusters),
      allocator_(vehicle.thrusters),
      commands_(vehicle.thrusters.size(), 0.0),
      lagged_N_(vehicle.thrusters.size(), 0.0),
      thrusts_N_(vehicle.thrusters.size(), 0.0),
      factors_(vehicle.thrusters.size(), 1.0),
      noise_(seed, "thruster_noise") {
  for (const ThrusterParams& t : params_) lag_factor_.push_back(LagFactor(dt_s, t.time_constant_s));
}

void Thrusters::SetCommands(std::span<const double> u) {
  for (std::size_t i = 0; i < commands_.size(); ++i) commands_[i] = std::clamp(u[i], -1.0, 1.0);
}

void Thrusters::SetThrustFactors(std::span<const double> factors) {
  std::copy(factors.begin(), factors.end(), factors_.begin());
}

void Thrusters::Step() {
  for (std::size_t i = 0; i < commands_.size(); ++i) {
    const ThrusterParams& t = params_[i];
    const double target = ThrustFromCommand(commands_[i], t.max_thrust_N);
    lagged_N_[i] += (target - lagged_N_[i]) * lag_factor_[i];
    double f = lagged_N_[i];
    if (t.noise_std_N > 0.0) f += t.noise_std_N * noise_.Normal();
    thrusts_N_[i] = std::clamp(factors_[i] * f, -t.max_thrust_N, t.max_thrust_N);
  }
}

}  // namespace valvesim
