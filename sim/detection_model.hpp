#pragma once
// The no-camera detector (camera.mode == "model"): panel detections drawn from a noise model of
// the TRUE relative pose, for fast sweeps without pixels. Same PanelDetection contract as the
// vision pipeline, with a covariance that matches the noise actually drawn. Results obtained
// with it say nothing about the vision pipeline; the run summary must say the model was used.
//
// Visible = the panel centre is in front of the camera (z_C > near_m), projects inside the
// image, lies within sensors.detection_model.max_range_m, and the panel faces the camera
// (view ray within max_incidence_deg of the panel normal). The arm does not occlude anything.
// Noise (detection convention, core/detection.hpp): X_CP_true = exp(dtheta) X_CP + dp, with
// dp ~ N(0, model_position_noise_m^2 I) and dtheta ~ N(0, model_yaw_noise_deg^2 I) in C axes,
// cov_CP = diag of the same. Handle angles: true + N(0, valve_angle_noise_deg^2), modulo pi,
// for each valve whose cross-bar centre projects inside the image.
// Optional: dropouts (visible but undetected) and outliers (a wrong pose, offset by
// outlier_offset_m in a random direction and turned by +-outlier_yaw_deg about y_C, carrying
// the nominal covariance), to exercise the navigation's gates. Stream: Rng(seed,
// "detection_model"); one fixed number of draws per call so the sequence is reproducible.
#include <optional>
#include <span>

#include "core/detection.hpp"
#include "core/rng.hpp"
#include "core/scenario.hpp"

namespace valvesim {

class DetectionModel {
 public:
  /// Copies camera, panel and sensors.detection_model parameters (any camera.mode).
  explicit DetectionModel(const Scenario& scenario);

  /// One camera tick with the vehicle at X_WB (true) and the true handle angles (per panel
  /// valve, rad; fewer entries: the rest are not reported). Returns false (and leaves `out`
  /// unspecified) when the panel is not visible or the detection dropped out. Reuses out's
  /// storage: no allocation once out->valve_angle_rad has held the panel's valves.
  bool Detect(const Pose3& X_WB, std::span<const double> valve_angle_rad, PanelDetection* out);
  /// The same, returning a fresh detection (allocates).
  std::optional<PanelDetection> Detect(const Pose3& X_WB, std::span<const double> valve_angle_rad);

  /// The visibility rule alone (no noise, no random draws).
  bool Visible(const Pose3& X_WB) const;
  /// True X_CP of the vehicle pose X_WB.
  Pose3 TrueX_CP(const Pose3& X_WB) const;
  /// Whether the last Detect returned an injected outlier (for tests and metrics).
  bool last_was_outlier() const { return last_was_outlier_; }

 private:
  bool InImage(const Vec3& p_C) const;

  CameraParams camera_;
  PanelParams panel_;
  DetectionModelParams params_;
  Pose3 X_BC_;
  Pose3 X_WP_;
  Rng rng_;
  bool last_was_outlier_ = false;
};

}  // namespace valvesim
