#pragma once
// Parameters of the dynamic movement primitive (core/dmp.hpp): Kormushev et al. (2011) as the
// paper's authors coded it (DESIGN.md, "Reference numbers"), plus the documented choices of
// this implementation. Scenario section "dmp"; immutable after load. Cross-field constraints
// are checked by DmpParamIssues (core/dmp.hpp), which ValidateScenario and LearnDmp both call.
#include <string>

#include "core/serialize.hpp"

namespace valvesim {

struct DmpParams {
  // --- Model (paper Sec. II-A) ---
  int num_basis = 30;  // K Gaussians, equally spaced in phase time (the paper says 25)
  double kp = 60.0;    // stiffness of the learning targets y = xdd/kp + xd kv/kp + x, 1/s^2
  double kv = 5.0;     // damping kV, 1/s (under-damped, as the authors had it)
  std::string kv_mode = "fixed";      // "fixed": kv; "critical": kv = 2 sqrt(kp)
  std::string stiffness = "learned";  // "learned": per-attractor K_i^P; "scalar": K_i^P = kp I
  double kp_min = 5.0;  // learned stiffness eigenvalues are rescaled into [kp_min, kp_max]
  double kp_max = 65.0;
  double regularization = 1e-3;     // added to each residual covariance before inversion
  bool refit_attractors = true;     // re-solve mu_i for the learned K_i^P (see core/dmp.hpp)
  bool pin_goal = true;             // last attractor = the demonstrations' mean end pose
  double alpha = 1.0;               // canonical decay s' = -alpha s, 1/s
  double variance_factor = 0.8;     // Gaussian variance in time = variance_factor * T / K, s^2
  std::string orientation = "rpy";  // "rpy": Euler angles as 3 more variables; "quaternion"

  // --- Preprocessing of the demonstrations ---
  int num_samples = 500;     // each demonstration is resampled to this many points
  int smoothing_points = 5;  // centred moving average before each differentiation (1: off)

  // --- Reproduction ---
  double max_substep_s = 0.01;  // Step(dt) integrates in substeps no longer than this, s
  std::string phase = "time";   // "time": s' = -alpha s; "stopping": slowed by tracking error
  double phase_stop_gain_per_m2 = 400.0;  // alpha_e in s' = -alpha s / (1 + alpha_e e^2), 1/m^2
  double phase_stop_rotation_weight_m_per_rad = 0.1;  // e^2 = |dp|^2 + (w |dtheta|)^2, m/rad

  template <class A>
  void Serialize(A* a) {
    a->Visit("num_basis", &num_basis,
             {.doc = "number K of Gaussians equally spaced in phase time (>= 2; at most 500: "
                     "learning solves a num_samples x K least-squares problem)",
              .min = 0,
              .max = 500});
    a->Visit("kp", &kp,
             {.doc = "stiffness of the learning targets and of stiffness \"scalar\", 1/s^2",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("kv", &kv, {.doc = "damping kV (kv_mode \"fixed\"), 1/s", .min = 0.0});
    a->Visit(
        "kv_mode", &kv_mode,
        {.doc = "\"fixed\": kv; \"critical\": kv = 2 sqrt(kp)", .one_of = {"fixed", "critical"}});
    a->Visit("stiffness", &stiffness,
             {.doc = "\"learned\": per-attractor K_i^P from the residual covariance, rescaled "
                     "into [kp_min, kp_max]; \"scalar\": kp I",
              .one_of = {"learned", "scalar"}});
    a->Visit(
        "kp_min", &kp_min,
        {.doc = "smallest learned stiffness eigenvalue, 1/s^2", .min = 0.0, .exclusive_min = true});
    a->Visit(
        "kp_max", &kp_max,
        {.doc = "largest learned stiffness eigenvalue, 1/s^2", .min = 0.0, .exclusive_min = true});
    a->Visit("regularization", &regularization,
             {.doc = "added to each residual covariance (x I) before inversion, m^2 and rad^2",
              .min = 0.0});
    a->Visit("refit_attractors", &refit_attractors,
             {.doc = "re-solve the attractors for the learned stiffness so the reproduction "
                     "follows the demonstrations' mean (the authors kept the kp fit)"});
    a->Visit("pin_goal", &pin_goal,
             {.doc = "fix the last attractor at the demonstrations' mean end pose, so the "
                     "reproduction converges there once the phase has run out"});
    a->Visit(
        "alpha", &alpha,
        {.doc = "canonical system decay s' = -alpha s, 1/s", .min = 0.0, .exclusive_min = true});
    a->Visit("variance_factor", &variance_factor,
             {.doc = "Gaussian variance in time = variance_factor * T / K (T: mean duration), s^2",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("orientation", &orientation,
             {.doc = "\"rpy\": roll, pitch, yaw as three more variables (the paper); "
                     "\"quaternion\": geodesic orientation error log(q_mu q^-1)",
              .one_of = {"rpy", "quaternion"}});
    a->Visit("num_samples", &num_samples,
             {.doc = "points each demonstration is resampled to over its duration (at most "
                     "20000: 80 MB of basis matrix with the most Gaussians)",
              .min = 0,
              .max = 20000});
    a->Visit("smoothing_points", &smoothing_points,
             {.doc = "width of the centred moving average applied before each finite "
                     "difference (odd; 1: no smoothing)",
              .min = 1});
    a->Visit("max_substep_s", &max_substep_s,
             {.doc = "longest integration substep of the reproduction, s",
              .min = 0.0,
              .max = 0.1,
              .exclusive_min = true});
    a->Visit("phase", &phase,
             {.doc = "\"time\": plain canonical decay; \"stopping\": the phase slows while the "
                     "tracking error is large",
              .one_of = {"time", "stopping"}});
    a->Visit("phase_stop_gain_per_m2", &phase_stop_gain_per_m2,
             {.doc = "alpha_e in s' = -alpha s / (1 + alpha_e e^2), 1/m^2", .min = 0.0});
    a->Visit("phase_stop_rotation_weight_m_per_rad", &phase_stop_rotation_weight_m_per_rad,
             {.doc = "weight w of the orientation error in e^2 = |dp|^2 + (w dtheta)^2, m/rad",
              .min = 0.0});
  }
};

}  // namespace valvesim
