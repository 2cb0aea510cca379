#pragma once
// Navigation sensors: their parameters (rates, noise, dropouts) and the samples they produce.
// sim/sensors.hpp draws the samples from the true state; core/ekf_slam.hpp consumes them.
// Rates must divide the physics rate exactly (ValidateScenario checks it). Every sensor sits at
// the B origin (no lever arm); noise is white and Gaussian, one seeded stream per sensor.
#include <optional>

#include "core/frames.hpp"
#include "core/serialize.hpp"

namespace valvesim {

struct ImuParams {
  double rate_hz = 100.0;
  // White orientation noise: a small rotation vector in W with this std on each axis (to first
  // order the same as independent roll, pitch and yaw noise at small roll and pitch).
  double orientation_noise_deg = 0.1;
  double angular_rate_noise_deg_s = 0.05;  // per-axis white noise on the body angular rate

  template <class A>
  void Serialize(A* a) {
    a->Visit("rate_hz", &rate_hz, {.doc = "sample rate, Hz", .min = 0.0, .exclusive_min = true});
    a->Visit("orientation_noise_deg", &orientation_noise_deg,
             {.doc = "orientation noise std per axis (small rotation in W), deg",
              .min = 0.0,
              .max = 10.0});
    a->Visit("angular_rate_noise_deg_s", &angular_rate_noise_deg_s,
             {.doc = "body angular rate noise std per axis, deg/s", .min = 0.0});
  }
};

struct DvlParams {
  double rate_hz = 5.0;
  double velocity_noise_m_s = 0.01;  // per-axis std of the body velocity
  double dropout_probability = 0.0;  // chance a sample is missing (lost bottom lock)

  template <class A>
  void Serialize(A* a) {
    a->Visit("rate_hz", &rate_hz, {.doc = "sample rate, Hz", .min = 0.0, .exclusive_min = true});
    a->Visit("velocity_noise_m_s", &velocity_noise_m_s,
             {.doc = "body-velocity noise std per axis, m/s", .min = 0.0});
    a->Visit("dropout_probability", &dropout_probability,
             {.doc = "probability a sample is missing", .min = 0.0, .max = 1.0});
  }
};

struct DepthParams {
  double rate_hz = 10.0;
  double noise_m = 0.02;

  template <class A>
  void Serialize(A* a) {
    a->Visit("rate_hz", &rate_hz, {.doc = "sample rate, Hz", .min = 0.0, .exclusive_min = true});
    a->Visit("noise_m", &noise_m, {.doc = "depth noise std, m", .min = 0.0});
  }
};

// The no-camera detection model (camera.mode == "model", sim/detection_model.hpp): when the
// panel counts as visible, and how often detections go missing or wrong. Its pose noise is
// camera.model_position_noise_m and camera.model_yaw_noise_deg.
struct DetectionModelParams {
  double max_range_m = 3.0;            // panel centre farther than this from the camera: unseen
  double max_incidence_deg = 60.0;     // view ray to panel normal; more oblique: unseen
  double dropout_probability = 0.0;    // a visible panel still goes undetected
  double outlier_probability = 0.0;    // a detection carries a wrong pose (for gating tests)
  double outlier_offset_m = 0.5;       // position error of an outlier, m
  double outlier_yaw_deg = 30.0;       // heading error of an outlier, deg
  double valve_angle_noise_deg = 1.0;  // handle-angle noise std, deg

  template <class A>
  void Serialize(A* a) {
    a->Visit("max_range_m", &max_range_m,
             {.doc = "max camera-to-panel-centre distance for a detection, m",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("max_incidence_deg", &max_incidence_deg,
             {.doc = "max angle between the view ray and the panel normal, deg",
              .min = 0.0,
              .max = 90.0});
    a->Visit("dropout_probability", &dropout_probability,
             {.doc = "probability a visible panel is not detected", .min = 0.0, .max = 1.0});
    a->Visit("outlier_probability", &outlier_probability,
             {.doc = "probability a detection has a wrong pose", .min = 0.0, .max = 1.0});
    a->Visit("outlier_offset_m", &outlier_offset_m,
             {.doc = "position error of an outlier detection, m", .min = 0.0});
    a->Visit("outlier_yaw_deg", &outlier_yaw_deg,
             {.doc = "heading error of an outlier detection, deg", .min = 0.0, .max = 180.0});
    a->Visit("valve_angle_noise_deg", &valve_angle_noise_deg,
             {.doc = "measured handle-angle noise std, deg", .min = 0.0});
  }
};

struct SensorParams {
  ImuParams imu;
  DvlParams dvl;
  DepthParams depth;
  DetectionModelParams detection_model;

  template <class A>
  void Serialize(A* a) {
    a->Visit("imu", &imu, {.doc = "orientation and angular rate (used directly)"});
    a->Visit("dvl", &dvl, {.doc = "Doppler velocity log: body velocity"});
    a->Visit("depth", &depth, {.doc = "pressure depth"});
    a->Visit("detection_model", &detection_model,
             {.doc = "camera.mode model: panel visibility, dropouts, outliers"});
  }
};

// ---- Samples: what a sensor reports at one instant (time stamp = step * physics_dt_s). ----

struct ImuSample {
  double t_s = 0.0;
  Mat3 R_WB = Mat3::Identity();  // measured orientation of B in W
  Vec3 w_WB_B = Vec3::Zero();    // measured angular velocity of B, B axes, rad/s
};

struct DvlSample {
  double t_s = 0.0;
  Vec3 v_WB_B = Vec3::Zero();  // measured velocity of the B origin over the ground, B axes, m/s
};

struct DepthSample {
  double t_s = 0.0;
  double z_W_m = 0.0;  // measured depth of the B origin (= its z in W, NED), m
};

/// The fresh samples of one physics step: a sensor that was not due (or dropped out) is empty.
struct SensorReadings {
  std::optional<ImuSample> imu;
  std::optional<DvlSample> dvl;
  std::optional<DepthSample> depth;
};

}  // namespace valvesim
