#pragma once
// What the camera can see at one instant: the contract between the simulation (which fills it
// from the true state) and the renderer (which draws it). Geometry comes from the scenario.
#include <vector>

#include "core/arm_kinematics.hpp"
#include "core/frames.hpp"

namespace valvesim {

struct SceneState {
  Pose3 X_WB = Pose3::Identity();       // vehicle body pose in W
  ArmJoints q_arm = ArmJoints::Zero();  // slew, elevation, elbow, roll, rad
  double jaw_gap_m = 0.06;              // gripper opening
  std::vector<double> valve_angle_rad;  // per panel valve: cross-bar angle from x_P about z_P
};

}  // namespace valvesim
