#include "vision/panel_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "vision/panel_template.hpp"

namespace valvesim {
namespace {

constexpr int kTemplatePad = 32;  // so ORB's edge threshold keeps features near the face edge
constexpr double kGuidedGridCell_m = 0.04;  // the matcher's grid on the face, for guided search

cv::Ptr<cv::ORB> MakeOrb(int features, const VisionParams& v, int levels) {
  return cv::ORB::create(features, static_cast<float>(v.orb_scale_factor), levels, 31, 0, 2,
                         cv::ORB::HARRIS_SCORE, 31, v.fast_threshold);
}

cv::Mat Gray(const cv::Mat& img) {
  if (img.channels() == 1) return img;
  cv::Mat g;
  cv::cvtColor(img, g, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

/// Homography taking face points (x_P, y_P) in m to pixels, for a pose.
Eigen::Matrix3d FaceHomography(const Mat3& K, const Pose3& X_CP) {
  Eigen::Matrix3d M;
  M.col(0) = X_CP.linear().col(0);
  M.col(1) = X_CP.linear().col(1);
  M.col(2) = X_CP.translation();
  return K * M;
}

struct DetectorTemplate {
  std::vector<Descriptor256> descriptors;
  std::vector<Eigen::Vector2d> xy_P_m;
};

DetectorTemplate BuildTemplate(const CameraParams& camera, const PanelParams& panel,
                               const VisionParams& v, const cv::Mat& template_img) {
  if (template_img.empty()) throw std::invalid_argument("panel template image is empty");
  const cv::Mat g = Gray(template_img);
  const double width_px = camera.fx_px * panel.width_m / v.template_distance_m;
  const double s = width_px / g.cols;
  cv::Mat scaled;
  cv::resize(g, scaled, cv::Size(), s, s, s < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::Mat padded;
  cv::copyMakeBorder(scaled, padded, kTemplatePad, kTemplatePad, kTemplatePad, kTemplatePad,
                     cv::BORDER_CONSTANT, cv::Scalar(70));
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  MakeOrb(v.template_features, v, v.template_levels)
      ->detectAndCompute(padded, cv::noArray(), kps, desc);
  DetectorTemplate t;
  std::vector<Descriptor256> all;
  PackDescriptors(desc, &all);
  for (std::size_t i = 0; i < kps.size(); ++i) {
    const cv::Point2d uv(kps[i].pt.x - kTemplatePad, kps[i].pt.y - kTemplatePad);
    const Eigen::Vector2d xy = PanelPointFromTemplatePixel(panel, scaled.size(), uv);
    if (std::abs(xy.x()) > panel.width_m / 2 || std::abs(xy.y()) > panel.height_m / 2) continue;
    t.descriptors.push_back(all[i]);
    t.xy_P_m.push_back(xy);
  }
  if (t.descriptors.size() < 20) {
    throw std::invalid_argument("panel template has too few ORB features (" +
                                std::to_string(t.descriptors.size()) + ")");
  }
  return t;
}

HammingMatcher MakeMatcher(const CameraParams& c, const PanelParams& p, const VisionParams& v,
                           const cv::Mat& img) {
  DetectorTemplate t = BuildTemplate(c, p, v, img);
  return HammingMatcher(std::move(t.descriptors), std::move(t.xy_P_m), kGuidedGridCell_m);
}

double Cross(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c) {
  return (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
}

}  // namespace

PanelDetector::PanelDetector(const CameraParams& camera, const PanelParams& panel,
                             const VisionParams& vision, const cv::Mat& template_bgr)
    : camera_(camera),
      panel_(panel),
      vision_(vision),
      frame_orb_(MakeOrb(vision.frame_features, vision, vision.frame_levels)),
      tracking_orb_(MakeOrb(vision.frame_features, vision, vision.tracking_levels)),
      matcher_(MakeMatcher(camera, panel, vision, template_bgr)) {
  K_ = (cv::Mat_<double>(3, 3) << camera.fx_px, 0, camera.cx_px, 0, camera.fy_px, camera.cy_px, 0,
        0, 1);
}

std::vector<cv::Point2d> PanelDetector::ProjectFaceCorners(const Pose3& X_CP, double grow) const {
  const double w = panel_.width_m / 2 * (1.0 + grow);
  const double h = panel_.height_m / 2 * (1.0 + grow);
  std::vector<cv::Point2d> out;
  for (const Vec3& p_P : {Vec3(-w, -h, 0), Vec3(w, -h, 0), Vec3(w, h, 0), Vec3(-w, h, 0)}) {
    const Vec3 p_C = X_CP * p_P;
    if (p_C.z() <= 1e-6) return {};
    out.emplace_back(camera_.fx_px * p_C.x() / p_C.z() + camera_.cx_px,
                     camera_.fy_px * p_C.y() / p_C.z() + camera_.cy_px);
  }
  return out;
}

std::optional<PanelDetection> PanelDetector::Detect(const cv::Mat& gray,
                                                    const std::optional<Pose3>& prior_X_CP,
                                                    StageTimer* timer) {
  if (gray.type() != CV_8UC1 || gray.cols != camera_.width_px || gray.rows != camera_.height_px) {
    throw std::invalid_argument("PanelDetector: expected an 8-bit grey " +
                                std::to_string(camera_.width_px) + "x" +
                                std::to_string(camera_.height_px) + " image");
  }
  diag_ = DetectorDiagnostics{};
  if (prior_X_CP) {
    diag_.used_prior = true;
    auto tracked = Attempt(gray, prior_X_CP, timer);
    if (tracked) {
      diag_.tracked = true;
      return tracked;
    }
  }
  return Attempt(gray, std::nullopt, timer);
}

std::optional<PanelDetection> PanelDetector::Attempt(const cv::Mat& gray,
                                                     const std::optional<Pose3>& prior,
                                                     StageTimer* timer) {
  const cv::Rect full(0, 0, gray.cols, gray.rows);
  cv::Rect roi = full;
  if (prior) {
    const std::vector<cv::Point2d> c = ProjectFaceCorners(*prior, vision_.roi_margin);
    if (c.empty()) return std::nullopt;
    std::vector<cv::Point2f> cf(c.begin(), c.end());
    roi = cv::boundingRect(cf) & full;
    if (roi.width < 32 || roi.height < 32) {
      diag_.reason = "predicted panel out of view";
      return std::nullopt;
    }
  }
  diag_.roi = roi;
  ExtractFrameFeatures(gray, roi, prior.has_value());
  if (timer) timer->Lap(VisionStage::kOrb);
  PackDescriptors(descriptors_, &packed_);
  if (prior) {
    const Eigen::Matrix3d Hinv = FaceHomography(camera_.K(), *prior).inverse();
    predicted_.resize(keypoints_.size());
    for (std::size_t i = 0; i < keypoints_.size(); ++i) {
      const Vec3 q = Hinv * Vec3(keypoints_[i].pt.x, keypoints_[i].pt.y, 1.0);
      predicted_[i] = q.z() > 0.0 ? Eigen::Vector2d(q.x() / q.z(), q.y() / q.z())
                                  : Eigen::Vector2d::Constant(std::nan(""));
    }
    // The prior's error shows as a shift in the image (a few px per cm or degree): the search
    // radius is set in pixels and applied on the face at the panel's distance.
    const double radius_m = vision_.guided_radius_px * prior->translation().norm() / camera_.fx_px;
    matcher_.MatchGuided(packed_, predicted_, radius_m, vision_.ratio, vision_.max_hamming,
                         &matches_);
  } else {
    matcher_.MatchAll(packed_, vision_.ratio, vision_.max_hamming, &matches_);
  }
  diag_.matches = static_cast<int>(matches_.size());
  if (timer) timer->Lap(VisionStage::kMatching);
  std::optional<PanelDetection> result;
  cv::Mat H;
  if (diag_.matches < vision_.min_inliers) {
    diag_.reason = "too few matches";
  } else if (FitHomography(&H)) {
    if (PlausibleHomography(H)) {
      result = EstimatePose(H);
    } else {
      diag_.reason = "implausible homography";
    }
  }
  if (timer) timer->Lap(VisionStage::kPose);
  return result;
}

void PanelDetector::ExtractFrameFeatures(const cv::Mat& gray, const cv::Rect& roi, bool tracking) {
  // With a prior the guided search pairs features by position, and the template's own pyramid
  // covers the panel's scale: the frame's full-resolution level is enough (half the cost).
  (tracking ? tracking_orb_ : frame_orb_)->detectAndCompute(gray(roi), cv::noArray(), keypoints_, descriptors_);
  for (auto& k : keypoints_) {
    k.pt.x += static_cast<float>(roi.x);
    k.pt.y += static_cast<float>(roi.y);
  }
  diag_.keypoints = static_cast<int>(keypoints_.size());
}

bool PanelDetector::FitHomography(cv::Mat* H) {
  src_P_.clear();
  dst_px_.clear();
  for (const DescriptorMatch& m : matches_) {
    const Eigen::Vector2d& xy = matcher_.train_xy_P_m(m.train);
    src_P_.emplace_back(static_cast<float>(xy.x()), static_cast<float>(xy.y()));
    dst_px_.push_back(keypoints_[static_cast<std::size_t>(m.query)].pt);
  }
  *H = cv::findHomography(src_P_, dst_px_, cv::RANSAC, vision_.ransac_threshold_px, inlier_mask_,
                          vision_.ransac_iterations, 0.995);
  diag_.inliers = H->empty() ? 0 : cv::countNonZero(inlier_mask_);
  if (diag_.inliers < vision_.min_inliers) {
    diag_.reason = "too few homography inliers";
    return false;
  }
  return true;
}

bool PanelDetector::PlausibleHomography(const cv::Mat& H) const {
  const double w = panel_.width_m / 2;
  const double h = panel_.height_m / 2;
  std::vector<cv::Point2d> q(4);
  const std::array<cv::Point2d, 4> face = {cv::Point2d(-w, -h), cv::Point2d(w, -h),
                                           cv::Point2d(w, h), cv::Point2d(-w, h)};
  for (int i = 0; i < 4; ++i) {
    const cv::Mat p = H * (cv::Mat_<double>(3, 1) << face[i].x, face[i].y, 1.0);
    if (p.at<double>(2) <= 0.0) return false;  // behind the camera
    q[i] = {p.at<double>(0) / p.at<double>(2), p.at<double>(1) / p.at<double>(2)};
  }
  // Convex and not mirrored: every turn has the sign of the face's own (x right, y down).
  for (int i = 0; i < 4; ++i) {
    if (Cross(q[i], q[(i + 1) % 4], q[(i + 2) % 4]) <= 0.0) return false;
  }
  const double area = std::abs(cv::contourArea(std::vector<cv::Point2f>(q.begin(), q.end())));
  const double image_area = double(camera_.width_px) * camera_.height_px;
  if (area < 300.0 || area > 6.0 * image_area) return false;
  for (int i = 0; i < 2; ++i) {  // opposite sides of similar length (bounded perspective)
    const double a = cv::norm(q[i + 1] - q[i]);
    const double b = cv::norm(q[(i + 3) % 4] - q[(i + 2) % 4]);
    if (a < 4.0 || b < 4.0 || a / b > 3.0 || b / a > 3.0) return false;
  }
  // The inliers must spread over the face, not sit in one corner.
  cv::Point2f lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
  for (std::size_t i = 0; i < src_P_.size(); ++i) {
    if (!inlier_mask_[i]) continue;
    lo.x = std::min(lo.x, src_P_[i].x);
    lo.y = std::min(lo.y, src_P_[i].y);
    hi.x = std::max(hi.x, src_P_[i].x);
    hi.y = std::max(hi.y, src_P_[i].y);
  }
  const double spread = double(hi.x - lo.x) * (hi.y - lo.y) / (panel_.width_m * panel_.height_m);
  return spread >= vision_.min_inlier_spread;
}

}  // namespace valvesim
