#pragma once
// Private to sim/world*: the two-jaw gripper and the grasp.
//
// The jaws are geometry on the wrist link (sim/vehicle_multibody.hpp) whose gap moves
// kinematically at (open - closed) / close_time_s. Closing: when the gap reaches the cross-bar
// diameter the grasp test runs (sim/grasp.hpp) on the true poses; if it passes, a fixed
// constraint locks the valve's link to the wrist in their relative pose at that instant (no
// snapping) and the jaws stop on the bar; otherwise the jaws close on nothing and a
// "grasp_failed" event says which tolerance failed by how much. The jaws never collide with
// valve handles (sim/bullet_world.hpp says why); they do collide with the panel. Opening releases
// the valve at once. The grasp transmits up to hold_force_N (and as many N m); beyond, it slips.
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>

#include <memory>
#include <vector>

#include "core/scenario.hpp"
#include "sim/grasp.hpp"
#include "sim/panel_multibody.hpp"
#include "sim/run_observer.hpp"
#include "sim/vehicle_multibody.hpp"

namespace valvesim {

class Gripper {
 public:
  Gripper(const Scenario& scenario, BulletWorld* bw, VehicleMultibody* vehicle,
          PanelMultibody* panel);
  ~Gripper();
  Gripper(const Gripper&) = delete;
  Gripper& operator=(const Gripper&) = delete;

  /// Starts closing (no effect unless open or opening).
  void Close(double t_s, std::vector<Event>* events);
  /// Releases any valve and starts opening (no effect unless closing, closed or grasping).
  void Open(double t_s, std::vector<Event>* events);
  /// Moves the jaws one step and runs the grasp test when they reach the bar. Call before the
  /// Bullet step.
  void Step(double t_s, std::vector<Event>* events);

  const GripperStatus& status() const { return status_; }
  /// The grasp test on the current true poses (does not act).
  GraspCheck Check() const;
  /// Tool centre point in W, from Bullet's wrist pose.
  Pose3 X_WE() const;

 private:
  void Attach(double t_s, std::vector<Event>* events);
  void Detach(double t_s, std::vector<Event>* events);
  void SetGap(double gap_m);

  BulletWorld* bw_;
  VehicleMultibody* vehicle_;
  PanelMultibody* panel_;
  GripperParams params_;
  double dt_s_;
  double bar_diameter_m_;
  double position_tolerance_m_;
  double angle_tolerance_deg_;
  Vec3 tool_offset_L3_;
  Vec3 com_L3_;
  bool checked_this_close_ = false;
  GripperStatus status_;
  std::unique_ptr<btMultiBodyFixedConstraint> grasp_;
  std::vector<Pose3> valve_poses_;  // scratch for the grasp test
};

}  // namespace valvesim
