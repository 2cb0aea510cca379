// Valve estimates, the handle-angle and detection trackers, and the Navigator
// (core/navigator.hpp; docs/architecture.md, "Navigation").
#include "core/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace valvesim {
namespace {

double Square(double v) { return v * v; }

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "valvesim: navigation invariant violated: %s\n", what);
  std::abort();
}

}  // namespace

// ---- Valves ----------------------------------------------------------------------------------

ValveEstimate ComposeValveEstimate(const LandmarkEstimate& panel_estimate, const PanelParams& panel,
                                   int k, double angle_rad, double angle_var_rad2) {
  if (k < 0 || k >= static_cast<int>(panel.valves.size())) {
    throw std::out_of_range("ComposeValveEstimate: valve index " + std::to_string(k) +
                            " not in [0, " + std::to_string(panel.valves.size()) + ")");
  }
  const Pose3 X_WP = panel_estimate.X_WP();
  const Pose3 X_PV = panel.X_PV(k, angle_rad);
  ValveEstimate v;
  v.X_WV = X_WP * X_PV;
  v.angle_rad = angle_rad;
  // Inputs (p_WP_W, heading, angle) -> outputs (p_WV_W, rotation in W). A heading change turns
  // the panel about z_W (y_P, down); an angle change turns the valve about z_P.
  const Vec3 p_PV_W = X_WP.linear() * X_PV.translation();
  Eigen::Matrix<double, 6, 5> J = Eigen::Matrix<double, 6, 5>::Zero();
  J.block<3, 3>(0, 0) = Mat3::Identity();
  J.block<3, 1>(0, 3) = Vec3::UnitZ().cross(p_PV_W);
  J.block<3, 1>(3, 3) = Vec3::UnitZ();
  J.block<3, 1>(3, 4) = X_WP.linear().col(2);
  Eigen::Matrix<double, 5, 5> C = Eigen::Matrix<double, 5, 5>::Zero();
  C.topLeftCorner<4, 4>() = panel_estimate.cov;
  C(4, 4) = angle_var_rad2;
  v.cov = J * C * J.transpose();
  return v;
}

ValveAngleTracker::ValveAngleTracker(const PanelParams& panel, const NavigationParams& nav)
    : measured_var_(Square(DegToRad(nav.valve_angle_std_deg))),
      drift_var_per_s_(Square(DegToRad(nav.valve_angle_drift_deg_per_sqrt_s))),
      gate_sigma_(nav.valve_angle_gate_sigma),
      reset_after_(nav.valve_angle_reset_after) {
  for (const ValveParams& v : panel.valves) angle_rad_.push_back(DegToRad(v.initial_angle_deg));
  const std::size_t n = angle_rad_.size();
  var_rad2_.assign(n, Square(DegToRad(nav.initial_valve_angle_std_deg)));
  t_s_.assign(n, 0.0);
  measured_.assign(n, 0);
  rejected_in_row_.assign(n, 0);
  last_rejected_rad_.assign(n, 0.0);
  rejected_total_.assign(n, 0);
}

void ValveAngleTracker::Update(double t_s, const PanelDetection& detection) {
  const std::size_t n = std::min(angle_rad_.size(), detection.valve_angle_rad.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (!detection.valve_angle_rad[k]) continue;
    // The measurement is modulo pi: take the representative nearest the estimate.
    const double raw = *detection.valve_angle_rad[k] - angle_rad_[k];
    const double innovation = raw - kPi * std::round(raw / kPi);
    const double z = angle_rad_[k] + innovation;
    const double prior_var = var_rad2_[k] + drift_var_per_s_ * std::max(0.0, t_s - t_s_[k]);
    const double s = prior_var + measured_var_;
    if (Square(innovation) > Square(gate_sigma_) * s) {
      // An outlier, unless the outliers keep agreeing with one another.
      const double d = z - last_rejected_rad_[k];
      const bool agrees = rejected_in_row_[k] > 0 && Square(d - kPi * std::round(d / kPi)) <=
                                                         Square(gate_sigma_) * 2.0 * measured_var_;
      rejected_in_row_[k] = agrees ? rejected_in_row_[k] + 1 : 1;
      last_rejected_rad_[k] = z;
      ++rejected_total_[k];
      if (rejected_in_row_[k] < reset_after_) continue;
      angle_rad_[k] = z;
      var_rad2_[k] = measured_var_;
    } else {
      const double gain = prior_var / s;
      angle_rad_[k] += gain * innovation;
      var_rad2_[k] = (1.0 - gain) * prior_var;
    }
    rejected_in_row_[k] = 0;
    t_s_[k] = t_s;
    measured_[k] = 1;
  }
}

// ---- Detection events ------------------------------------------------------------------------

const char* DetectionTransitionName(DetectionTransition t) {
  switch (t) {
    case DetectionTransition::kNone:
      return "none";
    case DetectionTransition::kFirstDetection:
      return "first_detection";
    case DetectionTransition::kLost:
      return "detection_lost";
    case DetectionTransition::kRegained:
      return "detection_regained";
  }
  return "?";
}

DetectionTracker::DetectionTracker(int lost_after_missed_ticks)
    : lost_after_(std::max(1, lost_after_missed_ticks)) {}

DetectionTransition DetectionTracker::OnCameraTick(bool accepted) {
  if (accepted) {
    missed_ = 0;
    if (!ever_seen_) {
      ever_seen_ = in_view_ = true;
      return DetectionTransition::kFirstDetection;
    }
    if (!in_view_) {
      in_view_ = true;
      return DetectionTransition::kRegained;
    }
    return DetectionTransition::kNone;
  }
  if (missed_ < std::numeric_limits<int>::max()) ++missed_;
  if (in_view_ && missed_ >= lost_after_) {
    in_view_ = false;
    return DetectionTransition::kLost;
  }
  return DetectionTransition::kNone;
}

// ---- Navigator -------------------------------------------------------------------------------

Navigator::Navigator(const Scenario& s)
    : panel_(s.panel),
      ekf_(s.navigation, s.sensors, s.camera.X_BC()),
      valve_angles_(s.panel, s.navigation),
      tracker_(s.navigation.lost_after_missed_ticks),
      first_sightings_(s.navigation.landmark_init_detections, ekf_.detection_gate()),
      rejected_sightings_(std::max(1, s.navigation.landmark_reinit_after_rejections),
                          ekf_.detection_gate()),
      reinitialize_(s.navigation.landmark_reinit_after_rejections > 0),
      attitude_(s.navigation.attitude_time_constant_s),
      model_aided_(s.navigation.model_aided),
      commanded_(s.vehicle, s.arm) {}

void Navigator::OnCommand(double dt_s, const Vec3& f_cmd_B_N, bool held) {
  if (!model_aided_ || !imu_ || !ekf_.initialized()) return;
  ekf_.PauseModelCheck(held);
  if (!ekf_.model_trusted()) {
    a_WB_W_.setZero();
    return;
  }
  a_WB_W_ = commanded_.Step(dt_s, f_cmd_B_N, imu_->R_WB, ekf_.v_WB_W());
}

void Navigator::Start(double t_s, const Vec3& p_WB_W, const Vec3& v_WB_W) {
  ekf_.Initialize(t_s, p_WB_W, v_WB_W);
}

SensorUpdateResult Navigator::OnSensors(const SensorReadings& r) {
  if (!ekf_.initialized()) Fail("Navigator::OnSensors before Start");
  if (r.imu) {
    imu_raw_ = *r.imu;
    imu_ = attitude_.Update(*r.imu);
  }
  SensorUpdateResult result;
  if (r.depth) {
    ekf_.Predict(std::max(ekf_.time_s(), r.depth->t_s), a_WB_W_);
    result.depth = ekf_.UpdateDepth(r.depth->z_W_m);
  }
  if (r.dvl && imu_) {
    ekf_.Predict(std::max(ekf_.time_s(), r.dvl->t_s), a_WB_W_);
    const bool trusted = ekf_.model_trusted();
    result.dvl = ekf_.UpdateDvl(r.dvl->v_WB_B, imu_raw_->R_WB);
    result.model_fault = trusted && !ekf_.model_trusted();
  }
  if (r.imu) ekf_.Predict(std::max(ekf_.time_s(), r.imu->t_s), a_WB_W_);
  return result;
}

CameraTickResult Navigator::OnCamera(double t_s, const PanelDetection* detection) {
  if (!ekf_.initialized()) Fail("Navigator::OnCamera before Start");
  ekf_.Predict(std::max(ekf_.time_s(), t_s), a_WB_W_);
  CameraTickResult result;
  if (detection && imu_) result.update = UpdatePanel(*detection, imu_raw_->R_WB);
  const bool accepted =
      result.update == UpdateResult::kAccepted || result.update == UpdateResult::kInitialized ||
      result.update == UpdateResult::kReacquired || result.update == UpdateResult::kReinitialized;
  if (accepted) valve_angles_.Update(t_s, *detection);
  result.transition = tracker_.OnCameraTick(accepted);
  return result;
}

UpdateResult Navigator::UpdatePanel(const PanelDetection& detection, const Mat3& R_WB) {
  if (!ekf_.has_landmark(0)) {
    if (!first_sightings_.Add(ekf_.PanelCandidate(detection, R_WB))) return UpdateResult::kPending;
    first_sightings_.Clear();
    return ekf_.UpdatePanel(detection, R_WB, 0);
  }
  const UpdateResult result = ekf_.UpdatePanel(detection, R_WB, 0);
  if (result != UpdateResult::kRejected) {
    rejected_sightings_.Clear();
    return result;
  }
  if (!reinitialize_ || !rejected_sightings_.Add(ekf_.PanelCandidate(detection, R_WB))) {
    return result;
  }
  rejected_sightings_.Clear();
  return ekf_.ReinitializeLandmark(detection, R_WB, 0);
}

std::optional<ValveEstimate> Navigator::valve(int k) const {
  const std::optional<LandmarkEstimate> panel = ekf_.landmark(0);
  if (!panel) return std::nullopt;
  ValveEstimate v = ComposeValveEstimate(*panel, panel_, k, valve_angles_.angle_rad(k),
                                         valve_angles_.variance_rad2(k));
  v.angle_measured = valve_angles_.measured(k);
  // p_WV - p_WB = p_WP + R(heading) p_PV - p_WB: its Jacobian in (p_WB, p_WP, heading).
  const int o = ekf_.landmark_offset(0);
  const Vec3 p_PV_W = v.X_WV.translation() - panel->p_WP_W;
  Eigen::Matrix<double, 3, 7> J;
  J << -Mat3::Identity(), Mat3::Identity(), Vec3::UnitZ().cross(p_PV_W);
  Eigen::Matrix<double, 7, 7> C;
  const auto& P = ekf_.covariance();
  C.topLeftCorner<3, 3>() = P.block<3, 3>(0, 0);
  C.block<3, 4>(0, 3) = P.block<3, 4>(0, o);
  C.block<4, 3>(3, 0) = P.block<4, 3>(o, 0);
  C.bottomRightCorner<4, 4>() = P.block<4, 4>(o, o);
  v.relative_position_std_m = std::sqrt(std::max(0.0, (J * C * J.transpose()).trace()));
  return v;
}

NavigationEstimate Navigator::estimate() const {
  NavigationEstimate e;
  e.t_s = ekf_.time_s();
  e.p_WB_W = ekf_.p_WB_W();
  e.v_WB_W = ekf_.v_WB_W();
  e.p_WB_std_m = ekf_.cov_p_WB().diagonal().cwiseSqrt();
  e.v_WB_std_m_s = ekf_.cov_v_WB().diagonal().cwiseSqrt();
  if (const std::optional<LandmarkEstimate> panel = ekf_.landmark(0)) {
    e.has_panel = true;
    e.p_WP_W = panel->p_WP_W;
    e.panel_heading_rad = panel->heading_rad;
    e.panel_std = panel->cov.diagonal().cwiseSqrt();
  }
  e.panel_in_view = tracker_.in_view();
  return e;
}

}  // namespace valvesim
