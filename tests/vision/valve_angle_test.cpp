// Valve angles from rendered frames through the true pose (isolating the Hough stage from the
// detector), perspective, unknowns, and the half-turn helpers.
#include "vision/valve_angle.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "vision/camera_pipeline.hpp"
#include "vision/renderer.hpp"
#include "vision/vision_test_support.hpp"

namespace valvesim {
namespace {

using namespace valvesim::testing;

TEST(HalfTurn, FoldAndDistance) {
  EXPECT_NEAR(FoldHalfTurn(-0.1), kPi - 0.1, 1e-12);
  EXPECT_NEAR(FoldHalfTurn(kPi + 0.2), 0.2, 1e-12);
  EXPECT_NEAR(HalfTurnDistance(0.05, kPi - 0.05), 0.1, 1e-12);
  EXPECT_NEAR(HalfTurnDistance(0.0, kPi / 2), kPi / 2, 1e-12);
}

class ValveAngleTest : public RenderingTest {};

TEST_F(ValveAngleTest, AccurateAtObliqueViewsThroughTheTruePose) {
  const Scenario& s = *scenario_;
  ValveAngleEstimator est(s.camera, s.panel, s.vision);
  Rng rng(21, "valve_angle_test");
  std::vector<double> err_deg;
  int unknown = 0, total = 0;
  for (int i = 0; i < 30; ++i) {
    const Pose3 X_WC = RandomCameraPose(s, rng, 0.8, 2.0, 35.0);
    std::vector<double> angles(s.panel.valves.size());
    for (double& a : angles) a = rng.Uniform(-kPi, kPi);
    const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
    std::vector<std::optional<double>> out;
    est.Estimate(Gray(SceneForCamera(s, X_WC, angles)), X_CP, &out);
    for (std::size_t k = 0; k < angles.size(); ++k) {
      ++total;
      if (!out[k]) {
        ++unknown;
        continue;
      }
      EXPECT_GE(*out[k], 0.0);
      EXPECT_LT(*out[k], kPi);
      err_deg.push_back(RadToDeg(HalfTurnDistance(*out[k], angles[k])));
    }
  }
  std::printf(
      "[ valve angle, true pose ] known %zu/%d, error median %.2f deg, 90th pct %.2f "
      "deg, max %.2f deg\n",
      err_deg.size(), total, Median(err_deg),
      [&] {
        std::vector<double> v = err_deg;
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[v.size() * 9 / 10];
      }(),
      Max(err_deg));
  EXPECT_LE(Median(err_deg), 2.0);
  EXPECT_GE(static_cast<int>(err_deg.size()), total / 2);
}

TEST_F(ValveAngleTest, PerspectiveIsUndone) {
  // A 45 deg bar seen 35 deg off the normal looks far from 45 deg in the image; measured on
  // its plane it is 45 deg.
  const Scenario& s = *scenario_;
  ValveAngleEstimator est(s.camera, s.panel, s.vision);
  const double tilt = DegToRad(35.0);
  const Vec3 p_PC_P(1.2 * std::sin(tilt), 0.0, -1.2 * std::cos(tilt));
  const Vec3 z = (-p_PC_P).normalized();
  Mat3 R;
  R.col(2) = z;
  R.col(0) = Vec3::UnitY().cross(z).normalized();
  R.col(1) = z.cross(R.col(0));
  const Pose3 X_WC = s.panel.X_WP() * MakePose(R, p_PC_P);
  const std::vector<double> angles(4, kPi / 4);
  const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
  std::vector<std::optional<double>> out;
  est.Estimate(Gray(SceneForCamera(s, X_WC, angles)), X_CP, &out);
  int known = 0;
  for (const auto& a : out) {
    if (!a) continue;
    ++known;
    EXPECT_LT(RadToDeg(HalfTurnDistance(*a, kPi / 4)), 3.0);
  }
  EXPECT_GE(known, 2);
}

TEST_F(ValveAngleTest, AValveBehindTheRobotsOwnPartsIsUnknownTheOthersStayMeasured) {
  const Scenario& s = *scenario_;
  ValveAngleEstimator est(s.camera, s.panel, s.vision);
  // Straight in front of the panel, 1.2 m away.
  const Pose3 X_WC = s.panel.X_WP() * MakePose(Mat3::Identity(), Vec3(0.0, 0.0, -1.2));
  const std::vector<double> angles(s.panel.valves.size(), 0.3);
  const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
  const cv::Mat gray = Gray(SceneForCamera(s, X_WC, angles));
  std::vector<std::optional<double>> free, masked;
  est.Estimate(gray, X_CP, &free);
  ASSERT_TRUE(free[1].has_value());
  // A jaw-sized sphere 20 cm in front of valve 1's cross-bar.
  const Eigen::Vector2d c = s.panel.valves[1].position_P_m;
  const Vec3 p_CV = X_CP * Vec3(c.x(), c.y(), -s.panel.stem_length_m);
  const Occluder jaw{p_CV - 0.2 * p_CV.normalized(), 0.03};
  est.Estimate(gray, X_CP, &masked, {jaw});
  EXPECT_FALSE(masked[1].has_value());
  for (std::size_t k = 0; k < masked.size(); ++k) {
    if (k != 1) {
      EXPECT_EQ(masked[k], free[k]) << "valve " << k;
    }
  }
  // Behind the panel, or to the side of every valve, it hides nothing.
  EXPECT_FALSE(est.Occluded(X_CP, 1, {{p_CV + 0.2 * p_CV.normalized(), 0.03}}));
  EXPECT_FALSE(est.Occluded(X_CP, 1, {{p_CV + Vec3(0.0, -0.5, -0.2), 0.03}}));
  EXPECT_TRUE(est.Occluded(X_CP, 1, {jaw}));
}

TEST(ArmOccluders, FollowTheArmFromTheElbowToTheJawsInTheCameraFrame) {
  const Scenario s;
  const ArmJoints q(0.1, 1.1, 0.4, 0.2);
  const std::vector<Occluder> o = ArmOccluders(s.arm, s.camera, q);
  ASSERT_GT(o.size(), 10u);
  const Pose3 X_CB = s.camera.X_BC().inverse();
  const Vec3 p_CE = X_CB * X_BE(s.arm, q).translation();
  double nearest_m = 1e9;
  for (const Occluder& k : o) {
    nearest_m = std::min(nearest_m, (k.p_C_m - p_CE).norm());
    EXPECT_GE(k.radius_m, s.arm.gripper.open_width_m / 2.0);
  }
  EXPECT_LT(nearest_m, 1e-9);  // the tool point itself is covered
  // Consecutive spheres overlap: no gap a bar could be seen through.
  for (std::size_t i = 1; i < o.size(); ++i) {
    EXPECT_LT((o[i].p_C_m - o[i - 1].p_C_m).norm(), o[i].radius_m);
  }
}

TEST_F(ValveAngleTest, UnknownWhenTheValveIsOutOfViewOrAbsent) {
  const Scenario& s = *scenario_;
  ValveAngleEstimator est(s.camera, s.panel, s.vision);
  // Close and off to the left: valve 3 (right) leaves the image.
  const Pose3 X_WC = s.panel.X_WP() * MakePose(Mat3::Identity(), Vec3(-0.25, -0.1, -0.5));
  const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
  EXPECT_TRUE(est.SearchRegion(X_CP, 3).empty());
  const cv::Mat g = Gray(SceneForCamera(s, X_WC, {}));
  EXPECT_FALSE(est.EstimateOne(g, X_CP, 3).has_value());
  // A blank image has no bar anywhere.
  const Pose3 X_CP_far = MakePose(Mat3::Identity(), Vec3(0, 0, 1.2));
  const cv::Mat blank(s.camera.height_px, s.camera.width_px, CV_8U, cv::Scalar(120));
  for (int k = 0; k < 4; ++k) EXPECT_FALSE(est.EstimateOne(blank, X_CP_far, k).has_value());
}

}  // namespace
}  // namespace valvesim
