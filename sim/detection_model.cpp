#include "sim/detection_model.hpp"

#include <cmath>

#include "sim/sensors.hpp"

namespace valvesim {
namespace {

// [0, pi): a T-bar handle angle is defined modulo pi.
double WrapHalfTurn(double angle_rad) {
  const double a = std::fmod(angle_rad, kPi);
  return a < 0.0 ? a + kPi : a;
}

}  // namespace

DetectionModel::DetectionModel(const Scenario& s)
    : camera_(s.camera),
      panel_(s.panel),
      params_(s.sensors.detection_model),
      X_BC_(s.camera.X_BC()),
      X_WP_(s.panel.X_WP()),
      rng_(s.seed, "detection_model") {}

Pose3 DetectionModel::TrueX_CP(const Pose3& X_WB) const { return (X_WB * X_BC_).inverse() * X_WP_; }

bool DetectionModel::InImage(const Vec3& p_C) const {
  if (!(p_C.z() > camera_.near_m)) return false;
  const double u = camera_.fx_px * p_C.x() / p_C.z() + camera_.cx_px;
  const double v = camera_.fy_px * p_C.y() / p_C.z() + camera_.cy_px;
  return u >= 0.0 && u < camera_.width_px && v >= 0.0 && v < camera_.height_px;
}

bool DetectionModel::Visible(const Pose3& X_WB) const {
  const Pose3 X_CP = TrueX_CP(X_WB);
  const Vec3 p_CP_C = X_CP.translation();
  const double range = p_CP_C.norm();
  if (!InImage(p_CP_C) || range > params_.max_range_m || range > camera_.far_m) return false;
  // z_P points into the panel: a camera in front of it sees z_P along the view ray.
  const double cos_incidence = X_CP.linear().col(2).dot(p_CP_C) / range;
  return cos_incidence >= std::cos(DegToRad(params_.max_incidence_deg));
}

std::optional<PanelDetection> DetectionModel::Detect(const Pose3& X_WB,
                                                     std::span<const double> valve_angle_rad) {
  PanelDetection d;
  if (!Detect(X_WB, valve_angle_rad, &d)) return std::nullopt;
  return d;
}

bool DetectionModel::Detect(const Pose3& X_WB, std::span<const double> valve_angle_rad,
                            PanelDetection* out) {
  last_was_outlier_ = false;
  // Fixed draws per call, visible or not: dropout, outlier, pose noise (6), outlier (4), valves.
  const bool dropped = rng_.Uniform() < params_.dropout_probability;
  const bool outlier = rng_.Uniform() < params_.outlier_probability;
  const Vec3 dp_C = NormalVec3(rng_, camera_.model_position_noise_m);
  const Vec3 dtheta_C = NormalVec3(rng_, DegToRad(camera_.model_yaw_noise_deg));
  const Vec3 outlier_dir = NormalVec3(rng_, 1.0);
  const double outlier_turn = rng_.Uniform(-1.0, 1.0);
  if (!Visible(X_WB) || dropped) {
    for (std::size_t k = 0; k < valve_angle_rad.size(); ++k) rng_.Normal();
    return false;
  }

  const Pose3 X_CP_true = TrueX_CP(X_WB);
  PanelDetection& d = *out;
  d.inliers = 0;
  d.reprojection_rms_px = 0.0;
  // As a pose estimate errs: the panel turned about its own centre (by dtheta, C axes) and its
  // centre displaced (by dp), so the centre's error is model_position_noise_m however far the
  // panel is. In the detection convention (X_CP_true = exp(dtheta) X_CP + dp', core/
  // detection.hpp) that is dp' = dp + [p_CP]x dtheta: the covariance correlates the two.
  const Mat3 R_undo = RotationFromVector(-dtheta_C);
  d.X_CP = MakePose(R_undo * X_CP_true.linear(), X_CP_true.translation() - dp_C);
  const double var_p = camera_.model_position_noise_m * camera_.model_position_noise_m;
  const double var_theta = std::pow(DegToRad(camera_.model_yaw_noise_deg), 2);
  const Mat3 S = Skew(d.X_CP.translation());
  d.cov_CP.topLeftCorner<3, 3>() = var_p * Mat3::Identity() + var_theta * S * S.transpose();
  d.cov_CP.topRightCorner<3, 3>() = var_theta * S;
  d.cov_CP.bottomLeftCorner<3, 3>() = var_theta * S.transpose();
  d.cov_CP.bottomRightCorner<3, 3>() = var_theta * Mat3::Identity();
  if (outlier) {
    const double norm = outlier_dir.norm();
    const Vec3 dir = norm > 0.0 ? Vec3(outlier_dir / norm) : Vec3::UnitX();
    const double turn = (outlier_turn < 0.0 ? -1.0 : 1.0) * DegToRad(params_.outlier_yaw_deg) *
                        (0.5 + 0.5 * std::abs(outlier_turn));
    d.X_CP = MakePose(Eigen::AngleAxisd(turn, Vec3::UnitY()).toRotationMatrix() * d.X_CP.linear(),
                      d.X_CP.translation() + params_.outlier_offset_m * dir);
    last_was_outlier_ = true;
  }

  const Pose3 X_CW = (X_WB * X_BC_).inverse();
  const std::size_t n = std::min(valve_angle_rad.size(), panel_.valves.size());
  d.valve_angle_rad.assign(panel_.valves.size(), std::nullopt);
  for (std::size_t k = 0; k < valve_angle_rad.size(); ++k) {
    const double noise = rng_.Normal(0.0, DegToRad(params_.valve_angle_noise_deg));
    if (k >= n) continue;
    const double angle = valve_angle_rad[k];
    const Vec3 p_CV_C = X_CW * (X_WP_ * panel_.X_PV(static_cast<int>(k), angle)).translation();
    if (InImage(p_CV_C)) d.valve_angle_rad[k] = WrapHalfTurn(angle + noise);
  }
  return true;
}

}  // namespace valvesim
