#pragma once
// The one place where valvesim's frames meet OpenGL's. The renderer draws in W; the camera is
// OpenCV's C (x right, y down, z forward) while a GL eye looks down -z with y up, so
// X_GlEye_C = diag(1, -1, -1). The projection is built from the pinhole intrinsics so that the
// image read back (rows flipped to top-down) is exactly what K predicts: pixel (u, v)'s centre
// is the projection of a point with u = fx x/z + cx, v = fy y/z + cy.
#include <Eigen/Core>

#include "core/camera_model.hpp"
#include "core/frames.hpp"

namespace valvesim {

/// Column-major-ready 4x4 GL projection matrix from the camera's intrinsics and clip planes.
Eigen::Matrix4f GlProjection(const CameraParams& camera);

/// GL view matrix (world -> GL eye) for a camera at pose X_WC.
Eigen::Matrix4f GlView(const Pose3& X_WC);

/// GL model matrix for a body at pose X_WM.
Eigen::Matrix4f GlModel(const Pose3& X_WM);

}  // namespace valvesim
