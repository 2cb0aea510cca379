#pragma once
// The forward camera: pinhole intrinsics (exact: the renderer builds its projection from them)
// and the mount on the vehicle. Camera frame C is OpenCV's (x right, y down, z forward).
#include <string>

#include "core/frames.hpp"
#include "core/serialize.hpp"

namespace valvesim {

struct CameraParams {
  // "render": OSMesa image + vision pipeline; "model": detections drawn from a noise model of
  // the true relative pose (fast sweeps, no pixels); "off": no camera at all.
  std::string mode = "render";
  double rate_hz = 10.0;
  int width_px = 640;
  int height_px = 480;
  double fx_px = 515.97;
  double fy_px = 514.68;
  double cx_px = 320.0;
  double cy_px = 240.0;
  Vec3 mount_position_B_m = Vec3(0.55, 0.0, 0.15);  // optical centre in B
  double tilt_down_deg = 5.0;  // optical axis below x_B: the whole panel in view at the hover
  double near_m = 0.05;
  double far_m = 30.0;
  double image_noise_std = 0.0;  // seeded Gaussian noise on 8-bit intensities
  double blur_sigma_px = 0.0;    // Gaussian blur (0 = none)
  // Noise of the "model" mode's detections: the panel's centre displaced by
  // model_position_noise_m per axis and the panel turned about its own centre by
  // model_yaw_noise_deg per axis (sim/detection_model.hpp), whatever its distance.
  // Calibrated on the rendered pipeline, whose median errors are 2-3 mm and 0.5 deg between
  // 0.7 and 2.5 m (tests/vision): 4 mm per axis keeps the model a little pessimistic.
  double model_position_noise_m = 0.004;
  double model_yaw_noise_deg = 0.5;
  // Underwater look of the rendered image. Light from a surface point reaches the camera
  // attenuated by exp(-attenuation_per_m d) and is replaced by water_rgb (backscatter/fog).
  Vec3 water_rgb = Vec3(0.05, 0.22, 0.26);  // linear 0..1, also the colour of open water
  double attenuation_per_m = 0.12;
  double ambient = 0.45;         // diffuse daylight from above, 0..1
  double lamp_intensity = 0.75;  // the vehicle's lamps, at the camera, 0..1
  double lamp_cone_deg = 50.0;   // lamp half-angle around the optical axis
  double seabed_depth_m = 9.0;   // seabed plane, z_W (NED, down), m

  template <class A>
  void Serialize(A* a) {
    a->Visit("mode", &mode,
             {.doc = "render (OSMesa + vision), model (noisy true pose, no pixels) or off",
              .one_of = {"render", "model", "off"}});
    a->Visit("rate_hz", &rate_hz,
             {.doc = "frame rate, Hz", .min = 0.0, .max = 100.0, .exclusive_min = true});
    a->Visit("width_px", &width_px, {.doc = "image width, px", .min = 16, .max = 4096});
    a->Visit("height_px", &height_px, {.doc = "image height, px", .min = 16, .max = 4096});
    // 1e5 px: a field of view of 2.3 deg across the largest image; beyond, no panel fits.
    a->Visit("fx_px", &fx_px, {.doc = "focal length x, px", .min = 1.0, .max = 1e5});
    a->Visit("fy_px", &fy_px, {.doc = "focal length y, px", .min = 1.0, .max = 1e5});
    a->Visit("cx_px", &cx_px, {.doc = "principal point x, px"});
    a->Visit("cy_px", &cy_px, {.doc = "principal point y, px"});
    a->Visit("mount_position_B_m", &mount_position_B_m, {.doc = "optical centre in B, m"});
    a->Visit("tilt_down_deg", &tilt_down_deg,
             {.doc = "optical axis pitched below x_B, deg", .min = -90.0, .max = 90.0});
    a->Visit("near_m", &near_m, {.doc = "near clipping plane, m", .min = 0.001, .max = 100.0});
    a->Visit("far_m", &far_m, {.doc = "far clipping plane, m", .min = 0.1, .max = 10000.0});
    a->Visit("image_noise_std", &image_noise_std,
             {.doc = "Gaussian noise std on 8-bit intensities", .min = 0.0, .max = 128.0});
    // 20 px: a 121 px kernel, already a featureless image; the cost grows with the kernel.
    a->Visit("blur_sigma_px", &blur_sigma_px,
             {.doc = "Gaussian blur sigma, px", .min = 0.0, .max = 20.0});
    a->Visit("model_position_noise_m", &model_position_noise_m,
             {.doc = "model mode: panel position noise std, m", .min = 0.0});
    a->Visit("model_yaw_noise_deg", &model_yaw_noise_deg,
             {.doc = "model mode: panel yaw noise std, deg", .min = 0.0});
    a->Visit("water_rgb", &water_rgb,
             {.doc = "water colour (fog and background), linear RGB 0..1", .min = 0.0, .max = 1.0});
    a->Visit("attenuation_per_m", &attenuation_per_m,
             {.doc = "light attenuation along the line of sight, 1/m", .min = 0.0, .max = 5.0});
    a->Visit("ambient", &ambient, {.doc = "ambient light, 0..1", .min = 0.0, .max = 2.0});
    a->Visit("lamp_intensity", &lamp_intensity,
             {.doc = "lamp at the camera, 0..1", .min = 0.0, .max = 2.0});
    a->Visit("lamp_cone_deg", &lamp_cone_deg,
             {.doc = "lamp half-angle about the optical axis, deg", .min = 1.0, .max = 90.0});
    a->Visit("seabed_depth_m", &seabed_depth_m, {.doc = "seabed plane depth z_W, m"});
    a->Check(near_m < far_m, "far_m", "far_m > near_m",
             [&] { return Got("far_m", far_m, "<=", "near_m", near_m); });
    a->Check(0.0 <= cx_px && cx_px <= width_px, "cx_px",
             "a principal point in the image (0 <= cx_px <= width_px)",
             [&] { return Got("cx_px", cx_px, "vs", "width_px", width_px); });
    a->Check(0.0 <= cy_px && cy_px <= height_px, "cy_px",
             "a principal point in the image (0 <= cy_px <= height_px)",
             [&] { return Got("cy_px", cy_px, "vs", "height_px", height_px); });
  }

  /// R_BC: z_C along x_B pitched down by tilt_down_deg, x_C along y_B.
  Mat3 R_BC() const;
  Pose3 X_BC() const;
  /// Pinhole intrinsic matrix [fx 0 cx; 0 fy cy; 0 0 1], px.
  Mat3 K() const;
};

}  // namespace valvesim
