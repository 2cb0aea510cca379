// GlProjection / GlView / GlModel against the pinhole model: a point's NDC maps to the pixel
// centre that K predicts (rows counted from the top after the read-back flip).
#include "vision/gl_conversions.hpp"

#include <gtest/gtest.h>

namespace valvesim {
namespace {

// Pixel (u, v) from OpenGL's window coordinates of a W point, with v counted from the top.
Eigen::Vector2d GlPixel(const CameraParams& c, const Pose3& X_WC, const Vec3& p_W) {
  const Eigen::Vector4f clip = GlProjection(c) * GlView(X_WC) * p_W.cast<float>().homogeneous();
  const double x_ndc = clip.x() / clip.w();
  const double y_ndc = clip.y() / clip.w();
  // Window coordinates: pixel j's centre is at j + 0.5 (GL), rows bottom-up.
  const double u = (x_ndc + 1.0) * 0.5 * c.width_px - 0.5;
  const double j = (y_ndc + 1.0) * 0.5 * c.height_px - 0.5;
  return {u, c.height_px - 1 - j};
}

TEST(GlConversions, ProjectionMatchesPinholeIntrinsics) {
  CameraParams c;
  c.cx_px = 317.3;  // off-centre, to catch a sign error on the principal point
  c.cy_px = 243.9;
  const Pose3 X_WC = MakePose(RotationFromRpy(0.3, -0.2, 1.1), Vec3(1.0, -2.0, 5.0));
  for (const Vec3& p_C :
       {Vec3(0, 0, 1), Vec3(0.3, -0.2, 2.0), Vec3(-0.5, 0.4, 1.3), Vec3(1.0, 0.7, 4.0)}) {
    const Vec3 p_W = X_WC * p_C;
    const Eigen::Vector2d gl = GlPixel(c, X_WC, p_W);
    EXPECT_NEAR(gl.x(), c.fx_px * p_C.x() / p_C.z() + c.cx_px, 1e-3);
    EXPECT_NEAR(gl.y(), c.fy_px * p_C.y() / p_C.z() + c.cy_px, 1e-3);
  }
}

TEST(GlConversions, DepthWithinClipRangeOnlyBetweenNearAndFar) {
  CameraParams c;
  const Pose3 X_WC = Pose3::Identity();
  auto z_ndc = [&](double z) {
    const Eigen::Vector4f clip =
        GlProjection(c) * GlView(X_WC) * Eigen::Vector4f(0.0f, 0.0f, float(z), 1.0f);
    return clip.z() / clip.w();
  };
  EXPECT_NEAR(z_ndc(c.near_m), -1.0, 1e-4);
  EXPECT_NEAR(z_ndc(c.far_m), 1.0, 1e-4);
  EXPECT_LT(z_ndc(1.0), 1.0);
  EXPECT_GT(z_ndc(1.0), -1.0);
}

TEST(GlConversions, ModelIsThePoseMatrix) {
  const Pose3 X = MakePose(RotationFromRpy(0.1, 0.2, 0.3), Vec3(1, 2, 3));
  EXPECT_TRUE(GlModel(X).isApprox(X.matrix().cast<float>()));
}

}  // namespace
}  // namespace valvesim
