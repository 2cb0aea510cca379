// The renderer: exact projection through the camera intrinsics, determinism, arm occlusion.
#include "vision/renderer.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vision/vision_test_support.hpp"

namespace valvesim {
namespace {

using namespace valvesim::testing;

class RendererTest : public RenderingTest {
 protected:
  // Camera squarely in front of the panel at `d` m, optical axis through the face centre.
  static Pose3 Frontal(double d) {
    return scenario_->panel.X_WP() * MakePose(Mat3::Identity(), Vec3(0, 0, -d));
  }
};

TEST_F(RendererTest, ImageHasTheCameraSize) {
  const cv::Mat& img = renderer_->Render(SceneForCamera(*scenario_, Frontal(1.2), {}));
  EXPECT_EQ(img.cols, 640);
  EXPECT_EQ(img.rows, 480);
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_NE(renderer_->gl_renderer().find("llvmpipe"), std::string::npos)
      << renderer_->gl_renderer();
}

TEST_F(RendererTest, FaceEdgesAppearWhereTheIntrinsicsPutThem) {
  const Scenario& s = *scenario_;
  for (double d : {1.0, 1.7}) {
    const Pose3 X_WC = Frontal(d);
    cv::Mat gray;
    cv::cvtColor(renderer_->Render(SceneForCamera(s, X_WC, {})), gray, cv::COLOR_BGR2GRAY);
    const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
    // The left and right face edges on the row through y_P = 0.06 (inside the dark frame band,
    // which meets lighter water-lit background): predicted u vs the strongest gradient.
    for (double x_P : {-0.4, 0.4}) {
      const Vec3 q = X_CP * Vec3(x_P, 0.06, 0.0);
      const double u = s.camera.fx_px * q.x() / q.z() + s.camera.cx_px;
      const int v = static_cast<int>(std::lround(s.camera.fy_px * q.y() / q.z() + s.camera.cy_px));
      int best = -1;
      int best_grad = -1;
      for (int c = static_cast<int>(u) - 4; c <= static_cast<int>(u) + 4; ++c) {
        const int g = std::abs(int(gray.at<uchar>(v, c + 1)) - int(gray.at<uchar>(v, c)));
        if (g > best_grad) {
          best_grad = g;
          best = c;
        }
      }
      // The edge lies between pixel centres best and best + 1.
      EXPECT_NEAR(best + 0.5, u, 1.0) << "d " << d << " x_P " << x_P;
    }
  }
}

TEST_F(RendererTest, CrossBarIsDrawnAtItsAngle) {
  const Scenario& s = *scenario_;
  const Pose3 X_WC = Frontal(1.0);
  const std::vector<double> angles = {0.0, kPi / 2, kPi / 4, 0.0};
  const cv::Mat img = renderer_->Render(SceneForCamera(s, X_WC, angles)).clone();
  const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
  for (std::size_t k = 0; k < angles.size(); ++k) {
    const Pose3 X_CV = X_CP * s.panel.X_PV(static_cast<int>(k), angles[k]);
    for (double along : {0.035, -0.035}) {  // on the bar, and 90 deg off it
      for (bool on_bar : {true, false}) {
        const Vec3 p_V = on_bar ? Vec3(along, 0, 0) : Vec3(0, along, 0);
        const Vec3 q = X_CV * p_V;
        const cv::Vec3b c =
            img.at<cv::Vec3b>(cvRound(s.camera.fy_px * q.y() / q.z() + s.camera.cy_px),
                              cvRound(s.camera.fx_px * q.x() / q.z() + s.camera.cx_px));
        const bool red = c[2] > c[1] + 25 && c[2] > c[0] + 25;
        EXPECT_EQ(red, on_bar) << "valve " << k << " along " << along << " on_bar " << on_bar;
      }
    }
  }
}

TEST_F(RendererTest, SameSceneSamePixels) {
  const Scenario& s = *scenario_;
  Rng rng(3, "renderer_test");
  const SceneState scene =
      SceneForCamera(s, RandomCameraPose(s, rng, 0.8, 2.5, 35), {0.3, 1.0, 2.0, 2.5});
  const cv::Mat a = renderer_->Render(scene).clone();
  renderer_->Render(SceneForCamera(s, Frontal(2.0), {}));  // something else in between
  const cv::Mat b = renderer_->Render(scene).clone();
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  Renderer other(s);  // a second context in the same process
  EXPECT_EQ(cv::norm(a, other.Render(scene), cv::NORM_INF), 0.0);
}

TEST_F(RendererTest, ARegionIsDrawnAsTheWholeFrameDrawsIt) {
  const Scenario& s = *scenario_;
  const SceneState scene = SceneForCamera(s, Frontal(1.2), {0.3, 1.1, 2.0, 2.7});
  const cv::Mat whole = renderer_->RenderBgra(scene).clone();
  // Another scene in between, then the region only: inside it the pixels are the whole
  // frame's; outside, the water's clear colour.
  renderer_->RenderBgra(SceneForCamera(s, Frontal(2.0), {}));
  const cv::Rect region(150, 90, 260, 200);
  const cv::Mat part = renderer_->RenderBgra(scene, region).clone();
  EXPECT_EQ(cv::norm(part(region), whole(region), cv::NORM_INF), 0.0);
  const cv::Vec4b water = part.at<cv::Vec4b>(0, 0);
  int outside_not_water = 0, outside = 0;
  for (int v = 0; v < part.rows; ++v) {
    for (int u = 0; u < part.cols; ++u) {
      if (region.contains(cv::Point(u, v))) continue;
      ++outside;
      outside_not_water += part.at<cv::Vec4b>(v, u) != water ? 1 : 0;
    }
  }
  EXPECT_EQ(outside_not_water, 0) << "of " << outside;
  EXPECT_GT(cv::norm(part, whole, cv::NORM_L1), 0.0);  // the panel outside the region is gone
  // Clipped to the image, and a whole render after it is whole again.
  renderer_->RenderBgra(scene, cv::Rect(600, 400, 200, 200));
  EXPECT_EQ(cv::norm(renderer_->RenderBgra(scene), whole, cv::NORM_INF), 0.0);
}

TEST_F(RendererTest, ArmInFrontOccludesThePanel) {
  const Scenario& s = *scenario_;
  const Pose3 X_WC = Frontal(1.0);
  SceneState scene = SceneForCamera(s, X_WC, {});
  const cv::Mat away = renderer_->Render(scene).clone();
  scene.q_arm = ArmJoints(0.0, 1.25, -0.3, 0.0);  // raised into the view
  const cv::Mat raised = renderer_->Render(scene).clone();
  cv::Mat diff;
  cv::absdiff(away, raised, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(diff > 30), 640 * 480 / 20);  // a sizeable part of the view changes
}

}  // namespace
}  // namespace valvesim
