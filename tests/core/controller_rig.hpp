#pragma once
// The controller's test rig: the hierarchical controller in closed loop with the kinematic
// plant (tests/support/kinematic_plant.hpp), shared by the controller's and the keep-out's tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <ostream>
#include <vector>

#include "core/arm_ik.hpp"
#include "core/hierarchical_controller.hpp"
#include "core/keep_out.hpp"
#include "core/panel_model.hpp"
#include "support/kinematic_plant.hpp"

namespace valvesim {

inline void PrintTo(ControlLevel level, std::ostream* os) { *os << ControlLevelName(level); }

namespace controller_test {

constexpr double kDt = 0.05;  // 20 Hz control

// Controller + kinematic plant in closed loop; the plant's true state stands in for the
// navigation estimate. The target is held in W, as the loop holds the DMP's or the pilot's.
struct Rig {
  ArmParams arm;
  ControllerParams params;
  PanelParams panel;
  Pose3 X_WB0 = NominalHoverX_WB(arm, panel, 1);
  std::vector<BodySphere> hull = HullEndSpheres_B(VehicleParams{});
  KinematicPlant plant{arm, KinematicPlantParams{}, X_WB0, InitialJoints(arm)};
  HierarchicalController ctrl{arm, params, hull};
  std::optional<Pose3> X_WF;  // the panel face, when the controller is given it
  std::vector<ControllerOutput> log;
  std::vector<Pose3> vehicle;
  std::vector<Vec3> ee_W;
  std::vector<double> clearance_m;  // true, of the arm's joints and the hull (with X_WF)

  Rig() : Rig(ControllerParams{}, Pose3::Identity()) {}
  // The vehicle starts at X_WB0 moved by X_offset (in W), the controller with params.
  Rig(const ControllerParams& p, const Pose3& X_offset)
      : params(p), X_WB0(X_offset * NominalHoverX_WB(arm, panel, 1)) {
    ctrl.Reset(X_WB0);
    log.reserve(4000);
    vehicle.reserve(4000);
    ee_W.reserve(4000);
    clearance_m.reserve(4000);
  }
  double Clearance_m() const {
    const Pose3 X_BF = plant.X_WB().inverse() * *X_WF;
    return std::min(ArmFaceClearance_m(arm, X_BF, plant.q()), HullFaceClearance_m(hull, X_BF));
  }
  ControllerOutput Tick(const Pose3& X_WE_target, bool align) {
    DesiredEePose target{plant.X_WB().inverse() * X_WE_target, align};
    if (X_WF) target.X_BF = plant.X_WB().inverse() * *X_WF;
    const ControllerOutput out = ctrl.Step(target, plant.q(), plant.X_WB());
    plant.Step(kDt, out.q_target, out.nu_B);
    log.push_back(out);
    vehicle.push_back(plant.X_WB());
    ee_W.push_back(plant.X_WE().translation());
    if (X_WF) clearance_m.push_back(Clearance_m());
    return out;
  }
  void Run(const Pose3& X_WE_target, bool align, double seconds) {
    for (int k = 0; k < static_cast<int>(seconds / kDt); ++k) Tick(X_WE_target, align);
  }
  double EeError(const Pose3& X_WE_target) const {
    return (plant.X_WE().translation() - X_WE_target.translation()).norm();
  }
  int Switches() const {
    int n = 0;
    for (const auto& o : log) n += o.switched ? 1 : 0;
    return n;
  }
};

// The nominal grasp pose of valve 1 in W (E at the valve, R_VE = I).
inline Pose3 GraspPose_W(const Rig& rig, double valve_angle = 0.0) {
  return rig.panel.X_WP() * rig.panel.X_PV(1, valve_angle);
}

}  // namespace controller_test
}  // namespace valvesim
