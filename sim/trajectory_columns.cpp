#include "sim/trajectory_columns.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "sim/simulation.hpp"

namespace valvesim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Visits every column in order; Sink is called as sink(name, value).
template <class Sink>
void VisitColumns(const Simulation& sim, Sink&& add) {
  const World& world = sim.world();
  const Scenario& s = sim.scenario();
  const int k = s.task.valve_index;
  const StepRecord& rec = sim.record();
  const InterventionCommand* cmd = rec.command;
  const VehicleState truth = world.vehicle();

  add("t_s", sim.time_s());
  add("task_phase", cmd ? static_cast<double>(cmd->phase) : kNaN);
  add("control_level",
      cmd && cmd->has_controller ? static_cast<double>(cmd->controller.level) : kNaN);
  add("dmp_phase_s", cmd ? cmd->dmp_phase_s : kNaN);
  add("detected", rec.detected ? 1.0 : 0.0);

  const Vec3 p_WB = truth.X_WB.translation();
  const Vec3 rpy_WB = RpyFromRotation(truth.X_WB.linear());
  add("x_WB_m", p_WB.x());
  add("y_WB_m", p_WB.y());
  add("z_WB_m", p_WB.z());
  add("roll_WB_rad", rpy_WB.x());
  add("pitch_WB_rad", rpy_WB.y());
  add("yaw_WB_rad", rpy_WB.z());
  const Vec3 v_B = truth.v_WB_B();
  add("u_B_m_s", v_B.x());
  add("v_B_m_s", v_B.y());
  add("w_B_m_s", v_B.z());
  add("r_B_rad_s", truth.w_WB_B().z());

  const Vec3 p_WB_est = rec.X_WB_est.translation();
  const Vec3 p_WB_std = rec.p_WB_cov.diagonal().cwiseSqrt();
  add("x_WB_est_m", p_WB_est.x());
  add("y_WB_est_m", p_WB_est.y());
  add("z_WB_est_m", p_WB_est.z());
  add("yaw_WB_est_rad", RpyFromRotation(rec.X_WB_est.linear()).z());
  add("std_x_WB_m", p_WB_std.x());
  add("std_y_WB_m", p_WB_std.y());
  add("std_z_WB_m", p_WB_std.z());
  add("nees_p_WB", Nees<3>(Vec3(p_WB - p_WB_est), rec.p_WB_cov));
  const std::optional<LandmarkEstimate>& panel = rec.panel;
  add("x_WP_est_m", panel ? panel->p_WP_W.x() : kNaN);
  add("y_WP_est_m", panel ? panel->p_WP_W.y() : kNaN);
  add("z_WP_est_m", panel ? panel->p_WP_W.z() : kNaN);
  add("heading_WP_est_rad", panel ? panel->heading_rad : kNaN);
  const std::optional<ValveEstimate>& valve_est = rec.valve;
  add("std_p_BV_m", valve_est ? valve_est->relative_position_std_m : kNaN);

  const auto add_pose = [&](const char* prefix, const char* suffix, bool valid, const Pose3& X) {
    const Vec3 p = X.translation();
    const Vec3 rpy = RpyFromRotation(X.linear());
    const char* axes[6] = {"x_VE_V", "y_VE_V", "z_VE_V", "roll_VE", "pitch_VE", "yaw_VE"};
    char name[64];
    for (int i = 0; i < 6; ++i) {
      std::snprintf(name, sizeof(name), "%s%s%s_%s", prefix, axes[i], suffix, i < 3 ? "m" : "rad");
      add(name, valid ? (i < 3 ? p[i] : rpy[i - 3]) : kNaN);
    }
  };
  add_pose("", "", true, world.X_WV(k).inverse() * world.X_WE());
  add_pose("", "_des", cmd && cmd->has_desired, cmd ? cmd->X_VE_desired : Pose3::Identity());
  add_pose("", "_est", valve_est.has_value(), cmd ? cmd->X_VE : Pose3::Identity());

  const ArmJoints q = world.joint_angles();
  const char* joints[4] = {"slew", "elevation", "elbow", "roll"};
  char name[64];
  for (int i = 0; i < 4; ++i) {
    std::snprintf(name, sizeof(name), "q_%s_rad", joints[i]);
    add(name, q[i]);
  }
  for (int i = 0; i < 4; ++i) {
    std::snprintf(name, sizeof(name), "q_%s_target_rad", joints[i]);
    add(name, cmd ? cmd->q_target[i] : kNaN);
  }
  add("jaw_gap_m", world.gripper().gap_m);
  add("valve_angle_rad", world.valve_angle_rad(k));
  add("valve_angle_est_rad", valve_est ? valve_est->angle_rad : kNaN);
  const char* nu[4] = {"u_cmd_m_s", "v_cmd_m_s", "w_cmd_m_s", "r_cmd_rad_s"};
  for (int i = 0; i < 4; ++i) add(nu[i], cmd ? cmd->nu_B[i] : kNaN);
  const std::span<const double> thrusts = world.thrusts_N();
  for (std::size_t i = 0; i < thrusts.size(); ++i) {
    std::snprintf(name, sizeof(name), "thrust_%s_N", s.vehicle.thrusters[i].name.c_str());
    add(name, thrusts[i]);
  }
}

}  // namespace

std::vector<std::string> TrajectoryColumns(const Simulation& sim) {
  std::vector<std::string> names;
  VisitColumns(sim, [&](const char* name, double) { names.emplace_back(name); });
  return names;
}

void FillTrajectoryRow(const Simulation& sim, std::span<double> row) {
  std::size_t i = 0;
  VisitColumns(sim, [&](const char*, double value) { row[i++] = value; });
}

}  // namespace valvesim
