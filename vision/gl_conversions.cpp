#include "vision/gl_conversions.hpp"

namespace valvesim {

Eigen::Matrix4f GlProjection(const CameraParams& c) {
  const double W = c.width_px;
  const double H = c.height_px;
  const double n = c.near_m;
  const double f = c.far_m;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * c.fx_px / W;
  P(0, 2) = 1.0 - 2.0 * (c.cx_px + 0.5) / W;
  P(1, 1) = 2.0 * c.fy_px / H;
  P(1, 2) = 2.0 * (c.cy_px + 0.5) / H - 1.0;
  P(2, 2) = -(f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = -1.0;
  return P.cast<float>();
}

Eigen::Matrix4f GlView(const Pose3& X_WC) {
  Eigen::Matrix4d X_GlC = Eigen::Matrix4d::Identity();
  X_GlC(1, 1) = -1.0;
  X_GlC(2, 2) = -1.0;
  return (X_GlC * X_WC.inverse().matrix()).cast<float>();
}

Eigen::Matrix4f GlModel(const Pose3& X_WM) { return X_WM.matrix().cast<float>(); }

}  // namespace valvesim
