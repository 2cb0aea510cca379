// The detector's homography checks on exact homographies of known poses: a close view of a
// part of the template and a template whose features cover only part of its face pass; clustered
// inliers, a mirrored or strongly foreshortened quad, corners behind the camera fail, each
// reported with its measured value and threshold.
#include "vision/detector_checks.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/camera_model.hpp"
#include "core/frames.hpp"

namespace valvesim {
namespace {

const Eigen::Vector2d kFace(0.8, 0.5);

/// Face points (x_P, y_P) -> pixels for the camera at X_CP.
Eigen::Matrix3d Homography(const Pose3& X_CP) {
  Eigen::Matrix3d M;
  M << X_CP.linear().col(0), X_CP.linear().col(1), X_CP.translation();
  return CameraParams{}.K() * M;
}

/// Template features on a regular grid over [x0, x1] x [y0, y1] of the face.
std::vector<Eigen::Vector2d> Grid(double x0, double x1, double y0, double y1, int n = 21) {
  std::vector<Eigen::Vector2d> g;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      g.emplace_back(x0 + (x1 - x0) * i / (n - 1), y0 + (y1 - y0) * j / (n - 1));
    }
  }
  return g;
}

struct Inliers {
  std::vector<cv::Point2f> src_P;
  std::vector<unsigned char> mask;
};

/// Every template feature inside [x0, x1] x [y0, y1] (give or take rounding) as an inlier,
/// plus one outlier elsewhere.
Inliers InliersIn(const std::vector<Eigen::Vector2d>& features, double x0, double x1, double y0,
                  double y1) {
  constexpr double e = 1e-9;
  Inliers in;
  for (const Eigen::Vector2d& p : features) {
    if (p.x() < x0 - e || p.x() > x1 + e || p.y() < y0 - e || p.y() > y1 + e) continue;
    in.src_P.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    in.mask.push_back(1);
  }
  in.src_P.emplace_back(0.39f, 0.24f);  // an outlier does not widen the support
  in.mask.push_back(0);
  return in;
}

const cv::Rect kImage(0, 0, 640, 480);

Pose3 FacingAt(double distance_m, const Vec3& offset_C_m = Vec3::Zero()) {
  return MakePose(Mat3::Identity(), Vec3(0, 0, distance_m) + offset_C_m);
}

TEST(DetectorChecks, APanelFullyInViewWithInliersOverItPasses) {
  const auto features = Grid(-0.38, 0.38, -0.23, 0.23);
  const Inliers in = InliersIn(features, -0.3, 0.3, -0.2, 0.2);
  const CheckOutcome o =
      CheckHomography(Homography(FacingAt(1.5)), in.src_P, in.mask, features, kImage, kFace, 0.29);
  EXPECT_EQ(o.check, DetectorCheck::kDetected) << DescribeCheck(o);
}

TEST(DetectorChecks, InliersClusteredOnACornerOfAFullyVisiblePanelFail) {
  const auto features = Grid(-0.4, 0.4, -0.25, 0.25);
  const Inliers in = InliersIn(features, -0.4, -0.2, -0.25, -0.05);  // 0.2 x 0.2 of 0.8 x 0.5
  const CheckOutcome o =
      CheckHomography(Homography(FacingAt(1.5)), in.src_P, in.mask, features, kImage, kFace, 0.29);
  EXPECT_EQ(o.check, DetectorCheck::kInlierSpread);
  EXPECT_NEAR(o.measured, 0.2 * 0.2 / (0.8 * 0.5), 1e-6);
  EXPECT_EQ(o.threshold, 0.29);
  EXPECT_EQ(DescribeCheck(o),
            "implausible homography: the inliers' region covers 10% of the area of the "
            "template's features in view < 29% (vision.min_inlier_spread = 0.29)");
}

TEST(DetectorChecks, ACloseViewOfPartOfTheTemplateIsMeasuredOnThePartInView) {
  // At 0.4 m the image sees about 0.5 x 0.37 m of the face around its centre; inliers over
  // that part: the same inliers would cover a quarter of the whole face's features only.
  const auto features = Grid(-0.4, 0.4, -0.25, 0.25, 41);
  const Inliers in = InliersIn(features, -0.2, 0.2, -0.125, 0.125);
  const CheckOutcome o =
      CheckHomography(Homography(FacingAt(0.4)), in.src_P, in.mask, features, kImage, kFace, 0.29);
  EXPECT_EQ(o.check, DetectorCheck::kDetected) << DescribeCheck(o);
  const CheckOutcome far =
      CheckHomography(Homography(FacingAt(2.0)), in.src_P, in.mask, features, kImage, kFace, 0.29);
  EXPECT_EQ(far.check, DetectorCheck::kInlierSpread);
  EXPECT_NEAR(far.measured, 0.4 * 0.25 / (0.8 * 0.5), 1e-6);
}

TEST(DetectorChecks, ATemplateTexturedOnlyInPartIsMeasuredOnItsFeatures) {
  // A box whose features all sit on a label at its top: inliers over the label pass.
  const auto features = Grid(-0.2, 0.2, -0.25, -0.1);
  const Inliers in = InliersIn(features, -0.2, 0.15, -0.25, -0.12);
  const CheckOutcome o =
      CheckHomography(Homography(FacingAt(1.5)), in.src_P, in.mask, features, kImage, kFace, 0.29);
  EXPECT_EQ(o.check, DetectorCheck::kDetected) << DescribeCheck(o);
}

TEST(DetectorChecks, AMirroredHomographyFails) {
  const auto features = Grid(-0.4, 0.4, -0.25, 0.25);
  const Inliers in = InliersIn(features, -0.3, 0.3, -0.2, 0.2);
  Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
  mirror(0, 0) = -1.0;  // x_P -> -x_P: the template seen in a mirror
  const CheckOutcome o = CheckHomography(Homography(FacingAt(1.5)) * mirror, in.src_P, in.mask,
                                         features, kImage, kFace, 0.29);
  EXPECT_EQ(o.check, DetectorCheck::kSupportShape);
  EXPECT_EQ(CheckName(o.check), std::string("homography.support_convex_unmirrored"));
}

TEST(DetectorChecks, StrongForeshorteningFailsWithTheSideRatio) {
  const auto features = Grid(-0.4, 0.4, -0.25, 0.25);
  const Inliers in = InliersIn(features, -0.4, 0.4, -0.25, 0.25);
  // Seen 80 deg off the normal from 0.6 m: the near side is over 3x the far one.
  const Pose3 X_CP = MakePose(Eigen::AngleAxisd(DegToRad(80.0), Vec3::UnitY()).toRotationMatrix(),
                              Vec3(0, 0, 0.6));
  const CheckOutcome o =
      CheckHomography(Homography(X_CP), in.src_P, in.mask, features, kImage, kFace, 0.29);
  EXPECT_EQ(o.check, DetectorCheck::kSideRatio);
  EXPECT_GT(o.measured, 3.0);
  EXPECT_EQ(o.threshold, 3.0);
}

TEST(DetectorChecks, CornersBehindTheCameraFail) {
  const auto features = Grid(-0.4, 0.4, -0.25, 0.25);
  const Inliers in = InliersIn(features, -0.1, 0.1, -0.1, 0.1);
  // The face turned 70 deg, its centre 0.1 m away: its far edge is behind the camera.
  const Pose3 X_CP = MakePose(Eigen::AngleAxisd(DegToRad(70.0), Vec3::UnitY()).toRotationMatrix(),
                              Vec3(0, 0, 0.1));
  const CheckOutcome o =
      CheckHomography(Homography(X_CP), in.src_P, in.mask, features, kImage, kFace, 0.29);
  EXPECT_EQ(o.check, DetectorCheck::kCornersInFront);
}

TEST(DetectorChecks, ATinySupportFailsWithItsAreaInPixels) {
  const auto features = Grid(-0.4, 0.4, -0.25, 0.25, 401);
  const Inliers in = InliersIn(features, -0.005, 0.005, -0.005, 0.005);
  const CheckOutcome o =
      CheckHomography(Homography(FacingAt(2.0)), in.src_P, in.mask, features, kImage, kFace, 0.0);
  EXPECT_EQ(o.check, DetectorCheck::kSupportArea);
  // Inliers 8 x 10 mm apart at 2 m: 2.1 x 2.6 px.
  EXPECT_NEAR(o.measured, (0.008 * 515.97 / 2.0) * (0.010 * 514.68 / 2.0), 0.01);
  EXPECT_EQ(o.threshold, kMinSupportArea_px2);
}

TEST(DetectorChecks, EveryCheckNamesItsParameterAndGivesAMessageWithItsNumbers) {
  std::set<std::string> names;
  for (int i = 0; i <= static_cast<int>(DetectorCheck::kReprojection); ++i) {
    names.insert(CheckName(static_cast<DetectorCheck>(i)));
  }
  // Distinct, but for the matches and the inliers, both held to vision.min_inliers.
  EXPECT_EQ(names.size(), static_cast<std::size_t>(DetectorCheck::kReprojection));
  EXPECT_STREQ(CheckName(DetectorCheck::kMatches), CheckName(DetectorCheck::kInliers));
  EXPECT_FALSE(names.contains("?"));
  EXPECT_EQ(DescribeCheck({DetectorCheck::kMatches, 12, 25}),
            "too few matches: 12 < 25 (vision.min_inliers)");
  EXPECT_EQ(DescribeCheck({DetectorCheck::kReprojection, 3.1, 2.5}),
            "reprojection error too large: inlier RMS 3.10 px > 2.50 px "
            "(vision.max_reprojection_rms_px)");
  EXPECT_EQ(DescribeCheck({DetectorCheck::kFar, 45.2, 30.0}),
            "pose out of range: 45.20 m from the camera > 30.00 m (camera.far_m)");
  EXPECT_EQ(DescribeCheck({DetectorCheck::kDetected}), "detected");
}

}  // namespace
}  // namespace valvesim
