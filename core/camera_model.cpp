#include "core/camera_model.hpp"

#include <cmath>

namespace valvesim {

Mat3 CameraParams::R_BC() const {
  // Untilted: x_C = y_B, y_C = z_B, z_C = x_B. Tilting down rotates about x_C (= y_B) so that
  // z_C gains a +z_B (downward) component.
  const double t = DegToRad(tilt_down_deg);
  Mat3 R;
  R.col(0) = Vec3(0.0, 1.0, 0.0);
  R.col(1) = Vec3(-std::sin(t), 0.0, std::cos(t));
  R.col(2) = Vec3(std::cos(t), 0.0, std::sin(t));
  return R;
}

Pose3 CameraParams::X_BC() const { return MakePose(R_BC(), mount_position_B_m); }

Mat3 CameraParams::K() const {
  Mat3 K;
  K << fx_px, 0.0, cx_px, 0.0, fy_px, cy_px, 0.0, 0.0, 1.0;
  return K;
}

}  // namespace valvesim
