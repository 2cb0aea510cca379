#pragma once
// The gripper's public types and the grasp test: would jaws at X_WE hold a valve's
// cross-bar? Pure geometry (Eigen only, no Bullet).
//
// The jaws close along y_E and straddle the cross-bar when the bar (x_V) lies along x_E, and
// E's approach axis z_E is along the stem axis z_V. The ideal grasp pose is therefore R_VE = I,
// or R_VE = Rz(pi) (the jaws are symmetric), with E at V (the cross-bar centre). Errors:
//   position_error_m   |p_VE|, the distance from E to the grasp point V;
//   angle_error_deg    rotation angle between R_WE and the nearer of the two ideal poses;
//   approach_error_deg angle between z_E and z_V (part of the above);
//   bar_error_deg      angle between the closing direction y_E and the plane normal to the bar.
// The valve considered is the one whose grasp point is nearest to E.
#include <span>
#include <string>

#include "core/frames.hpp"

namespace valvesim {

struct GraspCheck {
  bool ok = false;
  int valve = -1;      // index of the nearest valve, -1 if there is none
  std::string failed;  // "" when ok, else "position" or "angle"
  double position_error_m = 0.0;
  double angle_error_deg = 0.0;
  double approach_error_deg = 0.0;
  double bar_error_deg = 0.0;
  double position_tolerance_m = 0.0;
  double angle_tolerance_deg = 0.0;
  std::string message;  // one sentence: what held, or which tolerance failed by how much
};

enum class GripperPhase { kOpen, kClosing, kGrasped, kClosedEmpty, kOpening };
const char* GripperPhaseName(GripperPhase phase);

struct GripperStatus {
  GripperPhase phase = GripperPhase::kOpen;
  double gap_m = 0.0;      // current jaw gap
  int grasped_valve = -1;  // valve held, -1 if none
  bool has_check = false;  // a close has reached the cross-bar width since the start
  GraspCheck last_check;   // the grasp test of the last close (valid when has_check)
};

/// Evaluates a grasp of the nearest of the valves at X_WV (one pose per valve, W).
GraspCheck EvaluateGrasp(const Pose3& X_WE, std::span<const Pose3> X_WV,
                         double position_tolerance_m, double angle_tolerance_deg);

}  // namespace valvesim
