// `valvesim detect`: a photographed object (a crop of matplotlib's sample photograph) found in
// a rotated and scaled copy of the photograph, with its homography, corners and the template's
// size; the panel's valve angles only for the panel's texture; reasons naming the failed check;
// --template-size and --set; missing, corrupt and tiny images reported as such, without
// OpenCV's own warnings.
#include "app/detect_command.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "app/commands.hpp"
#include "core/scene.hpp"
#include "scenarios/json_archive.hpp"
#include "scenarios/scenario_io.hpp"
#include "test_support.hpp"
#include "vision/renderer.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

const cv::Rect kCrop(140, 20, 240, 320);  // Grace Hopper's cap and face

struct PhotoFiles {
  std::filesystem::path scene, crop, blank;
  std::array<cv::Point2d, 4> corners_px;  // the crop's outer corners in the scene
};

/// The photograph turned 30 deg and shrunk to 0.9 about its centre (the truth is that affine
/// map), the crop as the template, and the scene with the crop's region painted over.
PhotoFiles WritePhotoFiles(const TempDir& dir) {
  const cv::Mat photo =
      cv::imread((std::filesystem::path(VALVESIM_MPL_SAMPLE_DATA) / "grace_hopper.jpg").string());
  EXPECT_FALSE(photo.empty()) << "matplotlib's sample photograph not found";
  const cv::Mat A = cv::getRotationMatrix2D(cv::Point2f(256, 300), 30.0, 0.9);
  cv::Mat scene, blank = photo.clone();
  cv::warpAffine(photo, scene, A, photo.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::rectangle(blank, kCrop, cv::mean(photo(kCrop)), cv::FILLED);
  PhotoFiles f{dir / "scene.png", dir / "crop.png", dir / "blank.png", {}};
  cv::imwrite(f.scene.string(), scene);
  cv::imwrite(f.crop.string(), photo(kCrop));
  cv::imwrite(f.blank.string(), blank);
  const double x0 = kCrop.x - 0.5, y0 = kCrop.y - 0.5;
  const double x1 = x0 + kCrop.width, y1 = y0 + kCrop.height;
  const std::array<cv::Point2d, 4> c = {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
  for (std::size_t i = 0; i < 4; ++i) {
    f.corners_px[i] = {
        A.at<double>(0, 0) * c[i].x + A.at<double>(0, 1) * c[i].y + A.at<double>(0, 2),
        A.at<double>(1, 0) * c[i].x + A.at<double>(1, 1) * c[i].y + A.at<double>(1, 2)};
  }
  return f;
}

Json Detect(const DetectOptions& o) {
  std::ostringstream out;
  ::testing::internal::CaptureStderr();
  const int rc = DetectCommand(o, out);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(rc, kExitSuccess);
  return Json::parse(out.str());
}

std::string DetectError(const DetectOptions& o) {
  std::ostringstream out;
  ::testing::internal::CaptureStderr();
  std::string what = "no error";
  try {
    DetectCommand(o, out);
  } catch (const UsageError& e) {
    what = e.what();
  } catch (const ScenarioError& e) {
    what = e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "OpenCV or another library spoke";
  EXPECT_EQ(out.str(), "") << "no partial output";
  return what;
}

TEST(DetectCommand, FindsAPhotographedObjectWithItsHomographyAndCorners) {
  TempDir dir;
  const PhotoFiles f = WritePhotoFiles(dir);
  DetectOptions o;
  o.image = f.scene;
  o.template_file = f.crop;
  o.annotated_out = dir / "annotated.png";
  const Json j = Detect(o);
  ASSERT_TRUE(j.at("detected").get<bool>()) << j.dump(2);
  EXPECT_EQ(j.at("reason"), "detected");
  // The panel's width at the crop's aspect ratio (240 x 320 px), not the panel's 0.8 x 0.5 m.
  EXPECT_EQ(j.at("template").at("size_m"), Json::array({0.8, 0.8 * 320 / 240}));
  EXPECT_THAT(j.at("template").at("size_from").get<std::string>(), HasSubstr("aspect ratio"));
  // The corners where they are (the template is 216 x 288 px in the scene): each within 3 % of
  // its size, the worst of the photograph suite (tests/vision/panel_detector_photo_test.cpp,
  // whose median is 0.3 %; here 1.1 % on average).
  const Json& corners = j.at("template_corners_px");
  const Json& H = j.at("H_image_template");
  for (std::size_t i = 0; i < 4; ++i) {
    const cv::Point2d c(corners[i][0].get<double>(), corners[i][1].get<double>());
    EXPECT_LT(cv::norm(c - f.corners_px[i]), 0.03 * 252) << "corner " << i;
  }
  // H maps the template's pixel (u, v) to the image: its corner pixels to the corners.
  const double u = 239.5, v = 319.5;  // the bottom-right corner of the last pixel
  const double w = H[2][0].get<double>() * u + H[2][1].get<double>() * v + H[2][2].get<double>();
  const double x =
      (H[0][0].get<double>() * u + H[0][1].get<double>() * v + H[0][2].get<double>()) / w;
  const double y =
      (H[1][0].get<double>() * u + H[1][1].get<double>() * v + H[1][2].get<double>()) / w;
  EXPECT_NEAR(x, corners[2][0].get<double>(), 1e-6);
  EXPECT_NEAR(y, corners[2][1].get<double>(), 1e-6);
  EXPECT_EQ(H[2][2].get<double>(), 1.0);
  // Not the panel: no valve angles, and the JSON says why.
  EXPECT_FALSE(j.contains("valve_angle_deg"));
  EXPECT_THAT(j.at("valve_angles").get<std::string>(),
              HasSubstr("not measured: the template " + f.crop.string() +
                        " is not the panel's face texture"));
  EXPECT_FALSE(cv::imread(o.annotated_out.string()).empty());
}

TEST(DetectCommand, TheTemplateSizeIsTheUsersAndMustKeepTheAspectRatio) {
  TempDir dir;
  const PhotoFiles f = WritePhotoFiles(dir);
  DetectOptions o;
  o.image = f.scene;
  o.template_file = f.crop;
  o.template_size = "0.24,0.32";
  const Json j = Detect(o);
  EXPECT_EQ(j.at("template").at("size_m"), Json::array({0.24, 0.32}));
  EXPECT_EQ(j.at("template").at("size_from"), "--template-size");
  ASSERT_TRUE(j.at("detected").get<bool>());
  o.template_size = "0.3";  // the width alone: the height from the aspect ratio
  const Json size = Detect(o).at("template").at("size_m");
  EXPECT_EQ(size[0], 0.3);
  EXPECT_NEAR(size[1].get<double>(), 0.4, 1e-12);
  o.template_size = "0.3,0.3";
  EXPECT_THAT(DetectError(o),
              HasSubstr("--template-size 0.3,0.3 m (aspect 1.000) does not match the template " +
                        f.crop.string() + ", 240 x 320 px (aspect 0.750)"));
  o.template_size = "wide";
  EXPECT_EQ(DetectError(o), "--template-size: expected W_m,H_m or W_m (metres, > 0), got 'wide'");
  o.template_size = "0.3,-1";
  EXPECT_THAT(DetectError(o), HasSubstr("expected W_m,H_m or W_m"));
}

TEST(DetectCommand, ANegativeSaysWhichCheckFailedWithItsNumbers) {
  TempDir dir;
  const PhotoFiles f = WritePhotoFiles(dir);
  DetectOptions o;
  o.image = f.blank;
  o.template_file = f.crop;
  const Json j = Detect(o);
  EXPECT_FALSE(j.at("detected").get<bool>());
  const std::string name = j.at("check").at("name");
  EXPECT_NE(name, "detected");
  EXPECT_NE(j.at("reason").get<std::string>(), "");
  if (name == "vision.min_inliers") {
    EXPECT_LT(j.at("check").at("measured").get<double>(), 25.0);
    EXPECT_EQ(j.at("check").at("threshold").get<double>(), 25.0);
  }
  EXPECT_FALSE(j.contains("H_image_template"));
  // --set applies to detect's vision settings: the photograph itself, asking for more
  // inliers than it has, fails on that check with the numbers.
  o.image = f.scene;
  o.overrides = {"vision/min_inliers=2000"};
  const Json k = Detect(o);
  EXPECT_FALSE(k.at("detected").get<bool>());
  EXPECT_EQ(k.at("check").at("name"), "vision.min_inliers");
  EXPECT_EQ(k.at("check").at("threshold"), 2000.0);
  EXPECT_THAT(k.at("reason").get<std::string>(), HasSubstr("< 2000 (vision.min_inliers)"));
}

TEST(DetectCommand, ValveAnglesOnlyForThePanelsTexture) {
  TempDir dir;
  Scenario s;
  s.panel.template_image = (testing::SourceDir() / "assets" / "panel_template.png").string();
  Renderer renderer(s);
  // 1.2 m in front of the panel, a little to the side, the arm folded away.
  const Pose3 X_PC = MakePose(Eigen::AngleAxisd(DegToRad(-10.0), Vec3::UnitY()).toRotationMatrix(),
                              Vec3(0.2, 0.0, -1.2));
  const Pose3 X_WC = s.panel.X_WP() * X_PC;
  SceneState scene;
  scene.X_WB = X_WC * s.camera.X_BC().inverse();
  scene.q_arm = ArmJoints(1.54, -0.1, 0.645, 0.0);
  scene.jaw_gap_m = s.arm.gripper.open_width_m;
  scene.valve_angle_rad = {0.1, 0.5, 1.0, 1.5};
  const auto frame = dir / "frame.png";
  cv::imwrite(frame.string(), renderer.Render(scene));
  DetectOptions o;
  o.image = frame;
  o.camera_file = dir.Write("camera.json", R"({"width_px": 640, "height_px": 480})");
  const Json j = Detect(o);
  ASSERT_TRUE(j.at("detected").get<bool>()) << j.dump(2);
  EXPECT_EQ(j.at("valve_angle_deg").size(), 4u);
  EXPECT_EQ(j.at("valve_angles"), "measured: the template is the panel's face texture, 4 valves");
  const Vec3 p_CP = (X_WC.inverse() * s.panel.X_WP()).translation();
  const Json& p = j.at("p_CP_C_m");
  EXPECT_LT((Vec3(p[0], p[1], p[2]) - p_CP).norm(), 0.02);
  // The same texture on a face of another size: the layout does not apply.
  o.template_size = "1.6,1.0";
  const Json k = Detect(o);
  EXPECT_FALSE(k.contains("valve_angle_deg"));
  EXPECT_THAT(k.at("valve_angles").get<std::string>(),
              HasSubstr("differs from the panel's face 0.8 x 0.5 m"));
}

TEST(DetectCommand, MissingCorruptAndTinyImagesAreReportedAsSuch) {
  TempDir dir;
  const PhotoFiles f = WritePhotoFiles(dir);
  DetectOptions o;
  o.template_file = f.crop;
  o.image = dir / "nowhere.png";
  EXPECT_THAT(DetectError(o),
              HasSubstr("cannot use the image " + o.image.string() + ": file not found"));
  o.image = dir.Write("corrupt.png", "\x89PNG\r\n\x1a\n but not really");
  EXPECT_EQ(DetectError(o),
            "cannot use the image " + o.image.string() + ": not a PNG, JPEG or BMP image");
  o.image = dir / "one.png";
  cv::imwrite(o.image.string(), cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_EQ(DetectError(o), "cannot use the image " + o.image.string() +
                                ": expected an image of at least 16 x 16 px, got 1 x 1");
  o.image = dir / "small.png";
  cv::imwrite(o.image.string(), cv::Mat(32, 40, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_EQ(DetectError(o), "the image " + o.image.string() +
                                " is 40 x 32 px: too small, detect needs at least 64 x 64 px");
  o.image = f.scene;
  o.template_file = dir / "no_template.png";
  EXPECT_THAT(DetectError(o), HasSubstr("cannot use the template " + o.template_file.string() +
                                        ": file not found"));
}

TEST(DetectCommand, SetTakesOnlyVisionAndPanelFields) {
  TempDir dir;
  const PhotoFiles f = WritePhotoFiles(dir);
  DetectOptions o;
  o.image = f.scene;
  o.template_file = f.crop;
  o.overrides = {"camera/fx_px=100"};
  EXPECT_THAT(DetectError(o), HasSubstr("only vision/... and panel/... fields apply to detect"));
  o.overrides = {"vision/min_inliers=2"};
  EXPECT_THAT(DetectError(o), HasSubstr("/vision/min_inliers"));
  o.overrides = {"vision/no_such_field=2"};
  EXPECT_THAT(DetectError(o), HasSubstr("/vision/no_such_field: no such field"));
}

}  // namespace
}  // namespace valvesim
