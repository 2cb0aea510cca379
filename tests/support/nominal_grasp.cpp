#include "support/nominal_grasp.hpp"

namespace valvesim {

void StartAtNominalGrasp(Scenario* s, int valve_index, double valve_angle_rad,
                         double roll_offset_rad) {
  const Pose3 X_WB = NominalHoverX_WB(s->arm, s->panel, valve_index);
  s->vehicle.initial_position_W_m = X_WB.translation();
  s->vehicle.initial_rpy_deg = RpyFromRotation(X_WB.linear()) * RadToDeg(1.0);
  const ArmJoints q = NominalGraspJoints(valve_angle_rad);
  s->arm.slew.initial_rad = q[0];
  s->arm.elevation.initial_rad = q[1];
  s->arm.elbow.initial_rad = q[2];
  s->arm.roll.initial_rad = q[3] + roll_offset_rad;
}

void PushAgainstAWall(Scenario* s) {
  s->panel.width_m = 3.0;
  s->panel.height_m = 3.0;
  PushParams push;
  push.duration_s = 3600.0;
  push.force_N = Vec3(120.0, 0.0, 0.0);
  push.frame = "world";
  s->perturbations.push_back(push);
}

}  // namespace valvesim
