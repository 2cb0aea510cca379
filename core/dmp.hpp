#pragma once
// Dynamic movement primitive of Kormushev, Calinon and Caldwell (2011), extended by the paper
// (Sec. II) to six variables: the position and orientation of the end-effector E relative to
// the valve frame V. Learning is batch least squares over all demonstrations; reproduction is
// a stateful generator for the closed loop (DmpReproducer) or a batch Rollout.
//
// Model (K Gaussians, phase time tau, x = [p_VE_V_m; rpy_VE_rad]):
//   canonical system   s' = -alpha s, s(0) = 1, tau = -ln(s) / alpha (phase time, s)
//   weights            h_i(tau) = N(tau; c_i, var) / sum_j N(tau; c_j, var), c_i = i T/(K-1),
//                      var = variance_factor * T / K (s^2); T = mean demonstration duration
//   acceleration       xdd = sum_i h_i(tau) [K_i^P (mu_i - x) - kv xd]              (paper Eq. 1)
// With orientation "quaternion" the orientation error mu_i - x is the rotation vector
// log(R_mu_i R_VE^T) (in V) and the orientation velocity is the angular velocity of E in V.
//
// Learning (LearnDmp), in order:
//  1. Each demonstration is unwrapped (UnwrapDemonstration), shifted by whole turns so that it
//     starts within pi of the first one, and resampled by linear interpolation to
//     num_samples points over its own duration. Every demonstration is then time-normalised
//     to the common duration T = mean duration: sample k sits at tau_k = k T / (N - 1).
//  2. Velocities and accelerations by central differences (one-sided at the ends) on that
//     grid, each preceded by a centred moving average of smoothing_points samples (the window
//     shrinks symmetrically at the ends, so the end points are kept).
//  3. Attractors: least squares  sum_i h_i(tau_k) mu_i = y_k  over every sample of every
//     demonstration, with y = x + xd kv/kp + xdd/kp (the trajectory with scalar stiffness kp).
//     pin_goal fixes mu_K at the mean end pose instead of fitting it: the fit is free to put the
//     last attractor off the goal, and once the phase runs out only that attractor remains.
//  4. Stiffness "learned": per attractor, the h_i-weighted covariance S_i of the residuals
//     y - mu_i over all samples; W_i = (S_i + regularization I)^-1; the eigenvalues of all W_i
//     together are mapped linearly from [min, max] onto [kp_min, kp_max] (all equal: kp,
//     clamped into the range); K_i^P = V_i diag(mapped) V_i^T. "scalar": K_i^P = kp I.
//  5. refit_attractors (learned stiffness only): the attractors are re-solved for the learned
//     stiffness, i.e. least squares of  sum_i h_i K_i^P mu_i = xdd + kv xd + (sum_i h_i K_i^P) x,
//     so that the mean demonstration is (nearly) a solution of the reproduction dynamics.
//     Without it (the authors' code) a lower learned stiffness makes the reproduction lag.
// In "quaternion" mode the orientation enters steps 1-5 as the rotation vector relative to
// the mean end orientation, r = log(R_VE R_goal^T), and its finite-difference derivatives
// stand for the angular velocity and acceleration (exact at the goal, first order nearby).
//
// Determinism: no clocks, no randomness; the same inputs give bit-identical models and
// reproductions.
#include <string>
#include <vector>

#include "core/demonstration.hpp"
#include "core/dmp_model.hpp"
#include "core/frames.hpp"

namespace valvesim {

using Mat6 = Eigen::Matrix<double, 6, 6>;

/// A learned DMP. Poses are x = [p_VE_V_m (m); rpy_VE_rad (rad)], as in Demonstration.
struct DmpModel {
  DmpParams params;               // the parameters it was learned with
  double duration_s = 0.0;        // T: common (mean) demonstration duration, s
  double variance_s2 = 0.0;       // variance of every Gaussian in phase time, s^2
  double kv = 0.0;                // resolved damping (kv_mode applied), 1/s
  std::vector<double> centers_s;  // K Gaussian centres c_i in phase time, s
  std::vector<Vec6> attractors;   // K attractors mu_i (quaternion mode: rpy of R_mu_i)
  std::vector<Mat6> stiffness;    // K symmetric positive definite K_i^P, 1/s^2
  Vec6 start = Vec6::Zero();      // mean start pose of the demonstrations
  Vec6 goal = Vec6::Zero();       // mean end pose of the demonstrations
  // Demonstration metadata.
  std::vector<double> demo_durations_s;   // one per demonstration, s
  std::vector<std::string> demo_sources;  // Demonstration::source, one per demonstration
  std::vector<Vec6> mean_pose;            // mean demonstration pose at tau_k = k T/(N-1), k < N

  int num_basis() const { return static_cast<int>(centers_s.size()); }
};

/// A violated constraint on DmpParams: the field and a Ceres-style message
/// ("`dmp.num_basis >= 2`, got 0").
struct DmpParamIssue {
  std::string field;  // e.g. "num_basis"
  std::string message;
};

/// Every violated constraint of `p` (ranges, options, cross-field). Never throws.
std::vector<DmpParamIssue> DmpParamIssues(const DmpParams& p);

/// Learns a model from `demos` (see the file comment). Throws std::invalid_argument when the
/// parameters are invalid (all DmpParamIssues, one per line), when `demos` is empty, or when a
/// demonstration is malformed (DemonstrationProblem, naming its index and source).
DmpModel LearnDmp(const std::vector<Demonstration>& demos, const DmpParams& params);

/// Checks that a model (e.g. one just loaded) is usable: parameters valid, K >= 2 with
/// matching sizes, positive duration and variance, finite values, symmetric positive definite
/// stiffness, >= 2 mean poses. Returns a description of the first problem, or "".
std::string DmpModelProblem(const DmpModel& model);

/// The normalised weights h_i(tau_s) into h[0..K). Weights below 1e-12 of the largest are
/// exactly 0. No allocation.
void DmpBasisWeights(const DmpModel& model, double tau_s, double* h);

/// One reproduction step's output. Poses and velocities of E relative to V, in V.
struct DmpStep {
  Vec6 x = Vec6::Zero();             // desired pose: p_VE_V_m (m), rpy_VE_rad (rad, continuous)
  Vec6 xd = Vec6::Zero();            // its time derivative: m/s and rpy rates, rad/s
  Vec3 w_VE_V_rad_s = Vec3::Zero();  // desired angular velocity of E relative to V, in V
  double t_s = 0.0;                  // time since Reset, s
  double tau_s = 0.0;                // phase time (= t_s with phase "time"), s
  double s = 1.0;                    // phase s = exp(-alpha tau)
  double tracking_error_m = 0.0;     // e of the last phase-stopping update (0 without x_actual)
  bool finished = false;             // tau_s >= T: the movement has played out; stepping on holds
                                     // the pose at the goal attractor
};

/// The closed-loop generator. Owns a copy of the model; Reset and Step never allocate.
class DmpReproducer {
 public:
  /// Precondition: DmpModelProblem(model) is "" (LearnDmp and LoadDmpModel guarantee it);
  /// throws std::invalid_argument otherwise.
  explicit DmpReproducer(const DmpModel& model);

  /// Starts a reproduction at pose x0 (p_VE_V_m, rpy_VE_rad) with velocity xd0, phase s = 1.
  /// The angles of x0 are first moved by whole turns to lie within pi of the model's start.
  void Reset(const Vec6& x0, const Vec6& xd0 = Vec6::Zero());

  /// Advances by dt_s > 0 (in substeps <= params.max_substep_s; semi-implicit Euler).
  /// x_actual: the measured pose of E in V, or null. With phase "stopping" and a non-null
  /// x_actual, the phase advances at the rate 1 / (1 + alpha_e e^2), where
  /// e^2 = |p_actual - p_desired|^2 + (w theta)^2 (m^2), theta the angle between the actual and
  /// desired orientations, and p_desired the pose before this step; otherwise at rate 1.
  const DmpStep& Step(double dt_s, const Vec6* x_actual);

  /// Replaces the generator's pose and velocity (phase unchanged), e.g. to inject a
  /// perturbation or to re-synchronise with the measured pose. Angles are unwrapped near the
  /// current desired pose.
  void SetState(const Vec6& x, const Vec6& xd);

  /// Acceleration of Eq. 1 at phase time tau_s for the current state (orientation part: rpy
  /// accelerations, or angular acceleration in V in quaternion mode). No allocation.
  Vec6 Acceleration(double tau_s) const;

  const DmpStep& state() const { return out_; }
  const DmpModel& model() const { return model_; }

 private:
  void Substep(double h_s);
  void UpdateOutput();

  DmpModel model_;
  bool quaternion_ = false;
  bool stopping_ = false;
  std::vector<Vec6> k_mu_;                // K_i^P mu_i (rpy mode)
  std::vector<Eigen::Quaterniond> q_mu_;  // R_mu_i (quaternion mode)
  mutable std::vector<double> h_;         // weights scratch, size K
  Vec6 x_ = Vec6::Zero();                 // p and rpy (rpy mode; quaternion mode: rpy of q_)
  Vec6 xd_ = Vec6::Zero();                // v and rpy rates (rpy mode) or angular velocity (quat.)
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();  // R_VE (quaternion mode)
  DmpStep out_;
};

/// A batch reproduction sampled every dt_s from t = 0 to duration_s (both included).
struct DmpRollout {
  std::vector<double> t_s;
  std::vector<double> tau_s;
  std::vector<double> s;
  std::vector<Vec6> x;   // desired pose (p_VE_V_m, rpy_VE_rad)
  std::vector<Vec6> xd;  // its derivative
};

/// Reproduces the model from x0 at rest with plain time. Throws std::invalid_argument if
/// dt_s <= 0 or duration_s < 0.
DmpRollout Rollout(const DmpModel& model, const Vec6& x0, double dt_s, double duration_s);

/// RMS distance, m, between the positions p_VE_V_m[k] and the demonstrations' mean position
/// at the same phase time tau_s[k] (linear interpolation in model.mean_pose; phase times past
/// T compare with the mean end position). Aligning by phase rather than clock time means a
/// reproduction slowed by phase stopping is not counted as lagging. Throws
/// std::invalid_argument if the vectors are empty or differ in size.
double RmsToDemoMean(const DmpModel& model, const std::vector<double>& tau_s,
                     const std::vector<Vec3>& p_VE_V_m);
/// Same, for a rollout's positions.
double RmsToDemoMean(const DmpModel& model, const DmpRollout& rollout);

}  // namespace valvesim
