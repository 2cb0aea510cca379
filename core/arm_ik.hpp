#pragma once
// Analytic inverse kinematics of the 4-DoF arm (core/arm_model.hpp, core/arm_kinematics.hpp)
// for the position of the tool centre point E, from the same ArmParams the simulation builds
// its multibody from.
//
// Geometry. The tool point lies on the roll axis, so its position depends on slew, elevation
// and elbow only; the arm is planar in the slew link's x-z plane. In that plane (x forward,
// z down, angles measured with the frames' y axes), with o1 = elevation_offset_m, o2 =
// elbow_offset_m and f = roll_offset_m + tool_offset_m,
//   p(e, b) = o1 + Ry(e) o2 + Ry(e + b) f,        p_AE_A = Rz(slew) p(e, b).
// The distance |p - o1| depends on the elbow only, which gives the elbow (two branches), then
// the elevation; the slew has two branches (facing the target, or turned by pi with the arm
// reaching over the slew axis). So there are at most 4 solutions; those outside the joint
// limits are discarded. The approach axis z_E is then fixed: a 4-DoF arm cannot choose its
// approach at a given position (see core/hierarchical_controller.hpp for how the controller
// deals with that); the roll joint alone turns the jaws about z_E (RollFor).
//
// Angles: limits of non-continuous joints are honoured with an optional margin (rad, shrinks
// each window from both ends); each returned angle is the representative, modulo 2 pi, that
// lies inside its window. Units: m, rad. Frame: every position is in the arm base A.
#include <array>
#include <string>

#include "core/arm_kinematics.hpp"
#include "core/arm_model.hpp"
#include "core/frames.hpp"
#include "core/panel_model.hpp"

namespace valvesim {

enum class IkVerdict {
  kReachable,   // at least one solution within the limits
  kOutOfReach,  // no arm of these link lengths reaches the point, whatever the limits
  kJointLimit,  // geometric solutions exist, but each one violates a joint limit
};

/// "reachable", "out_of_reach", "joint_limit".
const char* IkVerdictName(IkVerdict verdict);

struct IkSolutions {
  IkVerdict verdict = IkVerdict::kOutOfReach;
  int count = 0;                 // number of valid entries in q
  std::array<ArmJoints, 4> q{};  // (slew, elevation, elbow, roll); roll = the roll asked for
  int limiting_joint = -1;       // kJointLimit: 0 slew, 1 elevation, 2 elbow (the joint that
                                 // rules out the geometric solution closest to feasible)
};

/// One line for logs: "reachable (2 solutions)", "joint_limit (elbow)", "out_of_reach".
std::string DescribeIk(const IkSolutions& solutions);

/// Nominal grasp configuration: slew 0, elevation + elbow = pi/2 (z_E forward along x_B).
/// 1.28 rad balances the Cartesian margin to the elevation and elbow limits (about 3 cm each
/// way in the x-z plane with the default arm).
inline constexpr double kNominalGraspElevation_rad = 1.28;

class ArmIk {
 public:
  /// Throws std::invalid_argument when the geometry is not the planar one above: the y
  /// components of elevation_offset_m, elbow_offset_m, roll_offset_m and the x, y components
  /// of tool_offset_m must be 0.
  explicit ArmIk(const ArmParams& arm);

  /// All solutions for the tool position p_AE_A, with the limits shrunk by margin_rad (>= 0).
  /// slew_hint_rad picks the slew when the point lies on the slew axis. No allocation.
  IkSolutions Solve(const Vec3& p_AE_A, double margin_rad = 0.0, double slew_hint_rad = 0.0,
                    double roll_rad = 0.0) const;

  /// Index of the solution closest to q_ref (sum of squared joint differences over slew,
  /// elevation, elbow), or -1 when there is none.
  static int ClosestIndex(const IkSolutions& solutions, const ArmJoints& q_ref);

  /// The configuration within the limits (shrunk by margin_rad) whose tool point is closest
  /// to p_AE_A (exactly p_AE_A when reachable). Roll 0.
  ArmJoints ClosestFeasible(const Vec3& p_AE_A, double margin_rad) const;

  /// The configuration within the limits (shrunk by margin_rad) that turns the approach axis
  /// z_E as close as possible to z_E_A (unit, in A) - the slew to its heading, elevation +
  /// elbow to its pitch - and, among those, puts E closest to p_AE_A. Of the two slews that
  /// give a heading (facing it, or turned by pi with the tool pointing back), the one with the
  /// smaller approach error wins. When z_E_A is vertical the slew faces p_AE_A. Roll 0.
  ArmJoints ApproachConfiguration(const Vec3& p_AE_A, const Vec3& z_E_A, double margin_rad) const;

  /// The roll angle, nearest roll_reference_rad modulo 2 pi, that turns the jaws of the arm in
  /// configuration q (slew, elevation, elbow) closest to R_AE_desired: x_E along the
  /// projection of the desired x_E onto the plane normal to the achieved z_E.
  static double RollFor(const ArmJoints& q, const Mat3& R_AE_desired, double roll_reference_rad);

  /// Tool position in A (the translation of X_AE), without building the link poses.
  Vec3 ToolPosition_A(const ArmJoints& q) const;

  /// Whether q's slew, elevation and elbow lie within the limits shrunk by margin_rad.
  bool WithinLimits(const ArmJoints& q, double margin_rad) const;

  /// Reach of the tool from the elevation joint that any elbow angle gives, m.
  double max_reach_m() const { return r2_ + rf_; }
  double min_reach_m() const;

  const ArmParams& arm() const { return arm_; }

 private:
  struct Window {
    double lo, hi;
  };
  Window LimitWindow(int joint, double margin_rad) const;
  void AddPlanarSolutions(double slew, const Eigen::Vector2d& target, double margin_rad,
                          double roll_rad, IkSolutions* out, double* best_violation) const;
  Eigen::Vector2d Planar(double e, double b) const;
  Eigen::Vector2d V(double b) const;
  // Squared planar distance from `target` to the closest reachable point (e, b).
  double ClosestPlanar(const Eigen::Vector2d& target, const Window& we, const Window& wb, double* e,
                       double* b) const;
  // ApproachConfiguration for one slew candidate; returns the approach error, rad.
  double ApproachAtSlew(double slew, const Vec3& p_AE_A, const Vec3& z_E_A, double margin_rad,
                        ArmJoints* q) const;

  ArmParams arm_;
  std::array<bool, 3> continuous_{};
  std::array<double, 3> lo_{}, hi_{};
  Eigen::Vector2d o1_, o2_, f_;  // planar (x, z) offsets, see the header comment
  double r2_ = 0.0, rf_ = 0.0, beta_ = 0.0;
};

/// Where the vehicle hovers for the nominal grasp of valve `valve_index`: the body pose in W
/// for which E at the valve origin with R_VE = I (z_E = z_V into the panel, x_E along the bar)
/// is reached with the arm at (0, grasp_elevation_rad, pi/2 - grasp_elevation_rad, roll). The
/// vehicle is level and faces the panel (heading = panel heading); it does not depend on the
/// cross-bar angle (the roll joint absorbs it: roll = pi/2 + angle). Precondition: valid index.
Pose3 NominalHoverX_WB(const ArmParams& arm, const PanelParams& panel, int valve_index,
                       double grasp_elevation_rad = kNominalGraspElevation_rad);

/// The arm configuration of that nominal grasp for a cross-bar angle (rad from x_P about z_P).
ArmJoints NominalGraspJoints(double valve_angle_rad,
                             double grasp_elevation_rad = kNominalGraspElevation_rad);

}  // namespace valvesim
