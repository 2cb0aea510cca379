#pragma once
// The learning report of a DMP model (core/dmp.hpp, docs/dmp.md): how well a rollout from the
// mean start follows the mean demonstration, how well the basis is conditioned, and whether
// the reproduction stays at the goal after the demonstrations' duration T (the closed loop
// keeps stepping the DMP past T until the grasp settles). A function of the model alone, so
// `valvesim learn`, `run` and `rollout` report the same numbers for the same model.
//
// Sizes: size_m is the diagonal of the bounding box of the mean demonstration's positions;
// size_deg the largest angle between the mean demonstration's orientation and the goal's.
// Orientation errors are geodesic: the angle of R_a R_b^T.
#include <array>
#include <string>

#include "core/dmp.hpp"

namespace valvesim {

struct DmpReport {
  double dt_s = 0.0;      // rollout step (the control period), s
  double size_m = 0.0;    // the movement's size (file comment), m
  double size_deg = 0.0;  // the movement's orientation extent, deg
  // Fit: the rollout from the mean start at rest, plain time, over [0, T], against the mean
  // demonstration at the same phase time.
  std::array<double, 6> fit_rms{};  // per pose coordinate: x, y, z (m), roll, pitch, yaw (rad)
  double fit_rms_m = 0.0;           // RMS position distance, m (RmsToDemoMean)
  double fit_max_m = 0.0;           // largest position distance, m
  double fit_rms_deg = 0.0;         // RMS geodesic orientation error, deg
  double fit_max_deg = 0.0;         // largest geodesic orientation error, deg
  double end_error_m = 0.0;         // |p(T) - p_goal|, m
  double end_error_deg = 0.0;       // angle between R(T) and R_goal, deg
  double end_speed_m_s = 0.0;       // |v(T)|, m/s
  // Basis and attractors.
  double condition_number = 0.0;            // 2-norm condition number of the basis matrix on the
                                            // learning grid (its free columns with pin_goal)
  double max_attractor_distance_m = 0.0;    // max_i |p(mu_i) - p_goal|, m
  double max_attractor_distance_deg = 0.0;  // max_i of the attractor's orientation distance to
                                            // the goal in learning coordinates, deg
  // After T: the same rollout continued to 2 T.
  double post_end_deviation_m = 0.0;    // max over (T, 2 T] of |p - p_goal|, m
  double post_end_deviation_deg = 0.0;  // max over (T, 2 T] of the angle to R_goal, deg
  double post_end_worst_t_s = 0.0;      // when the position deviation peaked, s
};

/// The report of `model` with a rollout at steps of dt_s > 0 (throws std::invalid_argument
/// otherwise). Precondition: DmpModelProblem(model) is "". Numbers that blow up are reported
/// as they are (inf, nan), never thrown.
DmpReport ReportOnDmp(const DmpModel& model, double dt_s);

/// "" when the model passes the checks of its parameters, else why not and what to change:
/// the condition number above params.max_condition_number, or a deviation after T above
/// params.post_end_tolerance of the movement's size (position: of size_m, plus 1 um;
/// orientation: of size_deg, plus 0.1 deg for noise).
std::string DmpReportProblem(const DmpModel& model, const DmpReport& report);

/// Geodesic angle between the orientations of two poses (p, rpy), deg.
double OrientationErrorDeg(const Vec6& a, const Vec6& b);

}  // namespace valvesim
