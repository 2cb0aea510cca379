#include "core/commanded_acceleration.hpp"

#include "core/hydrodynamics.hpp"

namespace valvesim {

CommandedAcceleration::CommandedAcceleration(const VehicleParams& vehicle, const ArmParams& arm)
    : vehicle_(vehicle) {
  mass_kg_ = vehicle.mass_kg + vehicle.added_mass_kg.x();
  for (const JointParams* j : arm.joints()) mass_kg_ += j->link_mass_kg;
  double lag_sum_s = 0.0;
  for (const ThrusterParams& t : vehicle.thrusters) lag_sum_s += t.time_constant_s;
  if (!vehicle.thrusters.empty()) {
    thrust_lag_s_ = lag_sum_s / static_cast<double>(vehicle.thrusters.size());
  }
}

Vec3 CommandedAcceleration::Step(double dt_s, const Vec3& f_cmd_B_N, const Mat3& R_WB,
                                 const Vec3& v_WB_W) {
  f_thrust_B_N_ += (f_cmd_B_N - f_thrust_B_N_) * LagFactor(dt_s, thrust_lag_s_);
  Vec6 nu_B = Vec6::Zero();
  nu_B.head<3>() = R_WB.transpose() * v_WB_W;
  return R_WB * (f_thrust_B_N_ + DampingWrench_B(vehicle_, nu_B).head<3>()) / mass_kg_;
}

}  // namespace valvesim
