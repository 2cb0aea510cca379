#pragma once
// Shared helpers for the vision tests: a scenario whose panel texture is the committed asset,
// camera poses in the working range, pose errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/arm_kinematics.hpp"
#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "core/scene.hpp"
#include "vision/renderer.hpp"

namespace valvesim::testing {

inline std::filesystem::path SourceDir() { return VALVESIM_SOURCE_DIR; }

inline Scenario VisionScenario() {
  Scenario s;
  s.panel.template_image = (SourceDir() / "assets" / "panel_template.png").string();
  return s;
}

/// Arm joints that keep the arm out of the camera's view (folded to starboard, low).
inline ArmJoints ArmOutOfView() { return ArmJoints(1.54, -0.1, 0.645, 0.0); }

/// Scene with the camera at X_WC, arm folded away, valves at `angles_rad`.
inline SceneState SceneForCamera(const Scenario& s, const Pose3& X_WC,
                                 const std::vector<double>& angles_rad) {
  SceneState scene;
  scene.X_WB = X_WC * s.camera.X_BC().inverse();
  scene.q_arm = ArmOutOfView();
  scene.jaw_gap_m = s.arm.gripper.open_width_m;
  scene.valve_angle_rad = angles_rad;
  return scene;
}

/// True if every face corner of the panel projects inside the image with `margin_px`.
inline bool PanelInView(const Scenario& s, const Pose3& X_CP, double margin_px) {
  const double w = s.panel.width_m / 2, h = s.panel.height_m / 2;
  for (const Vec3& p : {Vec3(-w, -h, 0), Vec3(w, -h, 0), Vec3(w, h, 0), Vec3(-w, h, 0)}) {
    const Vec3 q = X_CP * p;
    if (q.z() <= 0.1) return false;
    const double u = s.camera.fx_px * q.x() / q.z() + s.camera.cx_px;
    const double v = s.camera.fy_px * q.y() / q.z() + s.camera.cy_px;
    if (u < margin_px || v < margin_px || u > s.camera.width_px - 1 - margin_px ||
        v > s.camera.height_px - 1 - margin_px) {
      return false;
    }
  }
  return true;
}

/// A random camera pose looking at the panel from `distance` (m, to the face centre), the
/// line of sight up to `max_oblique_deg` off the face normal, the panel fully in view.
inline Pose3 RandomCameraPose(const Scenario& s, Rng& rng, double min_distance_m,
                              double max_distance_m, double max_oblique_deg) {
  const Pose3 X_WP = s.panel.X_WP();
  for (;;) {
    const double d = rng.Uniform(min_distance_m, max_distance_m);
    const double oblique = DegToRad(max_oblique_deg) * std::sqrt(rng.Uniform());
    const double azimuth = rng.Uniform(0.0, 2.0 * kPi);
    // Camera position in P: in front of the face (-z_P), tilted off the normal.
    const Vec3 dir_P(std::sin(oblique) * std::cos(azimuth), std::sin(oblique) * std::sin(azimuth),
                     -std::cos(oblique));
    const Vec3 p_PC_P = d * dir_P;
    // Look at a point near the centre; roll the camera a little about its axis.
    const Vec3 target_P(rng.Uniform(-0.08, 0.08), rng.Uniform(-0.05, 0.05), 0.0);
    const Vec3 z_C = (target_P - p_PC_P).normalized();
    const Vec3 x0 = Vec3::UnitY().cross(z_C).normalized();  // x_C ~ +x_P
    Mat3 R_PC;
    R_PC.col(2) = z_C;
    R_PC.col(0) = x0;
    R_PC.col(1) = z_C.cross(x0);
    R_PC = R_PC *
           Eigen::AngleAxisd(DegToRad(rng.Uniform(-8.0, 8.0)), Vec3::UnitZ()).toRotationMatrix();
    const Pose3 X_PC = MakePose(R_PC, p_PC_P);
    if (!PanelInView(s, X_PC.inverse(), 4.0)) continue;
    return X_WP * X_PC;
  }
}

inline double PositionError(const Pose3& a, const Pose3& b) {
  return (a.translation() - b.translation()).norm();
}
inline double OrientationErrorDeg(const Pose3& a, const Pose3& b) {
  return RadToDeg(RotationAngle(a.linear().transpose() * b.linear()));
}

inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
inline double Max(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

/// Fixture: one scenario (VisionScenario) and one renderer, with its GL context, per suite.
class RenderingTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(VisionScenario());
    renderer_ = new Renderer(*scenario_);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete scenario_;
  }
  static cv::Mat Gray(const SceneState& scene) {
    cv::Mat g;
    cv::cvtColor(renderer_->Render(scene), g, cv::COLOR_BGR2GRAY);
    return g;
  }
  inline static Scenario* scenario_ = nullptr;
  inline static Renderer* renderer_ = nullptr;
};

}  // namespace valvesim::testing
