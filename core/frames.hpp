#pragma once
// Frames, poses and angle conventions shared by every layer (docs/architecture.md, "Frames and
// units").
//
//   W  world, NED: x north, y east, z down.
//   B  vehicle body (SNAME): x forward, y starboard, z down; origin at the centre of buoyancy.
//   C  camera, OpenCV: x right, y down, z along the optical axis.
//   P  panel: origin at the centre of the front face; x to the right and y down as seen by a
//      viewer facing the panel, z into the panel (so a camera facing it squarely has R_CP = I).
//   V_k valve k: origin at the centre of the handle's cross-bar (the grasp point), z along the
//      stem into the panel, x along the cross-bar; R_PV = Rz(angle_k).
//   A  arm base, E end-effector (tool centre point between the jaws, z = approach direction).
//
// Poses are Eigen isometries named X_AB (pose of B in A): X_AC = X_AB * X_BC.
// Euler angles are roll-pitch-yaw, intrinsic Z-Y-X: R = Rz(yaw) * Ry(pitch) * Rx(roll).
// Quaternions are Eigen's (w, x, y, z); wherever one crosses a file boundary the order
// is written next to it.
#include <Eigen/Geometry>
#include <numbers>

namespace valvesim {

using Pose3 = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

inline constexpr double kPi = std::numbers::pi;
constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

/// Pose from a rotation and a translation.
Pose3 MakePose(const Mat3& R_AB, const Vec3& p_AB_A);

/// R = Rz(yaw) * Ry(pitch) * Rx(roll); angles in rad.
Mat3 RotationFromRpy(double roll_rad, double pitch_rad, double yaw_rad);
Mat3 RotationFromRpy(const Vec3& rpy_rad);

/// Inverse of RotationFromRpy, with pitch in [-pi/2, pi/2]; returns (roll, pitch, yaw) in rad.
Vec3 RpyFromRotation(const Mat3& R);

/// Wraps an angle into (-pi, pi].
double WrapAngle(double angle_rad);

/// The angle equal to `angle_rad` modulo 2 pi that is closest to `reference_rad`.
double UnwrapNear(double angle_rad, double reference_rad);

/// Rotation angle of R_AB, in [0, pi] rad.
double RotationAngle(const Mat3& R_AB);

/// Skew-symmetric matrix [v]x such that [v]x * w = v.cross(w).
Mat3 Skew(const Vec3& v);

}  // namespace valvesim
