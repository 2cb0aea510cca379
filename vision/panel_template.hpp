#pragma once
// The valve panel's face texture, which is also the detector's template: a feature-rich,
// plausible subsea panel (markings, labels, code blocks, bolts, gauges, grime), generated
// deterministically from the panel geometry so that it is in register with it: each valve
// sits at the centre of a plain light boss of ValveBossRadius_m, labelled V1.. and ringed by
// angle ticks every 22.5 deg.
//
// Template pixel <-> panel frame P (core/frames.hpp): the image covers the face exactly, row 0
// at the top (y_P = -height/2), column 0 at the left (x_P = -width/2); the centre of pixel
// (u, v) is at x_P = (u + 0.5) w / cols - w / 2, y_P = (v + 0.5) h / rows - h / 2, z_P = 0.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/panel_model.hpp"

namespace valvesim {

/// The face texture, BGR 8UC3, `width_px` wide and round(width_px * height_m / width_m) tall.
/// Same inputs -> identical pixels (no global state, a fixed internal seed).
/// Throws std::invalid_argument if width_px < 64.
cv::Mat GeneratePanelTemplate(const PanelParams& panel, int width_px);

/// Radius of the plain boss drawn around every valve stem, m (the valve-angle search area).
double ValveBossRadius_m(const PanelParams& panel);

/// Point (x_P, y_P) in m of the template pixel coordinate (u, v) (pixel centres at integers)
/// in a template of `size` covering a face of `face_size_m` (width, height) centred on P's
/// origin, as the panel's face above (any planar template, e.g. a photographed object).
Eigen::Vector2d FacePointFromTemplatePixel(const Eigen::Vector2d& face_size_m, const cv::Size& size,
                                           const cv::Point2d& uv);

/// Inverse of FacePointFromTemplatePixel.
cv::Point2d TemplatePixelFromFacePoint(const Eigen::Vector2d& face_size_m, const cv::Size& size,
                                       const Eigen::Vector2d& xy_P_m);

/// The same for the face of `panel`.
Eigen::Vector2d PanelPointFromTemplatePixel(const PanelParams& panel, const cv::Size& size,
                                            const cv::Point2d& uv);
cv::Point2d TemplatePixelFromPanelPoint(const PanelParams& panel, const cv::Size& size,
                                        const Eigen::Vector2d& xy_P_m);

}  // namespace valvesim
