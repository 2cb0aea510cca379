#pragma once
// An annotated copy of a camera frame for saved frames and debugging: the detected panel
// outline and axes (x_P red, y_P green, z_P blue from the face centre), each valve's measured
// handle angle drawn on its cross-bar plane (yellow; grey cross when unknown), and a status
// line (inliers, reprojection RMS, distance), or "no panel" when nothing was detected. Frames of
// a run (saved frames, the video) also carry the simulated time and the task phase.
#include <opencv2/core.hpp>
#include <optional>
#include <string_view>

#include "core/camera_model.hpp"
#include "core/detection.hpp"
#include "core/panel_model.hpp"

namespace valvesim {

/// `frame`: BGR or grey 8-bit; returns a new BGR image of the same size.
cv::Mat DrawDetection(const cv::Mat& frame, const std::optional<PanelDetection>& detection,
                      const CameraParams& camera, const PanelParams& panel);

/// The same for any planar template of `face_size_m` (width, height, m): outline, axes and
/// status line ("not found" when nothing was detected), no valves.
cv::Mat DrawDetection(const cv::Mat& frame, const std::optional<PanelDetection>& detection,
                      const CameraParams& camera, const Eigen::Vector2d& face_size_m);

/// Stamps "t = 12.300 s  reach" (simulated time, s, and the task phase) in the bottom-left
/// corner of `image` (BGR 8-bit), white on a dark band so it reads on any scene.
void DrawTimeAndPhase(cv::Mat* image, double t_s, std::string_view phase);

}  // namespace valvesim
