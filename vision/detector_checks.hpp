#pragma once
// The checks a panel (or any planar template) detection must pass, and which one decided a
// frame: PanelDetector records the first failed check with the value it measured and the
// threshold it compared against (no strings on the per-frame path); DescribeCheck turns that
// into the sentence logs and `valvesim detect` print, e.g.
//   "implausible homography: the inliers hold 12% of the template's features in view < 25%
//    (vision.min_inlier_spread = 0.25)".
//
// The homography checks (CheckHomography) are expressed on the template's own feature layout,
// not on its whole face, so that a close view showing part of the template, or an object whose
// features sit on its most textured part, passes when its homography is consistent:
//   - support: the bounding box, on the template (frame P, m), of the RANSAC inliers;
//   - spread: the support's area over that of the bounding box of the template's features
//     the homography maps into the searched region (the part of the template in view, where
//     it has features), at least vision.min_inlier_spread; for the panel fully in view, whose
//     features span 87 % of its face, the default 0.29 is the quarter of the face it was;
//   - shape: the support maps in front of the camera to a convex, unmirrored quad of at least
//     kMinSupportArea_px2 whose opposite sides differ at most kMaxSideRatio:1 (bounded
//     perspective); the template's corners map in front of the camera (they are reported).
#include <Eigen/Core>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace valvesim {

enum class DetectorCheck : int {
  kNotRun = 0,
  kDetected,
  kPredictedInView,  // tracking: the predicted template box in the image, min side px
  kMatches,          // matches after the ratio test >= vision.min_inliers
  kInliers,          // RANSAC inliers >= vision.min_inliers
  kCornersInFront,   // every template corner maps in front of the camera
  kSupportInFront,   // the inliers' support maps in front of the camera
  kSupportShape,     // ... to a convex, unmirrored quad
  kSupportArea,      // ... of at least kMinSupportArea_px2
  kSideRatio,        // ... whose opposite sides differ at most kMaxSideRatio:1
  kInlierSpread,     // vision.min_inlier_spread, see the header comment
  kPnp,              // IPPE found a pose
  kNear,             // camera.near_m <= distance along the optical axis
  kFar,              // distance <= camera.far_m
  kFacing,           // the face's normal points towards the camera (angle to the line of sight)
  kReprojection,     // inlier RMS <= vision.max_reprojection_rms_px
};

/// A check's verdict: which check, what it measured and the threshold (NaN where a check has
/// no number, e.g. "PnP failed").
struct CheckOutcome {
  DetectorCheck check = DetectorCheck::kNotRun;
  double measured = std::numeric_limits<double>::quiet_NaN();
  double threshold = std::numeric_limits<double>::quiet_NaN();
  bool passed() const { return check == DetectorCheck::kDetected; }
};

inline constexpr double kMinPredictedSide_px = 32.0;
inline constexpr double kMinSupportArea_px2 = 300.0;
inline constexpr double kMaxSideRatio = 3.0;

/// The parameter or constant a check compares against: "vision.min_inlier_spread",
/// "camera.far_m", "homography.max_side_ratio", ...; "detected", "not run".
const char* CheckName(DetectorCheck check);

/// One sentence naming the check, the measured value and the threshold; "detected" when the
/// detection passed every check.
std::string DescribeCheck(const CheckOutcome& outcome);

/// The homography checks of the header comment. `H_image_P` maps template points (x_P, y_P) in
/// m to image pixels; `src_P` and `inlier_mask` are the RANSAC correspondences' template points
/// and inlier flags (same size); `template_xy_P_m` every template feature; `searched` the image
/// region ORB ran on (a feature closer than ORB's edge margin to its border cannot be found and
/// does not count as in view); `face_size_m` the template's (width, height). Returns kDetected
/// if every check passes, else the first that failed; `spread` (may be null) receives the
/// spread once measured. Allocates nothing.
CheckOutcome CheckHomography(const Eigen::Matrix3d& H_image_P,
                             const std::vector<cv::Point2f>& src_P,
                             const std::vector<unsigned char>& inlier_mask,
                             const std::vector<Eigen::Vector2d>& template_xy_P_m,
                             const cv::Rect& searched, const Eigen::Vector2d& face_size_m,
                             double min_inlier_spread, double* spread = nullptr);

}  // namespace valvesim
