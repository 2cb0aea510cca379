// The committed panel texture is exactly what the generator makes, and it is in register with
// the panel geometry.
#include "vision/panel_template.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "vision/vision_test_support.hpp"

namespace valvesim {
namespace {

TEST(PanelTemplate, CommittedAssetEqualsTheGeneratedOne) {
  const cv::Mat committed = cv::imread(
      (testing::SourceDir() / "assets" / "panel_template.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(committed.empty()) << "assets/panel_template.png is missing";
  const cv::Mat generated = GeneratePanelTemplate(PanelParams{}, committed.cols);
  ASSERT_EQ(committed.size(), generated.size());
  ASSERT_EQ(committed.type(), generated.type());
  EXPECT_EQ(cv::norm(committed, generated, cv::NORM_INF), 0.0)
      << "regenerate it: valvesim template -o assets/panel_template.png";
}

TEST(PanelTemplate, DeterministicAndSizedFromTheFace) {
  const PanelParams p;
  const cv::Mat a = GeneratePanelTemplate(p, 400);
  const cv::Mat b = GeneratePanelTemplate(p, 400);
  EXPECT_EQ(a.cols, 400);
  EXPECT_EQ(a.rows, 250);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_THROW(GeneratePanelTemplate(p, 10), std::invalid_argument);
}

TEST(PanelTemplate, ValveBossesSitAtTheValvePositions) {
  PanelParams p;
  p.valves[3].position_P_m = {0.27, 0.1};  // moved: the texture must follow
  const cv::Mat t = GeneratePanelTemplate(p, 800);
  const double r = ValveBossRadius_m(p);
  for (const ValveParams& v : p.valves) {
    // Plain light steel inside the boss, the black ring just outside it.
    for (double f : {0.0, 0.5, 0.85}) {
      const cv::Point2d px =
          TemplatePixelFromPanelPoint(p, t.size(), v.position_P_m + Eigen::Vector2d(f * r, 0));
      const cv::Vec3b c = t.at<cv::Vec3b>(cvRound(px.y), cvRound(px.x));
      EXPECT_GT(c[0], 150);
      EXPECT_NEAR(c[0], c[2], 12);  // grey, not the yellow paint
    }
    const cv::Point2d ring =
        TemplatePixelFromPanelPoint(p, t.size(), v.position_P_m + Eigen::Vector2d(0, r + 0.019));
    EXPECT_LT(t.at<cv::Vec3b>(cvRound(ring.y), cvRound(ring.x))[1], 80);
  }
}

TEST(PanelTemplate, PixelMappingRoundTrips) {
  const PanelParams p;
  const cv::Size size(800, 500);
  const Eigen::Vector2d xy(0.123, -0.2);
  const Eigen::Vector2d back =
      PanelPointFromTemplatePixel(p, size, TemplatePixelFromPanelPoint(p, size, xy));
  EXPECT_NEAR((back - xy).norm(), 0.0, 1e-12);
  // Pixel (0, 0)'s centre is half a pixel inside the top-left corner.
  const Eigen::Vector2d tl = PanelPointFromTemplatePixel(p, size, {0, 0});
  EXPECT_NEAR(tl.x(), -0.4 + 0.0005, 1e-12);
  EXPECT_NEAR(tl.y(), -0.25 + 0.0005, 1e-12);
}

}  // namespace
}  // namespace valvesim
