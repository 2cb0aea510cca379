#pragma once
// The known acceleration of model-aided navigation (NavigationParams::model_aided): what the
// vehicle model says the commanded body force does to the vehicle, as an input to the EKF's
// prediction (EkfSlam::Predict), so that the filter can trust its prediction (a small process
// noise) and smooth the DVL's noise without lagging the vehicle's commanded motion.
//
//   f_B      the commanded force (the velocity controller's X, Y, Z), through the thrusters'
//            first-order lag (their mean time constant), plus the hull's damping at the
//            estimated velocity (translation only, water assumed still);
//   a_WB_W   = R_WB f_B / m, m the inertial mass in translation (mass_kg + added_mass_kg + the
//            arm links' masses; core/vehicle_model.hpp).
// The loads the model does not know (a current on the hull, net buoyancy or a trim, what a
// vehicle keeping station under them holds with a steady thrust) are the filter's disturbance
// state, estimated online (EkfSlam; core/navigation_model.hpp).
#include "core/arm_model.hpp"
#include "core/frames.hpp"
#include "core/vehicle_model.hpp"

namespace valvesim {

class CommandedAcceleration {
 public:
  CommandedAcceleration(const VehicleParams& vehicle, const ArmParams& arm);

  /// Advances over dt_s with the commanded force f_cmd_B_N held (B axes, N) and returns the
  /// known acceleration in W for the coming interval. R_WB: the vehicle's orientation (IMU);
  /// v_WB_W: its estimated velocity.
  Vec3 Step(double dt_s, const Vec3& f_cmd_B_N, const Mat3& R_WB, const Vec3& v_WB_W);

  double mass_kg() const { return mass_kg_; }

 private:
  VehicleParams vehicle_;
  double mass_kg_ = 0.0;
  double thrust_lag_s_ = 0.0;
  Vec3 f_thrust_B_N_ = Vec3::Zero();  // the commanded force after the thrusters' lag
};

}  // namespace valvesim
