#pragma once
// A panel observation, from the vision pipeline (vision/) or from the no-camera noise model
// (sim/): the contract between perception and navigation.
#include <optional>
#include <vector>

#include "core/frames.hpp"

namespace valvesim {

using Mat6 = Eigen::Matrix<double, 6, 6>;

struct PanelDetection {
  Pose3 X_CP = Pose3::Identity();  // panel frame P in the camera frame C
  // Covariance of the error (dp_CP_C [m], dtheta_C [rad]): position first, then a small
  // rotation vector, both in C axes, applied as X_CP_true = (exp(dtheta) X_CP) + dp.
  Mat6 cov_CP = Mat6::Identity() * 1e-4;
  int inliers = 0;                   // matched features supporting the pose (0 for the model)
  double reprojection_rms_px = 0.0;  // of the inliers, through the final pose
  // Per panel valve: cross-bar angle from x_P about z_P, in [0, pi) (a T-bar is symmetric),
  // or empty when it could not be measured (occluded, out of view, ambiguous).
  std::vector<std::optional<double>> valve_angle_rad;
};

}  // namespace valvesim
