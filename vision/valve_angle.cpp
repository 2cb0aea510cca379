#include "vision/valve_angle.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace valvesim {
namespace {

// Below this mean contrast (grey levels) between the bar and its surroundings, no bar is seen.
constexpr double kMinBarContrast = 12.0;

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

double Bilinear(const cv::Mat& g, double u, double v) {
  const int x = static_cast<int>(std::floor(u));
  const int y = static_cast<int>(std::floor(v));
  if (x < 0 || y < 0 || x + 1 >= g.cols || y + 1 >= g.rows) return -1.0;
  const double fx = u - x, fy = v - y;
  const uchar* r0 = g.ptr<uchar>(y);
  const uchar* r1 = g.ptr<uchar>(y + 1);
  return (1 - fy) * ((1 - fx) * r0[x] + fx * r0[x + 1]) + fy * ((1 - fx) * r1[x] + fx * r1[x + 1]);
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
                                   std::vector<std::optional<double>>* angles,
                                   const std::vector<Occluder>& occluders,
                                   std::optional<int> only) {
  angles->assign(panel_.valves.size(), std::nullopt);
  for (int k = 0; k < static_cast<int>(panel_.valves.size()); ++k) {
    if ((only && k != *only) || Occluded(X_CP, k, occluders)) continue;
    (*angles)[static_cast<std::size_t>(k)] = EstimateOne(gray, X_CP, k);
  }
}

bool ValveAngleEstimator::Occluded(const Pose3& X_CP, int k,
                                   const std::vector<Occluder>& occluders) const {
  if (occluders.empty()) return false;
  const cv::Rect roi = SearchRegion(X_CP, k);
  if (roi.empty()) return false;
  const Eigen::Vector2d c = panel_.valves[static_cast<std::size_t>(k)].position_P_m;
  const double valve_depth_m = (X_CP * Vec3(c.x(), c.y(), -panel_.stem_length_m)).z();
  const Mat3 K = camera_.K();
  for (const Occluder& o : occluders) {
    const double z = o.p_C_m.z();
    if (z <= 1e-3 || z - o.radius_m >= valve_depth_m) continue;  // behind the camera or the valve
    const double u = K(0, 0) * o.p_C_m.x() / z + K(0, 2);
    const double v = K(1, 1) * o.p_C_m.y() / z + K(1, 2);
    const double r_px = K(0, 0) * o.radius_m / z;
    // Disc against rectangle: the distance from the centre to the rectangle.
    const double du = std::max({roi.x - u, 0.0, u - (roi.x + roi.width)});
    const double dv = std::max({roi.y - v, 0.0, v - (roi.y + roi.height)});
    if (du * du + dv * dv <= r_px * r_px) return true;
  }
  return false;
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
  const cv::Rect r(
      cv::Point(static_cast<int>(std::floor(u0)), static_cast<int>(std::floor(v0))),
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
  MaskAroundBar(X_CP, k, roi);
  // 1 deg bins: the angle comes from the segments' end points, the bins only group them.
  cv::HoughLinesP(edges_, lines_, 1.0, kPi / 360.0, vision_.hough_threshold,
                  0.8 * vision_.min_line_fraction * bar_px, 3.0);
  const Eigen::Vector2d c = panel_.valves[static_cast<std::size_t>(k)].position_P_m;
  // The stem, seen obliquely, looks like a bar leaving the centre along the image of the face
  // point: where it is long enough to be mistaken for the handle, that direction is not
  // permitted (an aligned handle hides the stem and then reads as unknown).
  const Eigen::Matrix3d H_face = PlaneHomography(camera_.K(), X_CP, 0.0);
  const Eigen::Vector2d stem_px = Apply(H_face, c.x(), c.y());
  const Eigen::Vector2d stem = Apply(Hinv, stem_px.x(), stem_px.y()) - c;
  const bool stem_visible = stem.norm() > 0.25 * L;
  const double cos_stem_reject = std::cos(DegToRad(12.0));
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
    if (stem_visible && std::abs(d.dot(stem)) / (len * stem.norm()) > cos_stem_reject) continue;
    const double theta = std::atan2(d.y(), d.x());
    sx += len * std::cos(2.0 * theta);
    sy += len * std::sin(2.0 * theta);
    sw += len;
  }
  if (sw <= 0.0) return std::nullopt;
  // Kept segments must agree: a resultant well below their total length means two or more
  // directions (clutter, an occluding jaw) and no trustworthy angle.
  if (std::hypot(sx, sy) < 0.9 * sw) return std::nullopt;
  const double theta = 0.5 * std::atan2(sy, sx);
  // A bar must be there: contrast along the found line, across its best sideways offset.
  const double contrast = BestBarContrast(gray, H, c, theta);
  if (contrast < kMinBarContrast) return std::nullopt;
  // ... and none stronger in another direction: then the lines found were something
  // else (a dial's rim, seen through the bar's plane, passes near its centre when the bar is
  // short in the image) and the angle is unknown rather than wrong.
  if (StrongerBarElsewhere(gray, H, c, theta, contrast)) return std::nullopt;
  return FoldHalfTurn(theta);
}

void ValveAngleEstimator::MaskAroundBar(const Pose3& X_CP, int k, const cv::Rect& roi) {
  // Keep edges within 0.6 L of the bar centre on its plane (drops most of the boss rim).
  const Eigen::Matrix3d H = PlaneHomography(camera_.K(), X_CP, -panel_.stem_length_m);
  const Eigen::Vector2d c = panel_.valves[static_cast<std::size_t>(k)].position_P_m;
  const double r = 0.6 * panel_.crossbar_length_m;
  polygon_.clear();
  for (int i = 0; i < 24; ++i) {
    const double a = 2.0 * kPi * i / 24;
    const Eigen::Vector2d p = Apply(H, c.x() + r * std::cos(a), c.y() + r * std::sin(a));
    polygon_.emplace_back(static_cast<int>(std::lround(p.x())) - roi.x,
                          static_cast<int>(std::lround(p.y())) - roi.y);
  }
  mask_.create(edges_.size(), CV_8U);
  mask_.setTo(0);
  cv::fillConvexPoly(mask_, polygon_.data(), static_cast<int>(polygon_.size()), cv::Scalar(255));
  cv::bitwise_and(edges_, mask_, edges_);
}

double ValveAngleEstimator::BarContrast(const cv::Mat& gray, const Eigen::Matrix3d& H,
                                        const Eigen::Vector2d& c, double theta) const {
  // Mean |side - centre| intensity over samples along the bar: centre line vs. two lines one
  // diameter and a half to each side, all on the bar's plane.
  const double L = panel_.crossbar_length_m;
  const double off = 1.5 * panel_.crossbar_diameter_m;
  const Eigen::Vector2d u(std::cos(theta), std::sin(theta));
  const Eigen::Vector2d n(-u.y(), u.x());
  double centre = 0.0, side = 0.0;
  int count = 0;
  for (int i = -8; i <= 8; ++i) {
    if (std::abs(i) <= 1) continue;  // the hub, where the stem meets the bar
    const Eigen::Vector2d p = c + (0.45 * L * i / 8.0) * u;
    const Eigen::Vector2d q0 = Apply(H, p.x(), p.y());
    const Eigen::Vector2d q1 = Apply(H, p.x() + off * n.x(), p.y() + off * n.y());
    const Eigen::Vector2d q2 = Apply(H, p.x() - off * n.x(), p.y() - off * n.y());
    const double v0 = Bilinear(gray, q0.x(), q0.y());
    const double v1 = Bilinear(gray, q1.x(), q1.y());
    const double v2 = Bilinear(gray, q2.x(), q2.y());
    if (v0 < 0 || v1 < 0 || v2 < 0) continue;
    centre += v0;
    side += 0.5 * (v1 + v2);
    ++count;
  }
  return count > 0 ? std::abs(side - centre) / count : 0.0;
}

double ValveAngleEstimator::ContrastAcross(const cv::Mat& gray, const Eigen::Matrix3d& H,
                                           const Eigen::Vector2d& c, double theta,
                                           int offsets) const {
  // Sideways offsets of a quarter diameter, up to `offsets` each way; the best contrast counts.
  const double dstep = panel_.crossbar_diameter_m / 4.0;
  const Eigen::Vector2d n(-std::sin(theta), std::cos(theta));
  double best = 0.0;
  for (int j = -offsets; j <= offsets; ++j) {
    best = std::max(best, BarContrast(gray, H, c + j * dstep * n, theta));
  }
  return best;
}

bool ValveAngleEstimator::StrongerBarElsewhere(const cv::Mat& gray, const Eigen::Matrix3d& H,
                                               const Eigen::Vector2d& c, double theta,
                                               double contrast) const {
  // 10 deg steps (at the bar's ends 4 mm sideways, within its radius), away from theta.
  for (int a = 0; a < 18; ++a) {
    const double t = DegToRad(10.0 * a);
    if (HalfTurnDistance(t, theta) < DegToRad(20.0)) continue;
    if (ContrastAcross(gray, H, c, t, 1) > contrast) return true;
  }
  return false;
}

double ValveAngleEstimator::BestBarContrast(const cv::Mat& gray, const Eigen::Matrix3d& H,
                                            const Eigen::Vector2d& c, double theta) const {
  // The predicted centre is only as good as the pose (a few mm) and the found line as good as
  // its pixels, so the bar is looked for over +-6 deg (2 deg steps: at the bar's ends that is
  // 1.6 mm sideways, a twelfth of its diameter) and sideways within max_line_offset_m.
  const int offsets =
      static_cast<int>(vision_.max_line_offset_m / (panel_.crossbar_diameter_m / 4.0));
  double best = 0.0;
  for (int i = -3; i <= 3; ++i) {
    best = std::max(best, ContrastAcross(gray, H, c, theta + i * DegToRad(2.0), offsets));
  }
  return best;
}

}  // namespace valvesim
