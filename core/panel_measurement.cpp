#include "core/panel_measurement.hpp"

#include <algorithm>
#include <cmath>

namespace valvesim {
namespace {

// d heading / d z for heading = atan2(z.y, z.x): the row (-z.y, z.x, 0) / (z.x^2 + z.y^2).
Eigen::RowVector3d HeadingGradient(const Vec3& z_W) {
  const double rho2 = std::max(z_W.head<2>().squaredNorm(), 1e-12);
  return Eigen::RowVector3d(-z_W.y(), z_W.x(), 0.0) / rho2;
}

}  // namespace

PanelMeasurement MakePanelMeasurement(const PanelDetection& d, const Pose3& X_BC, const Mat3& R_WB,
                                      double imu_var, double cov_scale) {
  const Mat3& R_BC = X_BC.linear();
  const Vec3 p_CP_C = d.X_CP.translation();
  const Vec3 p_BP_B = X_BC * p_CP_C;
  const Mat3 R_WC = R_WB * R_BC;
  const Vec3 z_P_W = R_WC * d.X_CP.linear().col(2);
  PanelMeasurement m;
  m.z << p_BP_B, std::atan2(z_P_W.y(), z_P_W.x());

  // First-order error map from the noise n = (dp_C, dtheta_C, dphi_W) (detection convention
  // X_CP_true = exp(dtheta) X_CP + dp; IMU R_WB_true = exp(dphi) R_WB) to z's error.
  Eigen::Matrix<double, 4, 9> G = Eigen::Matrix<double, 4, 9>::Zero();
  G.block<3, 3>(0, 0) = -R_BC;
  G.block<3, 3>(0, 3) = R_BC * Skew(p_CP_C);
  G.block<3, 3>(0, 6) = Skew(p_BP_B) * R_WB.transpose();
  const Eigen::RowVector3d g = HeadingGradient(z_P_W) * Skew(z_P_W);
  G.block<1, 3>(3, 3) = g * R_WC;
  G.block<1, 3>(3, 6) = g;
  Eigen::Matrix<double, 9, 9> cov_n = Eigen::Matrix<double, 9, 9>::Zero();
  cov_n.topLeftCorner<6, 6>() = cov_scale * d.cov_CP;
  cov_n.bottomRightCorner<3, 3>() = imu_var * Mat3::Identity();
  m.R = G * cov_n * G.transpose();
  m.R = (0.5 * (m.R + m.R.transpose())).eval();
  return m;
}

Vec4 PredictPanelMeasurement(const Vec3& p_WB_W, const Vec4& landmark, const Mat3& R_WB) {
  Vec4 z;
  z << R_WB.transpose() * (landmark.head<3>() - p_WB_W), landmark(3);
  return z;
}

Vec4 LandmarkFromMeasurement(const Vec3& p_WB_W, const Vec4& z, const Mat3& R_WB) {
  Vec4 landmark;
  landmark << p_WB_W + R_WB * z.head<3>(), WrapAngle(z(3));
  return landmark;
}

}  // namespace valvesim
