#include "vision/draw_detection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace valvesim {
namespace {

cv::Point Project(const CameraParams& c, const Pose3& X_CP, const Vec3& p_P) {
  const Vec3 q = X_CP * p_P;
  const double z = std::max(q.z(), 1e-6);
  return {static_cast<int>(std::lround(c.fx_px * q.x() / z + c.cx_px)),
          static_cast<int>(std::lround(c.fy_px * q.y() / z + c.cy_px))};
}

void Status(cv::Mat* img, const std::string& text, const cv::Scalar& colour) {
  cv::putText(*img, text, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(*img, text, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
}

void DrawValves(cv::Mat* img, const PanelDetection& d, const CameraParams& camera,
                const PanelParams& panel) {
  for (std::size_t k = 0; k < panel.valves.size(); ++k) {
    const Eigen::Vector2d c = panel.valves[k].position_P_m;
    const double z = -panel.stem_length_m;
    const std::optional<double> angle =
        k < d.valve_angle_rad.size() ? d.valve_angle_rad[k] : std::nullopt;
    const double r = panel.crossbar_length_m / 2;
    if (angle) {
      const Vec3 u(std::cos(*angle) * r, std::sin(*angle) * r, 0.0);
      cv::line(*img, Project(camera, d.X_CP, Vec3(c.x(), c.y(), z) - u),
               Project(camera, d.X_CP, Vec3(c.x(), c.y(), z) + u), cv::Scalar(0, 255, 255), 2,
               cv::LINE_AA);
    } else {
      const cv::Point p = Project(camera, d.X_CP, Vec3(c.x(), c.y(), z));
      cv::drawMarker(*img, p, cv::Scalar(160, 160, 160), cv::MARKER_TILTED_CROSS, 10, 2);
    }
  }
}

cv::Mat Draw(const cv::Mat& frame, const std::optional<PanelDetection>& detection,
             const CameraParams& camera, const Eigen::Vector2d& face_size_m,
             const PanelParams* panel) {
  cv::Mat img;
  if (frame.channels() == 1) {
    cv::cvtColor(frame, img, cv::COLOR_GRAY2BGR);
  } else {
    img = frame.clone();
  }
  if (!detection) {
    Status(&img, panel ? "no panel" : "not found", cv::Scalar(0, 0, 255));
    return img;
  }
  const Pose3& X = detection->X_CP;
  const double w = face_size_m.x() / 2, h = face_size_m.y() / 2;
  const std::vector<cv::Point> outline = {
      Project(camera, X, {-w, -h, 0}), Project(camera, X, {w, -h, 0}),
      Project(camera, X, {w, h, 0}), Project(camera, X, {-w, h, 0})};
  cv::polylines(img, outline, true, cv::Scalar(0, 255, 0), 2, cv::LINE_AA);
  const cv::Point o = Project(camera, X, Vec3::Zero());
  const double a = 0.2 * std::min(face_size_m.x(), face_size_m.y());  // 0.1 m on the panel
  cv::line(img, o, Project(camera, X, {a, 0, 0}), cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
  cv::line(img, o, Project(camera, X, {0, a, 0}), cv::Scalar(0, 255, 0), 2, cv::LINE_AA);
  cv::line(img, o, Project(camera, X, {0, 0, -a}), cv::Scalar(255, 0, 0), 2, cv::LINE_AA);
  if (panel) DrawValves(&img, *detection, camera, *panel);
  char text[160];
  std::snprintf(text, sizeof text, "%s: %d inliers, rms %.2f px, %.2f m", panel ? "panel" : "found",
                detection->inliers, detection->reprojection_rms_px, X.translation().norm());
  Status(&img, text, cv::Scalar(0, 255, 0));
  return img;
}

}  // namespace

cv::Mat DrawDetection(const cv::Mat& frame, const std::optional<PanelDetection>& detection,
                      const CameraParams& camera, const PanelParams& panel) {
  return Draw(frame, detection, camera, Eigen::Vector2d(panel.width_m, panel.height_m), &panel);
}

cv::Mat DrawDetection(const cv::Mat& frame, const std::optional<PanelDetection>& detection,
                      const CameraParams& camera, const Eigen::Vector2d& face_size_m) {
  return Draw(frame, detection, camera, face_size_m, nullptr);
}

void DrawTimeAndPhase(cv::Mat* image, double t_s, std::string_view phase) {
  char text[96];
  std::snprintf(text, sizeof text, "t = %.3f s  %.*s", t_s, static_cast<int>(phase.size()),
                phase.data());
  constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
  constexpr double kScale = 0.5;
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, kScale, 1, &baseline);
  const cv::Point origin(8, image->rows - 8 - baseline);
  const cv::Rect band(0, origin.y - size.height - 6, size.width + 16, size.height + baseline + 14);
  cv::Mat roi = (*image)(band & cv::Rect(0, 0, image->cols, image->rows));
  roi.convertTo(roi, -1, 0.35);  // darkened, not hidden: the scene stays visible under the text
  cv::putText(*image, text, origin, kFont, kScale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace valvesim
