#pragma once
// T-bar handle angles from one grey image and the panel pose (paper, Sec. III-C, Fig. 7 steps
// 4-5). For each valve k, the cross-bar lies in the plane z_P = -stem_length_m; the pose gives
// that plane's homography H_k (plane (x_P, y_P) -> pixels). In the image region around the
// projected cross-bar centre: Canny edges, HoughLinesP segments, each segment mapped back onto
// the plane through H_k^-1 (so perspective is undone) and kept only if, on the plane, it is
// long enough (>= min_line_fraction x crossbar_length_m, <= 1.6x), its line passes within
// max_line_offset_m of the bar centre and its midpoint within max_midpoint_offset_m of it, and
// not along the stem's image when the stem is visible (the permissible orientations; this
// rejects the stem, the boss rim, ticks and texture); edges farther than 0.6 L from the bar
// centre (on its plane) are masked first. The angle is the length-weighted mean of the kept
// segments' directions on the doubled circle (a T-bar is symmetric), in [0, pi) from x_P about
// z_P, accepted only if the segments agree and a bar is really there (its contrast against
// the sides along that line, searched over +-6 deg and sideways offsets, >= 12 grey levels).
// Unknown (nullopt) when the region leaves the image, the bar is too small in the image,
// nothing passes, the segments disagree, or there is no contrast, or when a part of the robot
// itself (an Occluder, known from the joint encoders) covers the region: the jaws in front of a
// handle make bars of their own, consistent enough to fool any filter downstream.
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/camera_model.hpp"
#include "core/panel_model.hpp"
#include "core/vision_model.hpp"

namespace valvesim {

/// A part of the robot in front of the camera, as a sphere in the camera frame C.
struct Occluder {
  Vec3 p_C_m = Vec3::Zero();
  double radius_m = 0.0;
};

class ValveAngleEstimator {
 public:
  ValveAngleEstimator(const CameraParams& camera, const PanelParams& panel,
                      const VisionParams& vision);

  /// `gray` 8UC1 of the camera's size; fills one entry per panel valve. A valve whose search
  /// region an occluder in front of it covers (even partly) is unknown; with `only`, so is
  /// every valve but that one (not measured).
  void Estimate(const cv::Mat& gray, const Pose3& X_CP, std::vector<std::optional<double>>* angles,
                const std::vector<Occluder>& occluders = {},
                std::optional<int> only = std::nullopt);

  /// One valve; nullopt if unknown.
  std::optional<double> EstimateOne(const cv::Mat& gray, const Pose3& X_CP, int k);

  /// Whether an occluder nearer than valve k covers part of its search region.
  bool Occluded(const Pose3& X_CP, int k, const std::vector<Occluder>& occluders) const;

  /// Image region searched for valve k (empty if it leaves the image).
  cv::Rect SearchRegion(const Pose3& X_CP, int k) const;

 private:
  void MaskAroundBar(const Pose3& X_CP, int k, const cv::Rect& roi);
  double BarContrast(const cv::Mat& gray, const Eigen::Matrix3d& H, const Eigen::Vector2d& c,
                     double theta) const;
  double ContrastAcross(const cv::Mat& gray, const Eigen::Matrix3d& H, const Eigen::Vector2d& c,
                        double theta, int offsets) const;
  bool StrongerBarElsewhere(const cv::Mat& gray, const Eigen::Matrix3d& H, const Eigen::Vector2d& c,
                            double theta, double contrast) const;
  double BestBarContrast(const cv::Mat& gray, const Eigen::Matrix3d& H, const Eigen::Vector2d& c,
                         double theta) const;

  CameraParams camera_;
  PanelParams panel_;
  VisionParams vision_;
  cv::Mat edges_;
  cv::Mat mask_;
  std::vector<cv::Point> polygon_;
  std::vector<cv::Vec4i> lines_;
};

/// Angle folded into [0, pi).
double FoldHalfTurn(double angle_rad);

/// Smallest difference between two half-turn-periodic angles, in [0, pi/2].
double HalfTurnDistance(double a_rad, double b_rad);

}  // namespace valvesim
