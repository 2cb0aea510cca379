#pragma once
// Finds the valve panel, or any planar object a template image shows, in a grey image and
// estimates its pose X_CP (paper, Sec. III-C). The template covers a face of face_size_m
// (width, height; the panel's face for the panel) centred on the origin of P, x right, y down,
// z into it (vision/panel_template.hpp gives the pixel <-> face mapping).
//   1. ORB on the template once (resampled to the face's size at template_distance_m, its
//      pyramid covering the farther views), ORB on the frame (in the region where the face
//      is predicted when a prior X_CP is given, else the whole frame);
//   2. Hamming matching with a ratio test (with a prior: only against template features near
//      the predicted position, "guided"); if tracking fails, a full-frame acquisition follows;
//   3. RANSAC homography face -> image; at least min_inliers; plausibility checks on the
//      template's own feature layout (vision/detector_checks.hpp: the inliers' region maps to
//      a sane quad and spreads over the template's features in view), so that a close view
//      of a part of the template is accepted when its homography is consistent; when the
//      inliers of a full-frame search cluster on part of the template (the frame's strongest
//      features sit on its most textured part), the search is repeated around the pose that
//      homography gives, as tracking does, and that result is taken if it passes; so is an
//      acquisition whose template region holds few of the frame's features (its ORB budget
//      went elsewhere in the scene), the refined result taken if it spreads as well;
//   4. planar PnP (IPPE) on the corners projected by the homography, then Gauss-Newton
//      refinement on all inliers with the known face geometry -> X_CP; checks: in front of the
//      camera, face towards it, inlier RMS <= max_reprojection_rms_px.
// A frame without a credible detection gives std::nullopt, never a guess; diagnostics() says
// which check decided, with the value it measured and the threshold.
//
// Covariance (PanelDetection::cov_CP, error (dp_CP_C, dtheta_C)): Gauss-Newton at the final
// pose, cov = k s^2 (J^T J)^-1, with J the 2N x 6 Jacobian of the inlier reprojections with
// respect to (dp, dtheta), s^2 = max(sum r^2 / (2N - 6), pixel_sigma_floor_px^2) and
// k = covariance_inflation, which accounts for feature errors being correlated (shared
// pyramid level, blur) rather than independent as the formula assumes.
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <optional>
#include <vector>

#include "core/camera_model.hpp"
#include "core/detection.hpp"
#include "core/panel_model.hpp"
#include "core/vision_model.hpp"
#include "vision/detector_checks.hpp"
#include "vision/hamming_matcher.hpp"
#include "vision/stage_timer.hpp"

namespace valvesim {

/// What happened in the last Detect call, for logs, tests and tuning.
struct DetectorDiagnostics {
  bool used_prior = false;     // tracking attempted
  bool tracked = false;        // the result came from the tracking attempt
  bool refined = false;        // found by a search around an acquisition's pose (below)
  cv::Rect roi;                // where ORB ran in the last attempt
  int keypoints = 0;           // frame keypoints in the last attempt
  int matches = 0;             // after the ratio test
  int inliers = 0;             // RANSAC inliers (0 if not reached)
  double inlier_spread = 0.0;  // CheckHomography's spread (0 if not reached)
  CheckOutcome outcome;        // the check that decided the last attempt (DescribeCheck)
  // When detected: the RANSAC homography (refined on its inliers) from face points
  // (x_P, y_P, 1) in m to image pixels (pixel centres at integers).
  Eigen::Matrix3d H_image_P = Eigen::Matrix3d::Zero();
};

class PanelDetector {
 public:
  /// `template_bgr` (BGR or grey, any size) covers a planar face of `face_size_m` (width,
  /// height, m) as in the header comment. Throws std::invalid_argument if the template is
  /// empty, or has too few features once resampled (the message gives its size and count).
  PanelDetector(const CameraParams& camera, const Eigen::Vector2d& face_size_m,
                const VisionParams& vision, const cv::Mat& template_bgr);
  /// The panel's face texture (vision/panel_template.hpp): face_size_m = the panel's face.
  PanelDetector(const CameraParams& camera, const PanelParams& panel, const VisionParams& vision,
                const cv::Mat& template_bgr);

  /// `gray`: 8UC1, camera.height_px x camera.width_px (throws std::invalid_argument if not).
  /// `prior_X_CP`: predicted pose for tracking, or nullopt. Valve angles are not filled here
  /// (see ValveAngleEstimator). `timer` may be null.
  std::optional<PanelDetection> Detect(const cv::Mat& gray, const std::optional<Pose3>& prior_X_CP,
                                       StageTimer* timer = nullptr);

  const DetectorDiagnostics& diagnostics() const { return diag_; }
  int template_features() const { return static_cast<int>(matcher_.size()); }
  const Eigen::Vector2d& face_size_m() const { return face_size_m_; }
  /// Image positions (px) of the face corners (top-left, top-right, bottom-right,
  /// bottom-left as seen from the front) for a pose; for ROIs and drawing.
  std::vector<cv::Point2d> ProjectFaceCorners(const Pose3& X_CP, double grow = 0.0) const;
  /// The region a tracking attempt on `prior_X_CP` reads: the predicted face grown by
  /// vision.roi_margin, clipped to the image; empty when the prediction is out of view or too
  /// small to track. Detect on a prior reads nothing outside it until it falls back to a
  /// whole-frame search (diagnostics().tracked false).
  std::optional<cv::Rect> TrackingRegion(const Pose3& prior_X_CP) const;

 private:
  enum class Search {
    kAcquire,  // the whole frame, ORB with vision.frame_levels
    kTrack,    // around a prior, guided matching, ORB with vision.tracking_levels
    kRefine,   // around an acquisition's pose, guided matching, ORB with vision.frame_levels
  };
  /// One search; an acquisition sets search_around_ when a refining search should follow.
  // The predicted face grown by vision.roi_margin, clipped to the image (empty: out of view).
  cv::Rect PredictedRegion(const Pose3& prior) const;
  std::optional<PanelDetection> Attempt(const cv::Mat& gray, const std::optional<Pose3>& prior,
                                        Search search, StageTimer* timer);
  void ExtractFrameFeatures(const cv::Mat& gray, const cv::Rect& roi, Search search);
  void ExtractTiledFeatures(const cv::Mat& gray, const cv::Rect& roi);
  void MatchFrameFeatures(const std::optional<Pose3>& prior);
  std::optional<PanelDetection> FitAndVerify(const cv::Rect& roi, Search search);
  bool FitHomography(cv::Mat* H);
  /// Share of the frame's keypoints that H_image_P puts on the face.
  double KeypointShare(const Eigen::Matrix3d& H_image_P) const;
  void KeepAcquisitionInliers();
  /// Share of the kept acquisition inliers that H_image_P maps within the RANSAC threshold.
  double AgreementWithAcquisition(const Eigen::Matrix3d& H_image_P) const;
  std::optional<PanelDetection> EstimatePose(const cv::Mat& H);
  std::optional<PanelDetection> Reject(DetectorCheck check, double measured = std::nan(""),
                                       double threshold = std::nan(""));

  CameraParams camera_;
  Eigen::Vector2d face_size_m_;
  VisionParams vision_;
  cv::Mat K_;
  cv::Ptr<cv::ORB> frame_orb_;     // acquisition: vision.frame_levels
  cv::Ptr<cv::ORB> tracking_orb_;  // tracking: vision.tracking_levels
  cv::Ptr<cv::ORB> refine_orb_;    // refining: per tile, vision.frame_levels
  HammingMatcher matcher_;
  // Per-frame buffers, reused.
  std::vector<cv::KeyPoint> keypoints_;
  cv::Mat descriptors_;
  std::vector<Descriptor256> packed_;
  std::vector<Eigen::Vector2d> predicted_;
  std::vector<DescriptorMatch> matches_;
  std::vector<cv::Point2f> src_P_, dst_px_;
  std::vector<cv::Point2f> acquired_P_, acquired_px_;  // an acquisition's inliers, to refine
  std::vector<unsigned char> inlier_mask_;
  std::vector<cv::Point3d> object_;
  std::vector<cv::Point2d> image_;
  DetectorDiagnostics diag_;
  std::optional<Pose3> search_around_;  // set by an acquisition to be refined
};

/// Sum of squared reprojection residuals (px^2) of the face points p_P_m against uv_px at X_CP.
double SquaredReprojection(const Pose3& X_CP, const CameraParams& camera,
                           const std::vector<cv::Point3d>& p_P_m,
                           const std::vector<cv::Point2d>& uv_px);

/// Least-squares pose from X_CP0 (e.g. IPPE's): Gauss-Newton on the reprojection residuals of
/// all correspondences, with the perturbation of PoseCovariance (q = exp(dtheta) R p + t + dp);
/// a step that does not lower the cost is halved (at most 5 times) and the search stops after
/// max_iterations or a step below 1e-10 (m, rad). Requires >= 4 points; never returns a pose
/// with a larger cost than X_CP0.
Pose3 RefinePose(const Pose3& X_CP0, const CameraParams& camera,
                 const std::vector<cv::Point3d>& p_P_m, const std::vector<cv::Point2d>& uv_px,
                 int max_iterations = 10);

/// 6x6 covariance of (dp_CP_C, dtheta_C) from inlier correspondences at pose X_CP, as in the
/// header comment: k * max(s^2, floor^2) * (J^T J)^-1. Also returns the RMS residual in px.
/// Requires >= 4 points.
Mat6 PoseCovariance(const Pose3& X_CP, const CameraParams& camera,
                    const std::vector<cv::Point3d>& p_P_m, const std::vector<cv::Point2d>& uv_px,
                    double sigma_floor_px, double inflation, double* rms_px);

}  // namespace valvesim
