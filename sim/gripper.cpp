#include "sim/gripper.hpp"

#include <cmath>
#include <limits>

#include "sim/bullet_conversions.hpp"

namespace valvesim {
namespace {

void AddCheck(const GraspCheck& c, Event* e) {
  e->data.emplace_back("valve", static_cast<std::int64_t>(c.valve));
  e->data.emplace_back("position_error_m", c.position_error_m);
  e->data.emplace_back("angle_error_deg", c.angle_error_deg);
  e->data.emplace_back("approach_error_deg", c.approach_error_deg);
  e->data.emplace_back("bar_error_deg", c.bar_error_deg);
  if (!c.ok) {
    e->data.emplace_back("failed", c.failed);
    e->data.emplace_back("position_tolerance_m", c.position_tolerance_m);
    e->data.emplace_back("angle_tolerance_deg", c.angle_tolerance_deg);
  }
  e->data.emplace_back("message", c.message);
}

}  // namespace

Gripper::Gripper(const Scenario& s, BulletWorld* bw, VehicleMultibody* vehicle,
                 PanelMultibody* panel)
    : bw_(bw),
      vehicle_(vehicle),
      panel_(panel),
      params_(s.arm.gripper),
      dt_s_(s.sim.physics_dt_s),
      bar_diameter_m_(s.panel.crossbar_diameter_m),
      position_tolerance_m_(s.task.grasp_position_tolerance_m),
      angle_tolerance_deg_(s.task.grasp_angle_tolerance_deg),
      tool_offset_L3_(s.arm.tool_offset_m),
      com_L3_(s.arm.roll.link_com_m),
      valve_poses_(s.panel.valves.size()) {
  status_.gap_m = params_.open_width_m;
}

Gripper::~Gripper() {
  if (grasp_) bw_->world.removeMultiBodyConstraint(grasp_.get());
}

Pose3 Gripper::X_WE() const {
  return vehicle_->X_WL(3) * MakePose(Mat3::Identity(), tool_offset_L3_);
}

GraspCheck Gripper::Check() const {
  std::vector<Pose3> poses(static_cast<std::size_t>(panel_->num_valves()));
  for (int k = 0; k < panel_->num_valves(); ++k)
    poses[static_cast<std::size_t>(k)] = panel_->X_WV(k);
  return EvaluateGrasp(X_WE(), poses, position_tolerance_m_, angle_tolerance_deg_);
}

void Gripper::Close(double t_s, std::vector<Event>* events) {
  if (status_.phase != GripperPhase::kOpen && status_.phase != GripperPhase::kOpening) return;
  status_.phase = GripperPhase::kClosing;
  checked_this_close_ = false;
  events->push_back({t_s, "gripper_close", {{"gap_m", status_.gap_m}}});
}

void Gripper::Open(double t_s, std::vector<Event>* events) {
  if (status_.phase == GripperPhase::kOpen || status_.phase == GripperPhase::kOpening) return;
  if (grasp_) Detach(t_s, events);
  status_.phase = GripperPhase::kOpening;
  events->push_back({t_s, "gripper_open", {{"gap_m", status_.gap_m}}});
}

void Gripper::Step(double t_s, std::vector<Event>* events) {
  const double rate = params_.close_time_s > 0.0
                          ? (params_.open_width_m - params_.closed_width_m) / params_.close_time_s
                          : std::numeric_limits<double>::infinity();
  if (status_.phase == GripperPhase::kClosing) {
    const double gap = status_.gap_m - rate * dt_s_;
    if (!checked_this_close_ && gap <= bar_diameter_m_) {
      checked_this_close_ = true;
      for (int k = 0; k < panel_->num_valves(); ++k)
        valve_poses_[static_cast<std::size_t>(k)] = panel_->X_WV(k);
      status_.last_check =
          EvaluateGrasp(X_WE(), valve_poses_, position_tolerance_m_, angle_tolerance_deg_);
      status_.has_check = true;
      if (status_.last_check.ok) {
        SetGap(bar_diameter_m_);
        Attach(t_s, events);
        return;
      }
      Event e{t_s, "grasp_failed", {}};
      AddCheck(status_.last_check, &e);
      events->push_back(std::move(e));
    }
    if (gap <= params_.closed_width_m) {
      SetGap(params_.closed_width_m);
      status_.phase = GripperPhase::kClosedEmpty;
    } else {
      SetGap(gap);
    }
  } else if (status_.phase == GripperPhase::kOpening) {
    const double gap = status_.gap_m + rate * dt_s_;
    if (gap >= params_.open_width_m) {
      SetGap(params_.open_width_m);
      status_.phase = GripperPhase::kOpen;
    } else {
      SetGap(gap);
    }
  }
}

void Gripper::SetGap(double gap_m) {
  status_.gap_m = gap_m;
  vehicle_->SetJawGap(gap_m);
}

void Gripper::Attach(double t_s, std::vector<Event>* events) {
  const int k = status_.last_check.valve;
  const Pose3 X_WL3 = vehicle_->X_WL(3);
  const Pose3 X_WV = panel_->X_WV(k);
  const Vec3 p_WE = X_WL3 * tool_offset_L3_;
  // Lock the present relative pose: pivot at E in both links, frames aligned now.
  const btVector3 pivot_in_wrist = ToBt(Vec3(tool_offset_L3_ - com_L3_));
  const btVector3 pivot_in_valve = ToBt(Vec3(X_WV.inverse() * p_WE));
  const Mat3 R_VL3 = X_WV.linear().transpose() * X_WL3.linear();
  grasp_ = std::make_unique<btMultiBodyFixedConstraint>(vehicle_->body(), 3, panel_->body(), k,
                                                        pivot_in_wrist, pivot_in_valve,
                                                        btMatrix3x3::getIdentity(), ToBt(R_VL3));
  grasp_->setMaxAppliedImpulse(params_.hold_force_N * dt_s_);
  bw_->world.addMultiBodyConstraint(grasp_.get());
  bw_->SetClosedChain(true);
  panel_->SetHeld(k, true);
  status_.phase = GripperPhase::kGrasped;
  status_.grasped_valve = k;
  Event e{t_s, "grasp", {}};
  AddCheck(status_.last_check, &e);
  e.data.emplace_back("valve_angle_deg", RadToDeg(panel_->angle_rad(k)));
  events->push_back(std::move(e));
}

void Gripper::Detach(double t_s, std::vector<Event>* events) {
  const int k = status_.grasped_valve;
  bw_->world.removeMultiBodyConstraint(grasp_.get());
  bw_->SetClosedChain(false);
  grasp_.reset();
  panel_->SetHeld(k, false);
  status_.grasped_valve = -1;
  events->push_back({t_s,
                     "release",
                     {{"valve", static_cast<std::int64_t>(k)},
                      {"valve_angle_deg", RadToDeg(panel_->angle_rad(k))}}});
}

}  // namespace valvesim
