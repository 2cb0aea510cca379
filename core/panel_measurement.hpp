#pragma once
// The panel as the navigation filter sees it (core/ekf_slam.hpp): a vertical plate whose pose is
// its centre and one heading, and a detection turned into the filter's 4-vector measurement
// (p_BP_B, heading of z_P) with the covariance of its error.
#include "core/detection.hpp"
#include "core/frames.hpp"
#include "core/panel_model.hpp"

namespace valvesim {

using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

/// A panel detection turned into the filter's measurement, with the covariance of its error.
struct PanelMeasurement {
  Vec4 z = Vec4::Zero();  // p_BP_B (m), heading of z_P in W (rad)
  Mat4 R = Mat4::Identity();
};

/// Measurement from a detection (X_CP and its cov_CP, core/detection.hpp), the camera mount X_BC
/// and the IMU orientation R_WB. R maps cov_CP (times cov_scale) and an isotropic IMU rotation
/// noise of variance imu_orientation_var_rad2 (0: none) to first order.
PanelMeasurement MakePanelMeasurement(const PanelDetection& detection, const Pose3& X_BC,
                                      const Mat3& R_WB, double imu_orientation_var_rad2,
                                      double cov_scale);
/// Measurement predicted from the vehicle position and a landmark (p_WP_W, heading).
Vec4 PredictPanelMeasurement(const Vec3& p_WB_W, const Vec4& landmark, const Mat3& R_WB);
/// The landmark a measurement implies, given the vehicle position: the inverse of the above.
Vec4 LandmarkFromMeasurement(const Vec3& p_WB_W, const Vec4& z, const Mat3& R_WB);

}  // namespace valvesim
