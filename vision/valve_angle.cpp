#include "vision/valve_angle.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace valvesim {
namespace {

/// Homography of the plane z_P = z (points (x_P, y_P)) to pixels.
Eigen::Matrix3d PlaneHomography(const Mat3& K, const Pose3& X_CP, double z_P) {
  Eigen::Matrix3d M;
  M.col(0) = X_CP.linear().col(0);
  M.col(1) = X_CP.linear().col(1);
  M.col(2) = X_CP.translation() + z_P * X_CP.linear().col(2);
  return K * M;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& H, double x, double y) {
  const Vec3 q = H * Vec3(x, y, 1.0);
  return {q.x() / q.z(), q.y() / q.z()};
}

}  // namespace

double FoldHalfTurn(double a) {
  double f = std::fmod(a, kPi);
  if (f < 0.0) f += kPi;
  if (f >= kPi) f -= kPi;
  return f;
}

double HalfTurnDistance(double a, double b) {
  const double d = FoldHalfTurn(a - b);
  return std::min(d, kPi - d);
}

ValveAngleEstimator::ValveAngleEstimator(const CameraParams& camera, const PanelParams& panel,
                                         const VisionParams& vision)
    : camera_(camera), panel_(panel), vision_(vision) {}

void ValveAngleEstimator::Estimate(const cv::Mat& gray, const Pose3& X_CP,
                                   std::vector<std::optional<double>>* angles) {
  angles->assign(panel_.valves.size(), std::nullopt);
  for (int k = 0; k < static_cast<int>(panel_.valves.size()); ++k) {
    (*angles)[static_cast<std::size_t>(k)] = EstimateOne(gray, X_CP, k);
  }
}

cv::Rect ValveAngleEstimator::SearchRegion(const Pose3& X_CP, int k) const {
  const Eigen::Matrix3d H = PlaneHomography(camera_.K(), X_CP, -panel_.stem_length_m);
  const Eigen::Vector2d c = panel_.valves[static_cast<std::size_t>(k)].position_P_m;
  const double a = 0.75 * panel_.crossbar_length_m;
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (const auto& d : {Eigen::Vector2d(-a, -a), Eigen::Vector2d(a, -a), Eigen::Vector2d(a, a),
                        Eigen::Vector2d(-a, a)}) {
    const Vec3 q = H * Vec3(c.x() + d.x(), c.y() + d.y(), 1.0);
    if (q.z() <= 0.0) return {};
    u0 = std::min(u0, q.x() / q.z());
    u1 = std::max(u1, q.x() / q.z());
    v0 = std::min(v0, q.y() / q.z());
    v1 = std::max(v1, q.y() / q.z());
  }
  const cv::Rect r(cv::Point(static_cast<int>(std::floor(u0)), static_cast<int>(std::floor(v0))),
                   cv::Point(static_cast<int>(std::ceil(u1)) + 1, static_cast<int>(std::ceil(v1)) + 1));
  const cv::Rect image(0, 0, camera_.width_px, camera_.height_px);
  if ((r & image) != r) return {};
  return r;
}

std::optional<double> ValveAngleEstimator::EstimateOne(const cv::Mat& gray, const Pose3& X_CP,
                                                       int k) {
  const cv::Rect roi = SearchRegion(X_CP, k);
  if (roi.empty()) return std::nullopt;
  const double L = panel_.crossbar_length_m;
  // Bar length in pixels at its centre (approximately: the region spans 1.5 L).
  const double bar_px = std::min(roi.width, roi.height) / 1.5;
  if (bar_px < 10.0) return std::nullopt;
  const Eigen::Matrix3d H = PlaneHomography(camera_.K(), X_CP, -panel_.stem_length_m);
  const Eigen::Matrix3d Hinv = H.inverse();
  cv::Canny(gray(roi), edges_, vision_.canny_low, vision_.canny_high, 3, true);
  cv::HoughLinesP(edges_, lines_, 1.0, kPi / 360.0, vision_.hough_threshold,
                  0.8 * vision_.min_line_fraction * bar_px, 3.0);
  const Eigen::Vector2d c = panel_.valves[static_cast<std::size_t>(k)].position_P_m;
  double sx = 0.0, sy = 0.0, sw = 0.0;
  for (const cv::Vec4i& l : lines_) {
    const Eigen::Vector2d a = Apply(Hinv, l[0] + roi.x, l[1] + roi.y) - c;
    const Eigen::Vector2d b = Apply(Hinv, l[2] + roi.x, l[3] + roi.y) - c;
    const Eigen::Vector2d d = b - a;
    const double len = d.norm();
    if (len < vision_.min_line_fraction * L || len > 1.6 * L) continue;
    const double offset = std::abs(a.x() * d.y() - a.y() * d.x()) / len;  // line to centre
    if (offset > vision_.max_line_offset_m) continue;
    if (((a + b) / 2).norm() > vision_.max_midpoint_offset_m) continue;
    const double theta = std::atan2(d.y(), d.x());
    sx += len * std::cos(2.0 * theta);
    sy += len * std::sin(2.0 * theta);
    sw += len;
  }
  if (sw <= 0.0) return std::nullopt;
  // Kept segments must agree: a resultant well below their total length means two or more
  // directions (clutter, an occluding jaw) and no trustworthy angle.
  if (std::hypot(sx, sy) < 0.9 * sw) return std::nullopt;
  return FoldHalfTurn(0.5 * std::atan2(sy, sx));
}

}  // namespace valvesim
