#pragma once
// Parameters of the dynamic movement primitive (core/dmp.hpp, docs/dmp.md): Kormushev et al.
// (2011) as the paper's authors coded it, plus the documented choices of this implementation
// (the basis width relative to the Gaussian spacing, the ridge, the end blend, the checks).
// Scenario section "dmp" (DmpSection); immutable after load. Cross-field constraints are
// checked by DmpParamIssues (core/dmp.hpp), which ValidateScenario and LearnDmp both call.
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
                        // (kp_min raised to 20 / T^2 for short movements, core/dmp.hpp)
  double kp_max = 65.0;
  double regularization = 1e-3;     // added to each residual covariance before inversion
  bool refit_attractors = true;     // re-solve mu_i for the learned K_i^P (see core/dmp.hpp)
  bool pin_goal = true;             // last attractor = the demonstrations' mean end pose
  double alpha = 1.0;               // canonical decay s' = -alpha s, 1/s
  double basis_width = 0.7;         // Gaussian standard deviation / centre spacing T/(K-1)
  double ridge = 1e-6;              // least-squares pull of mu_i toward the target at c_i
  std::string orientation = "rpy";  // "rpy": Euler angles as 3 more variables; "quaternion"

  // --- Preprocessing of the demonstrations ---
  int num_samples = 500;     // each demonstration is resampled to this many points
  int smoothing_points = 5;  // centred moving average before each differentiation (1: off)

  // --- Checks of a learned model (DmpReportProblem, core/dmp_report.hpp) ---
  double max_condition_number = 1e6;  // of the Gaussian basis on the learning grid
  double post_end_tolerance = 0.05;   // largest deviation from the goal after T / movement size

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
    a->Visit("kp_min", &kp_min,
             {.doc = "smallest learned stiffness eigenvalue, 1/s^2 (learning raises it to 20 / T^2 "
                     "for movements shorter than about 2 s)",
              .min = 0.0,
              .exclusive_min = true});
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
    a->Visit("basis_width", &basis_width,
             {.doc = "standard deviation of each Gaussian in units of the centre spacing "
                     "T/(K-1); above ~1.5 the basis becomes ill-conditioned",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("ridge", &ridge,
             {.doc = "weight of the pull of each attractor toward the learning target at its "
                     "centre, relative to the mean diagonal of the least-squares normal matrix",
              .min = 0.0});
    a->Visit("orientation", &orientation,
             {.doc = "\"rpy\": roll, pitch, yaw as three more variables (the paper); "
                     "\"quaternion\": rotation vector relative to the goal orientation",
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
    a->Visit("max_condition_number", &max_condition_number,
             {.doc = "learning refuses a basis whose condition number on the learning grid "
                     "exceeds this",
              .min = 1.0});
    a->Visit("post_end_tolerance", &post_end_tolerance,
             {.doc = "learning refuses a model whose rollout strays from the goal after the "
                     "demonstrations' end T (to 2 T) by more than this fraction of the "
                     "movement's size",
              .min = 0.0,
              .exclusive_min = true});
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

/// The scenario's "dmp" section: the parameters, and optionally a saved model to reproduce
/// instead of learning. With a model, its learned parameters apply (it was learned with
/// them) and the scenario's reproduction fields (phase, phase_stop_*, max_substep_s) replace
/// the model's, exactly as if it had been learned from this scenario.
struct DmpSection : DmpParams {
  std::string model;  // a model file (scenarios/dmp_io.hpp); empty: learn

  template <class A>
  void Serialize(A* a) {
    a->Visit("model", &model,
             {.doc = "a saved model (valvesim learn) to reproduce instead of learning from the "
                     "demonstrations, relative to the scenario file; empty: learn",
              .is_path = true});
    DmpParams::Serialize(a);
  }
};

}  // namespace valvesim
