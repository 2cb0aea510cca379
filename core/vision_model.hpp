#pragma once
// Parameters of the vision pipeline (vision/): ORB panel detection, tracking, pose and its
// covariance, Hough valve angles, and the thread counts that keep it deterministic. Pixel
// quantities refer to the camera image (CameraParams width_px x height_px).
#include "core/serialize.hpp"

namespace valvesim {

struct VisionParams {
  // --- Panel template (features computed once per run). ---
  // The template is resampled so that it looks as large as the panel seen from this distance
  // (the closest of the working range); its ORB pyramid then covers the farther views.
  double template_distance_m = 0.8;
  int template_features = 1500;
  int template_levels = 10;
  // --- ORB on each frame. ---
  int frame_features = 700;
  int frame_levels = 3;     // acquisition (no prior)
  int tracking_levels = 1;  // tracking (a prior to search around)
  double orb_scale_factor = 1.2;
  int fast_threshold = 12;
  // --- Matching and homography. ---
  double ratio = 0.8;              // Lowe ratio test on Hamming distances
  int max_hamming = 80;            // reject matches with a larger distance (of 256 bits)
  double guided_radius_px = 40.0;  // tracking: search radius around the prior's prediction
  double roi_margin = 0.25;        // tracking: ROI = predicted panel box grown by this fraction
  int min_inliers = 25;
  double ransac_threshold_px = 3.0;
  int ransac_iterations = 2000;
  // --- Pose. ---
  double max_reprojection_rms_px = 2.5;
  // The inliers' bounding box on the template over that of the template's features in view
  // (vision/detector_checks.hpp): the panel's features span 87 % of its face, so 0.29 is a
  // quarter of the face when it is all in view.
  double min_inlier_spread = 0.29;
  double pixel_sigma_floor_px = 0.5;  // lower bound of the per-point noise in the covariance
  double covariance_inflation = 4.0;  // for correlated feature errors (see panel_detector.hpp)
  // --- Valve angles. ---
  double canny_low = 40.0;
  double canny_high = 110.0;
  int hough_threshold = 12;
  double min_line_fraction = 0.5;       // min segment length / cross-bar length (on its plane)
  double max_line_offset_m = 0.012;     // segment line to cross-bar centre, on the cross-bar plane
  double max_midpoint_offset_m = 0.03;  // segment midpoint to cross-bar centre, on that plane
  // --- Determinism. ---
  int opencv_threads = 1;  // cv::setNumThreads, set when the pipeline is built
  int render_threads = 1;  // LP_NUM_THREADS for llvmpipe (read once per process)

  template <class A>
  void Serialize(A* a) {
    a->Visit("template_distance_m", &template_distance_m,
             {.doc = "template resampled to the panel's size at this distance, m", .min = 0.1});
    a->Visit("template_features", &template_features,
             {.doc = "ORB features on the template", .min = 50, .max = 20000});
    a->Visit("template_levels", &template_levels,
             {.doc = "ORB pyramid levels on the template", .min = 1, .max = 16});
    a->Visit("frame_features", &frame_features,
             {.doc = "ORB features per frame", .min = 50, .max = 20000});
    a->Visit("frame_levels", &frame_levels,
             {.doc = "ORB pyramid levels on the frame, searching it whole (no prior)",
              .min = 1,
              .max = 16});
    a->Visit("tracking_levels", &tracking_levels,
             {.doc = "ORB pyramid levels on the frame when tracking (searching around a prior)",
              .min = 1,
              .max = 16});
    a->Visit("orb_scale_factor", &orb_scale_factor,
             {.doc = "ORB pyramid scale step", .min = 1.05, .max = 2.0});
    a->Visit("fast_threshold", &fast_threshold,
             {.doc = "FAST corner threshold", .min = 1, .max = 100});
    a->Visit("ratio", &ratio,
             {.doc = "ratio test: best / second-best Hamming distance below this",
              .min = 0.1,
              .max = 1.0});
    a->Visit("max_hamming", &max_hamming,
             {.doc = "largest accepted Hamming distance", .min = 1, .max = 256});
    a->Visit("guided_radius_px", &guided_radius_px,
             {.doc = "tracking: match search radius around where the prior puts a feature, px "
                     "(applied on the face at the panel's distance)",
              .min = 1.0});
    a->Visit("roi_margin", &roi_margin,
             {.doc = "tracking: region of interest = predicted panel box grown by this fraction",
              .min = 0.0,
              .max = 5.0});
    a->Visit("min_inliers", &min_inliers, {.doc = "homography inliers needed to detect", .min = 4});
    a->Visit("ransac_threshold_px", &ransac_threshold_px,
             {.doc = "RANSAC reprojection threshold, px", .min = 0.1});
    a->Visit("ransac_iterations", &ransac_iterations,
             {.doc = "RANSAC iterations", .min = 10, .max = 100000});
    a->Visit("max_reprojection_rms_px", &max_reprojection_rms_px,
             {.doc = "reject a pose whose inlier RMS exceeds this, px", .min = 0.1});
    a->Visit("min_inlier_spread", &min_inlier_spread,
             {.doc = "the inliers' bounding box on the template over that of the template's "
                     "features in view must reach this",
              .min = 0.0,
              .max = 1.0});
    a->Visit("pixel_sigma_floor_px", &pixel_sigma_floor_px,
             {.doc = "covariance: lower bound of the per-point image noise, px", .min = 0.0});
    a->Visit("covariance_inflation", &covariance_inflation,
             {.doc = "covariance: factor on sigma^2 (J^T J)^-1", .min = 1.0});
    a->Visit("canny_low", &canny_low, {.doc = "valve angle: Canny low threshold", .min = 0.0});
    a->Visit("canny_high", &canny_high, {.doc = "valve angle: Canny high threshold", .min = 0.0});
    a->Check(canny_low <= canny_high, "canny_high", "canny_high >= canny_low",
             [&] { return Got("canny_high", canny_high, "<", "canny_low", canny_low); });
    a->Visit("hough_threshold", &hough_threshold,
             {.doc = "valve angle: HoughLinesP accumulator threshold", .min = 1});
    a->Visit(
        "min_line_fraction", &min_line_fraction,
        {.doc = "valve angle: min segment length / cross-bar length", .min = 0.05, .max = 2.0});
    a->Visit("max_line_offset_m", &max_line_offset_m,
             {.doc = "valve angle: max distance of a segment's line from the bar centre, m",
              .min = 0.0});
    a->Visit("max_midpoint_offset_m", &max_midpoint_offset_m,
             {.doc = "valve angle: max distance of a segment's midpoint from the bar centre, m",
              .min = 0.0});
    a->Visit("opencv_threads", &opencv_threads,
             {.doc = "OpenCV threads (results do not depend on it)", .min = 1, .max = 64});
    a->Visit("render_threads", &render_threads,
             {.doc = "llvmpipe threads, LP_NUM_THREADS (pixels do not depend on it)",
              .min = 1,
              .max = 64});
  }
};

}  // namespace valvesim
