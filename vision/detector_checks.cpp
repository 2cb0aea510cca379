#include "vision/detector_checks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace valvesim {
namespace {

// ORB keeps a keypoint only where its 31 px patch fits in the searched region (edge threshold
// 31 at full resolution, see MakeOrb in panel_detector.cpp).
constexpr double kOrbEdge_px = 31.0;

std::string Format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

struct Projected {
  bool in_front = false;
  cv::Point2d px;
};

Projected Project(const Eigen::Matrix3d& H, double x, double y) {
  const Eigen::Vector3d q = H * Eigen::Vector3d(x, y, 1.0);
  if (!(q.z() > 0.0)) return {};
  return {true, {q.x() / q.z(), q.y() / q.z()}};
}

double Cross(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c) {
  return (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
}

/// Checks on the quad the support (a box on the template, corners in face order) maps to.
CheckOutcome CheckSupportQuad(const Eigen::Matrix3d& H, const Eigen::Vector2d& lo,
                              const Eigen::Vector2d& hi) {
  const std::array<Eigen::Vector2d, 4> box = {lo, Eigen::Vector2d(hi.x(), lo.y()), hi,
                                              Eigen::Vector2d(lo.x(), hi.y())};
  std::array<cv::Point2d, 4> q;
  for (std::size_t i = 0; i < 4; ++i) {
    const Projected p = Project(H, box[i].x(), box[i].y());
    if (!p.in_front) return {DetectorCheck::kSupportInFront};
    q[i] = p.px;
  }
  // Convex and not mirrored: every turn has the sign of the template's own (x right, y down).
  for (std::size_t i = 0; i < 4; ++i) {
    if (Cross(q[i], q[(i + 1) % 4], q[(i + 2) % 4]) <= 0.0) return {DetectorCheck::kSupportShape};
  }
  double area2 = 0.0;  // shoelace
  for (std::size_t i = 0; i < 4; ++i) {
    area2 += q[i].x * q[(i + 1) % 4].y - q[(i + 1) % 4].x * q[i].y;
  }
  const double area = 0.5 * std::abs(area2);
  if (area < kMinSupportArea_px2) {
    return {DetectorCheck::kSupportArea, area, kMinSupportArea_px2};
  }
  double worst = 1.0;  // opposite sides of similar length (bounded perspective)
  for (std::size_t i = 0; i < 2; ++i) {
    const double a = cv::norm(q[i + 1] - q[i]);
    const double b = cv::norm(q[(i + 3) % 4] - q[(i + 2) % 4]);
    worst = std::max(worst, std::max(a, b) / std::max(std::min(a, b), 1e-9));
  }
  if (worst > kMaxSideRatio) return {DetectorCheck::kSideRatio, worst, kMaxSideRatio};
  return {DetectorCheck::kDetected};
}

/// Area of the support box [lo, hi] / area of the bounding box of the template's features in
/// view (mapped into `searched`, less ORB's edge margin); 0 if none is in view.
double InlierSpread(const Eigen::Matrix3d& H, const std::vector<Eigen::Vector2d>& xy_P,
                    const cv::Rect& searched, const Eigen::Vector2d& lo,
                    const Eigen::Vector2d& hi) {
  const double m = std::min({kOrbEdge_px, searched.width / 4.0, searched.height / 4.0});
  const double u0 = searched.x + m, u1 = searched.x + searched.width - 1 - m;
  const double v0 = searched.y + m, v1 = searched.y + searched.height - 1 - m;
  Eigen::Vector2d view_lo = Eigen::Vector2d::Constant(1e300), view_hi = -view_lo;
  for (const Eigen::Vector2d& p : xy_P) {
    const Projected q = Project(H, p.x(), p.y());
    if (!q.in_front || q.px.x < u0 || q.px.x > u1 || q.px.y < v0 || q.px.y > v1) continue;
    view_lo = view_lo.cwiseMin(p);
    view_hi = view_hi.cwiseMax(p);
  }
  const double view = (view_hi - view_lo).cwiseMax(0.0).prod();
  return view > 0.0 ? (hi - lo).prod() / view : 0.0;
}

}  // namespace

const char* CheckName(DetectorCheck check) {
  switch (check) {
    case DetectorCheck::kNotRun:
      return "not run";
    case DetectorCheck::kDetected:
      return "detected";
    case DetectorCheck::kPredictedInView:
      return "tracking.min_predicted_side_px";
    case DetectorCheck::kMatches:
    case DetectorCheck::kInliers:
      return "vision.min_inliers";
    case DetectorCheck::kCornersInFront:
      return "homography.corners_in_front";
    case DetectorCheck::kSupportInFront:
      return "homography.support_in_front";
    case DetectorCheck::kSupportShape:
      return "homography.support_convex_unmirrored";
    case DetectorCheck::kSupportArea:
      return "homography.min_support_area_px2";
    case DetectorCheck::kSideRatio:
      return "homography.max_side_ratio";
    case DetectorCheck::kInlierSpread:
      return "vision.min_inlier_spread";
    case DetectorCheck::kPnp:
      return "pnp";
    case DetectorCheck::kNear:
      return "camera.near_m";
    case DetectorCheck::kFar:
      return "camera.far_m";
    case DetectorCheck::kFacing:
      return "pose.facing_camera";
    case DetectorCheck::kReprojection:
      return "vision.max_reprojection_rms_px";
  }
  return "?";
}

std::string DescribeCheck(const CheckOutcome& o) {
  const double v = o.measured, t = o.threshold;
  switch (o.check) {
    case DetectorCheck::kNotRun:
    case DetectorCheck::kDetected:
      return CheckName(o.check);
    case DetectorCheck::kPredictedInView:
      return Format(
          "predicted template out of view: its box in the image is %.0f px on its "
          "shorter side < %.0f px",
          v, t);
    case DetectorCheck::kMatches:
      return Format("too few matches: %.0f < %.0f (vision.min_inliers)", v, t);
    case DetectorCheck::kInliers:
      return Format("too few homography inliers: %.0f < %.0f (vision.min_inliers)", v, t);
    case DetectorCheck::kCornersInFront:
      return "implausible homography: the template's corners map behind the camera";
    case DetectorCheck::kSupportInFront:
      return "implausible homography: the inliers' region maps behind the camera";
    case DetectorCheck::kSupportShape:
      return "implausible homography: the inliers' region maps to a mirrored or non-convex quad";
    case DetectorCheck::kSupportArea:
      return Format(
          "implausible homography: the inliers' region covers %.0f px^2 of the image "
          "< %.0f px^2",
          v, t);
    case DetectorCheck::kSideRatio:
      return Format(
          "implausible homography: opposite sides of the inliers' region differ "
          "%.2f:1 > %.0f:1 (perspective)",
          v, t);
    case DetectorCheck::kInlierSpread:
      return Format(
          "implausible homography: the inliers' region covers %.0f%% of the area of "
          "the template's features in view < %.0f%% (vision.min_inlier_spread = %.2f)",
          100.0 * v, 100.0 * t, t);
    case DetectorCheck::kPnp:
      return "PnP found no pose for the template's corners";
    case DetectorCheck::kNear:
      return Format("pose out of range: %.3f m in front of the camera < %.3f m (camera.near_m)", v,
                    t);
    case DetectorCheck::kFar:
      return Format("pose out of range: %.2f m from the camera > %.2f m (camera.far_m)", v, t);
    case DetectorCheck::kFacing:
      return Format(
          "template seen from behind: its normal is %.1f deg off the line of sight "
          "> %.0f deg",
          v, t);
    case DetectorCheck::kReprojection:
      return Format(
          "reprojection error too large: inlier RMS %.2f px > %.2f px "
          "(vision.max_reprojection_rms_px)",
          v, t);
  }
  return "?";
}

CheckOutcome CheckHomography(const Eigen::Matrix3d& H, const std::vector<cv::Point2f>& src_P,
                             const std::vector<unsigned char>& inlier_mask,
                             const std::vector<Eigen::Vector2d>& template_xy_P_m,
                             const cv::Rect& searched, const Eigen::Vector2d& face_size_m,
                             double min_inlier_spread, double* spread_out) {
  const double w = face_size_m.x() / 2, h = face_size_m.y() / 2;
  const std::array<Eigen::Vector2d, 4> corners = {Eigen::Vector2d(-w, -h), Eigen::Vector2d(w, -h),
                                                  Eigen::Vector2d(w, h), Eigen::Vector2d(-w, h)};
  for (const Eigen::Vector2d& c : corners) {
    if (!Project(H, c.x(), c.y()).in_front) return {DetectorCheck::kCornersInFront};
  }
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (std::size_t i = 0; i < src_P.size(); ++i) {
    if (!inlier_mask[i]) continue;
    const Eigen::Vector2d p(src_P[i].x, src_P[i].y);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!(lo.x() < hi.x() && lo.y() < hi.y()))
    return {DetectorCheck::kSupportArea, 0.0, kMinSupportArea_px2};
  const CheckOutcome shape = CheckSupportQuad(H, lo, hi);
  if (!shape.passed()) return shape;
  const double spread = InlierSpread(H, template_xy_P_m, searched, lo, hi);
  if (spread_out) *spread_out = spread;
  if (spread < min_inlier_spread) {
    return {DetectorCheck::kInlierSpread, spread, min_inlier_spread};
  }
  return {DetectorCheck::kDetected};
}

}  // namespace valvesim
