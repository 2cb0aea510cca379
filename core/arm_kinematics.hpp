#pragma once
// Forward kinematics of the 4-DoF arm (core/arm_model.hpp for the frames). Joint vector
// q = (slew, elevation, elbow, roll) in rad. Link frames: L1 slew link, L2 upper arm,
// L3 forearm, L4 wrist (roll link); E the tool centre point. All poses are in the arm base A
// unless the name says otherwise.
#include <array>

#include "core/arm_model.hpp"
#include "core/frames.hpp"

namespace valvesim {

using ArmJoints = Eigen::Vector4d;

/// Pose of the arm base A in the body frame B.
Pose3 X_BA(const ArmParams& arm);

/// Poses of L1..L4 and E in A: {X_AL1, X_AL2, X_AL3, X_AL4, X_AE}.
std::array<Pose3, 5> ArmLinkPoses_A(const ArmParams& arm, const ArmJoints& q);

/// Pose of the tool centre point E in A.
Pose3 X_AE(const ArmParams& arm, const ArmJoints& q);

}  // namespace valvesim
