#pragma once
// Forward kinematics of the 4-DoF arm (core/arm_model.hpp for the frames). Joint vector
// q = (slew, elevation, elbow, roll) in rad. Link frames: L1 slew link, L2 upper arm,
// L3 forearm, L4 wrist (roll link); E the tool centre point. All poses are in the arm base A
// unless the name says otherwise.
//
// For cross-checks against a multibody model: the origin of L_i lies on joint i's axis, at the
// joint (L1 at A's origin, L2 at elevation_offset_m in L1, L3 at elbow_offset_m in L2, L4 at
// roll_offset_m in L3), and joint i turns L_i about its own z (slew, roll) or y (elevation,
// elbow) axis. At q = 0 every frame is parallel to A. So X_AL_i.translation() is where a
// simulator's joint i pivot must be, and X_AL_i.linear() the orientation of the link it moves
// (independent of where that link's centre of mass is).
#include <array>

#include "core/arm_model.hpp"
#include "core/frames.hpp"
#include "core/named_vector.hpp"

namespace valvesim {

/// Pose of the arm base A in the body frame B.
Pose3 X_BA(const ArmParams& arm);

/// Poses of L1..L4 and E in A: {X_AL1, X_AL2, X_AL3, X_AL4, X_AE}.
std::array<Pose3, 5> ArmLinkPoses_A(const ArmParams& arm, const ArmJoints& q);

/// Pose of the tool centre point E in A.
Pose3 X_AE(const ArmParams& arm, const ArmJoints& q);

/// Pose of E in the body frame B: X_BA * X_AE.
Pose3 X_BE(const ArmParams& arm, const ArmJoints& q);

/// Joint angles of the arm's initial ("ready") pose, from ArmParams' initial_rad fields.
ArmJoints InitialJoints(const ArmParams& arm);

/// Rotation R_AE of the tool. The link offsets carry no rotation, so it depends on the joints
/// only: R_AE = Rz(slew) * Ry(elevation + elbow) * Rz(roll).
Mat3 R_AE(const ArmJoints& q);

/// Approach axis z_E expressed in A: Rz(slew) * (sin(el + elb), 0, cos(el + elb)). With z_A
/// down, the tool points horizontally forward when elevation + elbow = pi/2.
Vec3 ApproachAxis_A(const ArmJoints& q);

}  // namespace valvesim
