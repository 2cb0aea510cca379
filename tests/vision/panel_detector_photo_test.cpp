// The detector on a real photograph (matplotlib's sample grace_hopper.jpg, found through
// matplotlib's own API at configure time): a crop of it is the template, and the scene is the
// photograph seen by the default camera (scaled to the image) as a plane at a known pose, so
// every variant's homography, and thus the template's corners in it, is exact. Variants:
// scale 0.25-2 (the template's size in the image relative to the photograph's), rotation up
// to 180 deg, perspective up to 45 deg, blur, JPEG quality 30, noise, and all of them at once;
// negatives: the scene with the template's region blanked out, the part of it below the
// template, other images. Prints the detection rate and the corner error per variant. The
// documented range (README): the template at least half its size in the photograph, about
// 120 px across, up to views closer than the image (part of it outside).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/rng.hpp"
#include "vision/camera_pipeline.hpp"
#include "vision/image_noise.hpp"
#include "vision/vision_test_support.hpp"

namespace valvesim {
namespace {

using namespace valvesim::testing;

std::filesystem::path SampleData() { return VALVESIM_MPL_SAMPLE_DATA; }

// The template: Grace Hopper's cap and face (240 x 320 px of the 512 x 600 photograph).
const cv::Rect kTemplateRect(140, 20, 240, 320);

/// How a variant is made: the photograph as a plane at pose X_CQ in front of the camera (Q at
/// the template's centre, x right, y down, z into the photograph), then image degradations.
struct Variant {
  double scale = 1.0;          // template size in the image / in the photograph
  double rotation_deg = 0.0;   // about the optical axis
  double tilt_deg = 0.0;       // the plane turned about an in-plane axis ...
  double tilt_axis_deg = 0.0;  // ... at this angle from x_Q
  double blur_sigma_px = 0.0;
  double noise_std = 0.0;
  int jpeg_quality = 0;  // 0: no JPEG round trip
};

struct Scene {
  cv::Mat image;
  std::array<cv::Point2d, 4> corners_px;  // the template's outer corners, TL TR BR BL
};

class PhotoDetectionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    photo_ = new cv::Mat(cv::imread((SampleData() / "grace_hopper.jpg").string()));
    ASSERT_FALSE(photo_->empty()) << "matplotlib's sample photograph not found in " << SampleData()
                                  << " (python3-matplotlib)";
    camera_ = new CameraParams(DefaultCameraForImage(photo_->cols, photo_->rows));
    // The template's size: the default of `valvesim detect` for a template that is not the
    // panel, the panel's width at the template's aspect ratio.
    size_m_ = Eigen::Vector2d(0.8, 0.8 * kTemplateRect.height / kTemplateRect.width);
    vision_ = new VisionPipeline(*camera_, size_m_, VisionParams{}, (*photo_)(kTemplateRect));
  }
  static void TearDownTestSuite() {
    delete vision_;
    delete camera_;
    delete photo_;
  }

  /// Homography photograph pixel -> image pixel for a variant; the template's centre lands at
  /// `centre_px`.
  static Eigen::Matrix3d PhotoToImage(const Variant& v, const Eigen::Vector2d& centre_px) {
    const CameraParams& c = *camera_;
    const double depth_m = 1.0 / v.scale;   // at 1 m, the photograph's own size
    const double m_per_px = 1.0 / c.fx_px;  // photograph pixel on the plane
    const Vec3 axis(std::cos(DegToRad(v.tilt_axis_deg)), std::sin(DegToRad(v.tilt_axis_deg)), 0);
    const Mat3 R_CQ =
        Eigen::AngleAxisd(DegToRad(v.rotation_deg), Vec3::UnitZ()).toRotationMatrix() *
        Eigen::AngleAxisd(DegToRad(v.tilt_deg), axis).toRotationMatrix();
    const Vec3 p_CQ((centre_px.x() - c.cx_px) / c.fx_px * depth_m,
                    (centre_px.y() - c.cy_px) / c.fy_px * depth_m, depth_m);
    Eigen::Matrix3d M;
    M << R_CQ.col(0), R_CQ.col(1), p_CQ;
    const Eigen::Vector2d t0(kTemplateRect.x + 0.5 * kTemplateRect.width - 0.5,
                             kTemplateRect.y + 0.5 * kTemplateRect.height - 0.5);
    Eigen::Matrix3d S;  // photograph pixel -> (x_Q, y_Q, 1) in m
    S << m_per_px, 0, -m_per_px * t0.x(), 0, m_per_px, -m_per_px * t0.y(), 0, 0, 1;
    return c.K() * M * S;
  }

  static Scene MakeScene(const cv::Mat& photo, const Variant& v, Rng& rng, std::uint64_t seed) {
    const Eigen::Vector2d centre(camera_->cx_px + rng.Uniform(-0.1, 0.1) * photo.cols,
                                 camera_->cy_px + rng.Uniform(-0.1, 0.1) * photo.rows);
    const Eigen::Matrix3d G = PhotoToImage(v, centre);
    cv::Mat Gcv(3, 3, CV_64F);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) Gcv.at<double>(r, c) = G(r, c);
    }
    Scene s;
    cv::warpPerspective(photo, s.image, Gcv, photo.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                        cv::Scalar(90, 90, 90));
    const cv::Rect& t = kTemplateRect;
    const std::array<Eigen::Vector2d, 4> corners = {
        Eigen::Vector2d(t.x - 0.5, t.y - 0.5), Eigen::Vector2d(t.x + t.width - 0.5, t.y - 0.5),
        Eigen::Vector2d(t.x + t.width - 0.5, t.y + t.height - 0.5),
        Eigen::Vector2d(t.x - 0.5, t.y + t.height - 0.5)};
    for (std::size_t i = 0; i < 4; ++i) {
      const Vec3 q = G * corners[i].homogeneous();
      s.corners_px[i] = {q.x() / q.z(), q.y() / q.z()};
    }
    CameraParams degrade = *camera_;
    degrade.blur_sigma_px = v.blur_sigma_px;
    degrade.image_noise_std = v.noise_std;
    ImageNoise noise(degrade, seed);
    noise.Apply(&s.image);
    if (v.jpeg_quality > 0) {
      std::vector<unsigned char> jpeg;
      cv::imencode(".jpg", s.image, jpeg, {cv::IMWRITE_JPEG_QUALITY, v.jpeg_quality});
      s.image = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    }
    return s;
  }

  /// Mean distance of the detected corners to the true ones, px.
  static double CornerError(const Eigen::Matrix3d& H_image_P, const Scene& s) {
    const double w = size_m_.x() / 2, h = size_m_.y() / 2;
    const std::array<Eigen::Vector2d, 4> face = {Eigen::Vector2d(-w, -h), Eigen::Vector2d(w, -h),
                                                 Eigen::Vector2d(w, h), Eigen::Vector2d(-w, h)};
    double sum = 0.0;
    for (std::size_t i = 0; i < 4; ++i) {
      const Vec3 q = H_image_P * face[i].homogeneous();
      sum += std::hypot(q.x() / q.z() - s.corners_px[i].x, q.y() / q.z() - s.corners_px[i].y);
    }
    return sum / 4.0;
  }

  /// The template's size in the image: the mean length of its four sides, px.
  static double TemplateSize(const Scene& s) {
    double sum = 0.0;
    for (std::size_t i = 0; i < 4; ++i)
      sum += cv::norm(s.corners_px[(i + 1) % 4] - s.corners_px[i]);
    return sum / 4.0;
  }

  inline static cv::Mat* photo_ = nullptr;
  inline static CameraParams* camera_ = nullptr;
  inline static Eigen::Vector2d size_m_;
  inline static VisionPipeline* vision_ = nullptr;
};

struct Family {
  std::string name;
  bool in_range;  // within the documented range (README, detect)
  std::function<Variant(Rng&)> draw;
};

struct FamilyResult {
  int detected = 0, scenes = 0;
  std::vector<double> error_rel;  // corner error / template size
  std::string first_miss;
};

std::vector<Family> Families() {
  std::vector<Family> f;
  for (double s : {0.25, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0}) {
    f.push_back({"scale " + std::to_string(s).substr(0, 4), s >= 0.5,
                 [s](Rng& r) { return Variant{.scale = s, .rotation_deg = r.Uniform(-5, 5)}; }});
  }
  for (double a : {30.0, 60.0, 90.0, 120.0, 150.0, 180.0}) {
    f.push_back({"rotation " + std::to_string(static_cast<int>(a)) + " deg", true,
                 [a](Rng& r) { return Variant{.scale = r.Uniform(0.7, 1.0), .rotation_deg = a}; }});
  }
  for (double t : {15.0, 30.0, 45.0}) {
    f.push_back({"perspective " + std::to_string(static_cast<int>(t)) + " deg", true, [t](Rng& r) {
                   return Variant{.scale = 0.8, .tilt_deg = t, .tilt_axis_deg = r.Uniform(0, 360)};
                 }});
  }
  for (double b : {1.0, 2.0, 3.0}) {
    f.push_back({"blur sigma " + std::to_string(static_cast<int>(b)) + " px", true, [b](Rng& r) {
                   return Variant{.scale = r.Uniform(0.7, 1.2), .blur_sigma_px = b};
                 }});
  }
  f.push_back({"JPEG quality 30", true,
               [](Rng& r) { return Variant{.scale = r.Uniform(0.7, 1.2), .jpeg_quality = 30}; }});
  for (double n : {5.0, 10.0, 20.0}) {
    f.push_back({"noise std " + std::to_string(static_cast<int>(n)), true,
                 [n](Rng& r) { return Variant{.scale = r.Uniform(0.7, 1.2), .noise_std = n}; }});
  }
  f.push_back({"all at once", true, [](Rng& r) {
                 return Variant{.scale = r.Uniform(0.5, 1.5),
                                .rotation_deg = r.Uniform(0, 180),
                                .tilt_deg = r.Uniform(0, 30),
                                .tilt_axis_deg = r.Uniform(0, 360),
                                .blur_sigma_px = 1.0,
                                .noise_std = 5.0,
                                .jpeg_quality = 30};
               }});
  return f;
}

TEST_F(PhotoDetectionTest, FindsThePhotographedTemplateAcrossScaleRotationPerspectiveAndNoise) {
  constexpr int kScenesPerFamily = 6;
  Rng rng(17, "photo_detection_test");
  int in_range_detected = 0, in_range_scenes = 0;
  std::vector<double> in_range_error;
  std::printf("[ photo ] %-22s %9s %22s %22s\n", "variant", "detected", "corner error median",
              "max (% of size)");
  std::uint64_t seed = 1;
  for (const Family& family : Families()) {
    FamilyResult r;
    for (int i = 0; i < kScenesPerFamily; ++i) {
      const Scene s = MakeScene(*photo_, family.draw(rng), rng, seed++);
      ++r.scenes;
      const auto d = vision_->Analyze(s.image, std::nullopt);
      if (!d) {
        if (r.first_miss.empty())
          r.first_miss = DescribeCheck(vision_->detector().diagnostics().outcome);
        continue;
      }
      ++r.detected;
      r.error_rel.push_back(CornerError(vision_->detector().diagnostics().H_image_P, s) /
                            TemplateSize(s));
    }
    char errors[64] = "                     -                      -";
    if (r.detected > 0) {
      std::snprintf(errors, sizeof errors, "%20.2f %% %20.2f %%", 100 * Median(r.error_rel),
                    100 * Max(r.error_rel));
    }
    std::printf("[ photo ] %-22s %6d/%-2d %s%s%s\n", family.name.c_str(), r.detected, r.scenes,
                errors, family.in_range ? "" : "  (outside the documented range)",
                r.first_miss.empty() ? "" : ("  miss: " + r.first_miss).c_str());
    if (!family.in_range) continue;
    in_range_detected += r.detected;
    in_range_scenes += r.scenes;
    in_range_error.insert(in_range_error.end(), r.error_rel.begin(), r.error_rel.end());
  }
  std::printf(
      "[ photo ] documented range: detected %d/%d, corner error median %.2f %% max %.2f %%\n",
      in_range_detected, in_range_scenes, 100 * Median(in_range_error), 100 * Max(in_range_error));
  EXPECT_GE(in_range_detected, 0.95 * in_range_scenes);
  EXPECT_LE(Median(in_range_error), 0.01);
}

TEST_F(PhotoDetectionTest, NoFalseDetectionsWithoutTheTemplate) {
  std::vector<std::pair<std::string, cv::Mat>> negatives;
  cv::Mat blank = photo_->clone();  // the scene without the template's region
  cv::rectangle(blank, kTemplateRect, cv::mean((*photo_)(kTemplateRect)), cv::FILLED);
  negatives.emplace_back("the photograph without the template's region", blank);
  cv::Mat lower;  // the part of the photograph below the template, stretched over the image
  cv::resize((*photo_)(cv::Rect(0, 345, photo_->cols, photo_->rows - 345)), lower, photo_->size());
  negatives.emplace_back("the photograph's lower part", lower);
  for (const char* other : {"Minduka_Present_Blue_Pack.png", "logo2.png"}) {
    const cv::Mat img = cv::imread((SampleData() / other).string());
    ASSERT_FALSE(img.empty()) << other;
    cv::Mat resized;
    cv::resize(img, resized, photo_->size());
    negatives.emplace_back(other, resized);
  }
  cv::Mat panel;
  cv::resize(cv::imread((SourceDir() / "assets" / "panel_template.png").string()), panel,
             photo_->size());
  negatives.emplace_back("the valve panel's texture", panel);
  const std::vector<Variant> variants = {{},
                                         {.rotation_deg = 90},
                                         {.scale = 1.5, .rotation_deg = 20},
                                         {.scale = 0.7, .tilt_deg = 30},
                                         {.noise_std = 10, .jpeg_quality = 30}};
  Rng rng(23, "photo_negatives");
  int scenes = 0, false_detections = 0;
  std::uint64_t seed = 100;
  for (const auto& [name, image] : negatives) {
    int found = 0;
    std::string reasons;
    for (const Variant& v : variants) {
      const Scene s = MakeScene(image, v, rng, seed++);
      ++scenes;
      if (vision_->Analyze(s.image, std::nullopt)) {
        ++found;
        continue;
      }
      const std::string name_of_check = CheckName(vision_->detector().diagnostics().outcome.check);
      if (reasons.find(name_of_check) == std::string::npos) reasons += " " + name_of_check;
    }
    false_detections += found;
    std::printf("[ photo negatives ] %-46s %d/%zu detected; failed checks:%s\n", name.c_str(),
                found, variants.size(), reasons.c_str());
  }
  EXPECT_EQ(scenes, 25);
  EXPECT_EQ(false_detections, 0);
}

}  // namespace
}  // namespace valvesim
