// PanelDetector's pose stage (homography corners -> IPPE -> Gauss-Newton on the inliers) and the
// pose covariance; see panel_detector.hpp.
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "vision/panel_detector.hpp"

namespace valvesim {
namespace {

Pose3 PoseFromRt(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Mat3 Re;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Re(r, c) = R.at<double>(r, c);
  }
  return MakePose(Re, Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
}

}  // namespace

std::optional<PanelDetection> PanelDetector::EstimatePose(const cv::Mat& H) {
  // 1. IPPE on the four face corners mapped by the homography: both solutions, and the one
  //    that explains the inliers better.
  const double w = face_size_m_.x() / 2;
  const double h = face_size_m_.y() / 2;
  const std::vector<cv::Point3d> corners_P = {{-w, -h, 0}, {w, -h, 0}, {w, h, 0}, {-w, h, 0}};
  std::vector<cv::Point2d> corners_px;
  cv::perspectiveTransform(std::vector<cv::Point2d>{{-w, -h}, {w, -h}, {w, h}, {-w, h}}, corners_px,
                           H);
  object_.clear();
  image_.clear();
  for (std::size_t i = 0; i < src_P_.size(); ++i) {
    if (!inlier_mask_[i]) continue;
    object_.emplace_back(src_P_[i].x, src_P_[i].y, 0.0);
    image_.emplace_back(dst_px_[i].x, dst_px_[i].y);
  }
  std::vector<cv::Mat> rvecs, tvecs;
  cv::solvePnPGeneric(corners_P, corners_px, K_, cv::noArray(), rvecs, tvecs, false,
                      cv::SOLVEPNP_IPPE);
  if (rvecs.empty()) return Reject(DetectorCheck::kPnp);
  Pose3 X_CP0 = Pose3::Identity();
  double best_cost = 1e300;
  for (std::size_t i = 0; i < rvecs.size(); ++i) {
    const Pose3 X = PoseFromRt(rvecs[i], tvecs[i]);
    const double cost = SquaredReprojection(X, camera_, object_, image_);
    if (cost < best_cost) {
      best_cost = cost;
      X_CP0 = X;
    }
  }
  // 2. Least squares on every inlier with the known face geometry.
  PanelDetection d;
  d.X_CP = RefinePose(X_CP0, camera_, object_, image_);
  const Vec3 p_CP_C = d.X_CP.translation();
  if (p_CP_C.z() < camera_.near_m) return Reject(DetectorCheck::kNear, p_CP_C.z(), camera_.near_m);
  if (p_CP_C.norm() > camera_.far_m)
    return Reject(DetectorCheck::kFar, p_CP_C.norm(), camera_.far_m);
  // z_P (into the face) must point along the line of sight, else the face is seen from behind.
  const double cos_facing = d.X_CP.linear().col(2).dot(p_CP_C) / p_CP_C.norm();
  if (cos_facing <= 0.0) {
    return Reject(DetectorCheck::kFacing, RadToDeg(std::acos(std::max(-1.0, cos_facing))), 90.0);
  }
  d.cov_CP = PoseCovariance(d.X_CP, camera_, object_, image_, vision_.pixel_sigma_floor_px,
                            vision_.covariance_inflation, &d.reprojection_rms_px);
  if (d.reprojection_rms_px > vision_.max_reprojection_rms_px) {
    return Reject(DetectorCheck::kReprojection, d.reprojection_rms_px,
                  vision_.max_reprojection_rms_px);
  }
  d.inliers = static_cast<int>(object_.size());
  diag_.outcome = {DetectorCheck::kDetected};
  return d;
}

namespace {

/// Residuals (px) and their Jacobian in (dp, dtheta) of one point at pose X_CP.
struct PointTerm {
  Eigen::Vector2d r;
  Eigen::Matrix<double, 2, 6> J;
};

PointTerm Term(const Pose3& X_CP, const CameraParams& c, const cv::Point3d& p_P,
               const cv::Point2d& uv) {
  const Vec3 a = X_CP.linear() * Vec3(p_P.x, p_P.y, p_P.z);  // R p, about the origin
  const Vec3 q = a + X_CP.translation();
  const double iz = 1.0 / q.z();
  Eigen::Matrix<double, 2, 3> Jp;
  Jp << c.fx_px * iz, 0.0, -c.fx_px * q.x() * iz * iz, 0.0, c.fy_px * iz,
      -c.fy_px * q.y() * iz * iz;
  Eigen::Matrix<double, 3, 6> Jq;
  Jq << Mat3::Identity(), -Skew(a);  // q = exp(dtheta) R p + t + dp
  PointTerm t;
  t.J = Jp * Jq;
  t.r =
      Eigen::Vector2d(c.fx_px * q.x() * iz + c.cx_px - uv.x, c.fy_px * q.y() * iz + c.cy_px - uv.y);
  return t;
}

Pose3 Perturbed(const Pose3& X, const Vec6& delta) {
  const Vec3 dp = delta.head<3>();
  const Vec3 dtheta = delta.tail<3>();
  const double angle = dtheta.norm();
  const Mat3 dR =
      angle > 0.0 ? Eigen::AngleAxisd(angle, dtheta / angle).toRotationMatrix() : Mat3::Identity();
  return MakePose(dR * X.linear(), X.translation() + dp);
}

}  // namespace

double SquaredReprojection(const Pose3& X_CP, const CameraParams& c,
                           const std::vector<cv::Point3d>& p_P,
                           const std::vector<cv::Point2d>& uv) {
  double sum = 0.0;
  for (std::size_t i = 0; i < p_P.size(); ++i) {
    const Vec3 q = X_CP * Vec3(p_P[i].x, p_P[i].y, p_P[i].z);
    const double du = c.fx_px * q.x() / q.z() + c.cx_px - uv[i].x;
    const double dv = c.fy_px * q.y() / q.z() + c.cy_px - uv[i].y;
    sum += du * du + dv * dv;
  }
  return sum;
}

Pose3 RefinePose(const Pose3& X_CP0, const CameraParams& c, const std::vector<cv::Point3d>& p_P,
                 const std::vector<cv::Point2d>& uv, int max_iterations) {
  Pose3 X = X_CP0;
  double cost = SquaredReprojection(X, c, p_P, uv);
  for (int it = 0; it < max_iterations; ++it) {
    Mat6 JtJ = Mat6::Zero();
    Vec6 Jtr = Vec6::Zero();
    for (std::size_t i = 0; i < p_P.size(); ++i) {
      const PointTerm t = Term(X, c, p_P[i], uv[i]);
      JtJ += t.J.transpose() * t.J;
      Jtr += t.J.transpose() * t.r;
    }
    const Vec6 step = -JtJ.ldlt().solve(Jtr);
    if (!step.allFinite()) break;
    double scale = 1.0;
    bool improved = false;
    for (int halving = 0; halving <= 5; ++halving, scale *= 0.5) {
      const Pose3 candidate = Perturbed(X, scale * step);
      const double candidate_cost = SquaredReprojection(candidate, c, p_P, uv);
      if (candidate_cost < cost) {
        X = candidate;
        cost = candidate_cost;
        improved = true;
        break;
      }
    }
    if (!improved || scale * step.norm() < 1e-10) break;
  }
  return X;
}

Mat6 PoseCovariance(const Pose3& X_CP, const CameraParams& c, const std::vector<cv::Point3d>& p_P,
                    const std::vector<cv::Point2d>& uv, double sigma_floor_px, double inflation,
                    double* rms_px) {
  Mat6 JtJ = Mat6::Zero();
  double sum_r2 = 0.0;
  for (std::size_t i = 0; i < p_P.size(); ++i) {
    const PointTerm t = Term(X_CP, c, p_P[i], uv[i]);
    JtJ += t.J.transpose() * t.J;
    sum_r2 += t.r.squaredNorm();
  }
  const double n = static_cast<double>(p_P.size());
  if (rms_px) *rms_px = std::sqrt(sum_r2 / n);
  const double dof = std::max(1.0, 2.0 * n - 6.0);
  const double s2 = std::max(sum_r2 / dof, sigma_floor_px * sigma_floor_px);
  const Mat6 cov = inflation * s2 * JtJ.ldlt().solve(Mat6::Identity());
  return 0.5 * (cov + cov.transpose());
}

}  // namespace valvesim
