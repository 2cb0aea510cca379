// The pose stage's least squares (RefinePose) on synthetic correspondences: exact recovery
// without noise, the least-squares optimum with noise, never a worse pose than the start.
#include <gtest/gtest.h>

#include "core/rng.hpp"
#include "vision/panel_detector.hpp"

namespace valvesim {
namespace {

struct Correspondences {
  std::vector<cv::Point3d> p_P_m;
  std::vector<cv::Point2d> uv_px;
};

// n points on a 0.8 m x 0.5 m face, seen from X_CP, with Gaussian pixel noise.
Correspondences Synthetic(const Pose3& X_CP, const CameraParams& c, int n, double sigma_px,
                          Rng* rng) {
  Correspondences k;
  for (int i = 0; i < n; ++i) {
    const Vec3 p_P(rng->Uniform(-0.4, 0.4), rng->Uniform(-0.25, 0.25), 0.0);
    const Vec3 q = X_CP * p_P;
    k.p_P_m.emplace_back(p_P.x(), p_P.y(), p_P.z());
    k.uv_px.emplace_back(c.fx_px * q.x() / q.z() + c.cx_px + sigma_px * rng->Normal(),
                         c.fy_px * q.y() / q.z() + c.cy_px + sigma_px * rng->Normal());
  }
  return k;
}

// Panel 1.2 m ahead, turned 25 deg about y_C and 10 deg about x_C.
Pose3 TruePose() {
  const Mat3 R = (Eigen::AngleAxisd(DegToRad(25.0), Vec3::UnitY()) *
                  Eigen::AngleAxisd(DegToRad(10.0), Vec3::UnitX()))
                     .toRotationMatrix();
  return MakePose(R, Vec3(0.05, -0.03, 1.2));
}

// Off by 3 cm and 2 deg: a rough start, as IPPE on noisy corners may give.
Pose3 RoughStart(const Pose3& X) {
  const Mat3 dR =
      Eigen::AngleAxisd(DegToRad(2.0), Vec3(0.2, 1.0, -0.4).normalized()).toRotationMatrix();
  return MakePose(dR * X.linear(), X.translation() + Vec3(0.02, -0.015, 0.015));
}

double AngleBetween(const Mat3& a, const Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(RefinePoseTest, RecoversTheExactPoseWithoutNoise) {
  const CameraParams c;
  Rng rng(3, "refine_pose_exact");
  const Pose3 X = TruePose();
  const Correspondences k = Synthetic(X, c, 60, 0.0, &rng);
  const Pose3 refined = RefinePose(RoughStart(X), c, k.p_P_m, k.uv_px);
  EXPECT_LT((refined.translation() - X.translation()).norm(), 1e-7);
  EXPECT_LT(AngleBetween(refined.linear(), X.linear()), 1e-7);
  EXPECT_LT(SquaredReprojection(refined, c, k.p_P_m, k.uv_px), 1e-10);
}

TEST(RefinePoseTest, ReachesTheLeastSquaresOptimumWithNoise) {
  const CameraParams c;
  Rng rng(4, "refine_pose_noisy");
  const Pose3 X = TruePose();
  const Correspondences k = Synthetic(X, c, 200, 0.7, &rng);
  const Pose3 refined = RefinePose(RoughStart(X), c, k.p_P_m, k.uv_px);
  const double cost = SquaredReprojection(refined, c, k.p_P_m, k.uv_px);
  // Below the truth's own cost (it fits the noise a little), near the expected
  // sigma^2 (2n - 6), and a few mm / a fraction of a degree from the truth.
  EXPECT_LT(cost, SquaredReprojection(X, c, k.p_P_m, k.uv_px));
  EXPECT_NEAR(cost / (2.0 * 200 - 6), 0.49, 0.1);
  EXPECT_LT((refined.translation() - X.translation()).norm(), 0.003);
  EXPECT_LT(AngleBetween(refined.linear(), X.linear()), DegToRad(0.3));
  // A stationary point: small perturbations in any of the 6 directions cost more.
  for (int i = 0; i < 6; ++i) {
    for (double s : {-1e-4, 1e-4}) {
      Vec3 dp = Vec3::Zero(), dtheta = Vec3::Zero();
      (i < 3 ? dp : dtheta)(i % 3) = s;
      const Pose3 moved =
          MakePose(Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized()).toRotationMatrix() *
                       refined.linear(),
                   refined.translation() + dp);
      EXPECT_GT(SquaredReprojection(moved, c, k.p_P_m, k.uv_px), cost) << "direction " << i;
    }
  }
}

TEST(RefinePoseTest, NeverReturnsAWorsePoseThanTheStart) {
  const CameraParams c;
  Rng rng(5, "refine_pose_never_worse");
  const Pose3 X = TruePose();
  const Correspondences k = Synthetic(X, c, 8, 2.0, &rng);
  for (int iterations : {0, 1, 3, 10}) {
    const Pose3 start = RoughStart(X);
    const Pose3 refined = RefinePose(start, c, k.p_P_m, k.uv_px, iterations);
    EXPECT_LE(SquaredReprojection(refined, c, k.p_P_m, k.uv_px),
              SquaredReprojection(start, c, k.p_P_m, k.uv_px));
  }
  // Zero iterations: the start, unchanged.
  const Pose3 same = RefinePose(RoughStart(X), c, k.p_P_m, k.uv_px, 0);
  EXPECT_TRUE(same.isApprox(RoughStart(X), 0.0));
}

}  // namespace
}  // namespace valvesim
