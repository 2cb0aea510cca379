#include "vision/panel_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "vision/panel_template.hpp"

namespace valvesim {
namespace {

constexpr int kTemplatePad = 32;  // so ORB's edge threshold keeps features near the face edge
constexpr double kGuidedGridCell_m = 0.04;  // the matcher's grid on the face, for guided search
// An acquisition whose template region holds under this share of the frame's keypoints is
// searched again in that region alone: the frame's ORB budget went mostly elsewhere (a
// photographed object in its scene: 35-80 %; the rendered panel on open water: 85-100 %).
constexpr double kRefineBelowKeypointShare = 0.8;
constexpr int kRefineTiles = 3;             // the refining search's ORB, per tile of a 3 x 3 grid
constexpr int kRefineClusteredInliers = 2;  // x vision.min_inliers, to refine a clustered one
// The refined homography must explain this share of the acquisition's inliers (within the
// RANSAC threshold): a search around a wrong pose can pair similar features near it.
constexpr double kMinAgreement = 0.8;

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

DetectorTemplate BuildTemplate(const CameraParams& camera, const Eigen::Vector2d& face_size_m,
                               const VisionParams& v, const cv::Mat& template_img) {
  if (template_img.empty()) throw std::invalid_argument("the template image is empty");
  const cv::Mat g = Gray(template_img);
  const double width_px = camera.fx_px * face_size_m.x() / v.template_distance_m;
  const double s = width_px / g.cols;
  cv::Mat scaled;
  if (std::lround(s * g.cols) >= 1 && std::lround(s * g.rows) >= 1) {
    cv::resize(g, scaled, cv::Size(), s, s, s < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  DetectorTemplate t;
  if (!scaled.empty()) {
    cv::Mat padded;
    cv::copyMakeBorder(scaled, padded, kTemplatePad, kTemplatePad, kTemplatePad, kTemplatePad,
                       cv::BORDER_CONSTANT, cv::Scalar(70));
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
    MakeOrb(v.template_features, v, v.template_levels)
        ->detectAndCompute(padded, cv::noArray(), kps, desc);
    std::vector<Descriptor256> all;
    PackDescriptors(desc, &all);
    const double w = face_size_m.x() / 2, h = face_size_m.y() / 2;
    for (std::size_t i = 0; i < kps.size(); ++i) {
      const cv::Point2d uv(kps[i].pt.x - kTemplatePad, kps[i].pt.y - kTemplatePad);
      const Eigen::Vector2d xy = FacePointFromTemplatePixel(face_size_m, scaled.size(), uv);
      if (std::abs(xy.x()) > w || std::abs(xy.y()) > h) continue;
      t.descriptors.push_back(all[i]);
      t.xy_P_m.push_back(xy);
    }
  }
  if (t.descriptors.size() < 20) {
    char what[320];
    std::snprintf(what, sizeof what,
                  "the template has too few ORB features: %zu (20 needed) once resampled to %d x "
                  "%d px, its apparent size %.3f m wide at vision.template_distance_m = %.2f m "
                  "with this camera (fx %.1f px); a larger image or template, or a closer "
                  "template_distance_m, gives more",
                  t.descriptors.size(), scaled.cols, scaled.rows, face_size_m.x(),
                  v.template_distance_m, camera.fx_px);
    throw std::invalid_argument(what);
  }
  return t;
}

HammingMatcher MakeMatcher(const CameraParams& c, const Eigen::Vector2d& face_size_m,
                           const VisionParams& v, const cv::Mat& img) {
  DetectorTemplate t = BuildTemplate(c, face_size_m, v, img);
  return HammingMatcher(std::move(t.descriptors), std::move(t.xy_P_m), kGuidedGridCell_m);
}

Eigen::Matrix3d ToEigen(const cv::Mat& H) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = H.at<double>(r, c);
  }
  return M;
}

}  // namespace

PanelDetector::PanelDetector(const CameraParams& camera, const Eigen::Vector2d& face_size_m,
                             const VisionParams& vision, const cv::Mat& template_bgr)
    : camera_(camera),
      face_size_m_(face_size_m),
      vision_(vision),
      frame_orb_(MakeOrb(vision.frame_features, vision, vision.frame_levels)),
      tracking_orb_(MakeOrb(vision.frame_features, vision, vision.tracking_levels)),
      refine_orb_(MakeOrb(std::max(1, vision.frame_features / (kRefineTiles * kRefineTiles)),
                          vision, vision.frame_levels)),
      matcher_(MakeMatcher(camera, face_size_m, vision, template_bgr)) {
  K_ = (cv::Mat_<double>(3, 3) << camera.fx_px, 0, camera.cx_px, 0, camera.fy_px, camera.cy_px, 0,
        0, 1);
}

PanelDetector::PanelDetector(const CameraParams& camera, const PanelParams& panel,
                             const VisionParams& vision, const cv::Mat& template_bgr)
    : PanelDetector(camera, Eigen::Vector2d(panel.width_m, panel.height_m), vision, template_bgr) {}

std::vector<cv::Point2d> PanelDetector::ProjectFaceCorners(const Pose3& X_CP, double grow) const {
  const double w = face_size_m_.x() / 2 * (1.0 + grow);
  const double h = face_size_m_.y() / 2 * (1.0 + grow);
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
    auto tracked = Attempt(gray, prior_X_CP, Search::kTrack, timer);
    if (tracked) {
      diag_.tracked = true;
      return tracked;
    }
  }
  std::optional<PanelDetection> found = Attempt(gray, std::nullopt, Search::kAcquire, timer);
  if (!search_around_) return found;
  // The acquisition's inliers clustered on part of the template, or the frame's features went
  // mostly elsewhere: search again around the pose it gave, with ORB in that region only.
  const DetectorDiagnostics first = diag_;
  const Pose3 around = *search_around_;
  KeepAcquisitionInliers();
  std::optional<PanelDetection> refined = Attempt(gray, around, Search::kRefine, timer);
  const double agree = refined ? AgreementWithAcquisition(diag_.H_image_P) : 0.0;
  if (refined && agree >= kMinAgreement && (!found || diag_.inlier_spread >= first.inlier_spread)) {
    diag_.refined = true;
    return refined;
  }
  diag_ = first;  // the acquisition's result and reason stand
  return found;
}

void PanelDetector::KeepAcquisitionInliers() {
  acquired_P_.clear();
  acquired_px_.clear();
  for (std::size_t i = 0; i < src_P_.size(); ++i) {
    if (!inlier_mask_[i]) continue;
    acquired_P_.push_back(src_P_[i]);
    acquired_px_.push_back(dst_px_[i]);
  }
}

double PanelDetector::AgreementWithAcquisition(const Eigen::Matrix3d& H_image_P) const {
  const double t2 = vision_.ransac_threshold_px * vision_.ransac_threshold_px;
  int agree = 0;
  for (std::size_t i = 0; i < acquired_P_.size(); ++i) {
    const Vec3 q = H_image_P * Vec3(acquired_P_[i].x, acquired_P_[i].y, 1.0);
    if (q.z() <= 0.0) continue;
    const double du = q.x() / q.z() - acquired_px_[i].x, dv = q.y() / q.z() - acquired_px_[i].y;
    agree += du * du + dv * dv <= t2 ? 1 : 0;
  }
  return acquired_P_.empty() ? 0.0 : static_cast<double>(agree) / acquired_P_.size();
}

cv::Rect PanelDetector::PredictedRegion(const Pose3& prior) const {
  const std::vector<cv::Point2d> c = ProjectFaceCorners(prior, vision_.roi_margin);
  if (c.empty()) return {};
  std::vector<cv::Point2f> cf(c.begin(), c.end());
  return cv::boundingRect(cf) & cv::Rect(0, 0, camera_.width_px, camera_.height_px);
}

std::optional<cv::Rect> PanelDetector::TrackingRegion(const Pose3& prior_X_CP) const {
  const cv::Rect r = PredictedRegion(prior_X_CP);
  if (r.width < kMinPredictedSide_px || r.height < kMinPredictedSide_px) return std::nullopt;
  return r;
}

std::optional<PanelDetection> PanelDetector::Attempt(const cv::Mat& gray,
                                                     const std::optional<Pose3>& prior,
                                                     Search search, StageTimer* timer) {
  search_around_.reset();
  cv::Rect roi(0, 0, gray.cols, gray.rows);
  if (prior) {
    const cv::Rect predicted = PredictedRegion(*prior);
    if (predicted.empty())
      return Reject(DetectorCheck::kPredictedInView, 0.0, kMinPredictedSide_px);
    if (predicted.width < kMinPredictedSide_px || predicted.height < kMinPredictedSide_px) {
      return Reject(DetectorCheck::kPredictedInView, std::min(predicted.width, predicted.height),
                    kMinPredictedSide_px);
    }
    roi = predicted;
  }
  diag_.roi = roi;
  ExtractFrameFeatures(gray, roi, search);
  if (timer) timer->Lap(VisionStage::kOrb);
  MatchFrameFeatures(prior);
  if (timer) timer->Lap(VisionStage::kMatching);
  std::optional<PanelDetection> result = FitAndVerify(roi, search);
  if (timer) timer->Lap(VisionStage::kPose);
  return result;
}

void PanelDetector::MatchFrameFeatures(const std::optional<Pose3>& prior) {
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
}

std::optional<PanelDetection> PanelDetector::FitAndVerify(const cv::Rect& roi, Search search) {
  if (diag_.matches < vision_.min_inliers) {
    return Reject(DetectorCheck::kMatches, diag_.matches, vision_.min_inliers);
  }
  cv::Mat H;
  if (!FitHomography(&H)) return std::nullopt;
  const Eigen::Matrix3d H_image_P = ToEigen(H);
  diag_.outcome = CheckHomography(H_image_P, src_P_, inlier_mask_, matcher_.train_xy_P_m(), roi,
                                  face_size_m_, vision_.min_inlier_spread, &diag_.inlier_spread);
  const CheckOutcome checks = diag_.outcome;
  const bool clustered = checks.check == DetectorCheck::kInlierSpread;
  if (!checks.passed() && !(clustered && search == Search::kAcquire)) return std::nullopt;
  std::optional<PanelDetection> d = EstimatePose(H);
  // Refine a clustered acquisition only on strong evidence: a few dozen clustered inliers are
  // as likely a coincidence (repeated texture, the robot's own parts), and a search around a
  // wrong pose pairs similar features near it.
  const bool strong = diag_.inliers >= kRefineClusteredInliers * vision_.min_inliers;
  if (search == Search::kAcquire && d &&
      (clustered ? strong : KeypointShare(H_image_P) < kRefineBelowKeypointShare)) {
    search_around_ = d->X_CP;
  }
  if (clustered) return Reject(checks.check, checks.measured, checks.threshold);
  if (d) diag_.H_image_P = H_image_P;
  return d;
}

double PanelDetector::KeypointShare(const Eigen::Matrix3d& H_image_P) const {
  const Eigen::Matrix3d H_P_image = H_image_P.inverse();
  const double w = face_size_m_.x() / 2, h = face_size_m_.y() / 2;
  int on_face = 0;
  for (const cv::KeyPoint& k : keypoints_) {
    const Vec3 q = H_P_image * Vec3(k.pt.x, k.pt.y, 1.0);
    if (q.z() > 0.0 && std::abs(q.x()) < w * q.z() && std::abs(q.y()) < h * q.z()) ++on_face;
  }
  return keypoints_.empty() ? 1.0 : static_cast<double>(on_face) / keypoints_.size();
}

std::optional<PanelDetection> PanelDetector::Reject(DetectorCheck check, double measured,
                                                    double threshold) {
  diag_.outcome = {check, measured, threshold};
  return std::nullopt;
}

void PanelDetector::ExtractFrameFeatures(const cv::Mat& gray, const cv::Rect& roi, Search search) {
  if (search == Search::kRefine) return ExtractTiledFeatures(gray, roi);
  // With a prior the guided search pairs features by position, and the template's own pyramid
  // covers the panel's scale: the frame's full-resolution level is enough (half the cost).
  (search == Search::kTrack ? tracking_orb_ : frame_orb_)
      ->detectAndCompute(gray(roi), cv::noArray(), keypoints_, descriptors_);
  for (auto& k : keypoints_) {
    k.pt.x += static_cast<float>(roi.x);
    k.pt.y += static_cast<float>(roi.y);
  }
  diag_.keypoints = static_cast<int>(keypoints_.size());
}

void PanelDetector::ExtractTiledFeatures(const cv::Mat& gray, const cv::Rect& roi) {
  // ORB keeps the strongest corners, which crowd onto the most textured part of an object:
  // an equal share per tile of the region spreads them over all of it. Each tile is searched
  // with a margin (ORB's edge at the coarsest level) and keeps the keypoints of its own core.
  const int margin = static_cast<int>(
      std::ceil(31.0 * std::pow(vision_.orb_scale_factor, vision_.frame_levels - 1)));
  const cv::Rect full(0, 0, gray.cols, gray.rows);
  keypoints_.clear();
  cv::Mat rows;
  std::vector<cv::KeyPoint> tile_kps;
  cv::Mat tile_desc;
  for (int ty = 0; ty < kRefineTiles; ++ty) {
    for (int tx = 0; tx < kRefineTiles; ++tx) {
      const int x0 = roi.x + roi.width * tx / kRefineTiles;
      const int x1 = roi.x + roi.width * (tx + 1) / kRefineTiles;
      const int y0 = roi.y + roi.height * ty / kRefineTiles;
      const int y1 = roi.y + roi.height * (ty + 1) / kRefineTiles;
      const cv::Rect core(x0, y0, x1 - x0, y1 - y0);
      const cv::Rect search(
          cv::Rect(x0 - margin, y0 - margin, core.width + 2 * margin, core.height + 2 * margin) &
          full);
      refine_orb_->detectAndCompute(gray(search), cv::noArray(), tile_kps, tile_desc);
      for (std::size_t i = 0; i < tile_kps.size(); ++i) {
        cv::KeyPoint k = tile_kps[i];
        k.pt.x += static_cast<float>(search.x);
        k.pt.y += static_cast<float>(search.y);
        if (!core.contains(cv::Point(static_cast<int>(k.pt.x), static_cast<int>(k.pt.y)))) continue;
        keypoints_.push_back(k);
        rows.push_back(tile_desc.row(static_cast<int>(i)));
      }
    }
  }
  descriptors_ = rows;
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
    Reject(DetectorCheck::kInliers, diag_.inliers, vision_.min_inliers);
    return false;
  }
  return true;
}

}  // namespace valvesim
