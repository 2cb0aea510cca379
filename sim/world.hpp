#pragma once
// The physical world, simulated with Bullet's Featherstone multibody solver (double precision):
//   - the Girona500 as the floating base of one btMultiBody, the ECA 5E arm as its 4 revolute
//     links (sim/vehicle_multibody.hpp), joint servos and limits (sim/arm_servos.hpp), a
//     two-jaw gripper with a grasp constraint (sim/gripper.hpp, sim/grasp.hpp);
//   - hydrostatics, damping on the velocity relative to the current, added mass
//     (core/hydrodynamics.hpp) and five lagged thrusters (sim/thrusters.hpp);
//   - the valve panel: a fixed-base multibody whose links are the valves, with breakaway and
//     viscous friction and optional end stops (sim/panel_multibody.hpp);
//   - scheduled pushes and the water current (sim/perturbations.hpp);
//   - collisions of vehicle, arm and jaws with panel and valves (sim/contacts.hpp).
// Bullet runs in W (NED) with its gravity off; every weight and buoyancy is applied explicitly.
//
// Frames and units: W NED, B body (x forward, y starboard, z down, origin at the hull's centre
// of buoyancy), A arm base, E tool centre point, V_k valve k (core/frames.hpp). SI units.
//
// One physics step is, in this order (sim/simulation.cpp's stages):
//   ApplyPerturbations()  pushes and current for the step (events "perturbation_*", "current_*")
//   ApplyHydrodynamics()  thruster lag, buoyancy, weights, damping, pushes, valve friction
//   StepPhysics()         jaws and grasp, the Bullet step, contacts (events)
// Commands (thrusters, joint targets, gripper) hold until changed and act from the next step.
//
// Events (DrainEvents; data keys in brackets):
//   vehicle_trim        t = 0, when trim_for_arm [cg_x_B_m, cg_y_B_m, cg_z_B_m]
//   perturbation_start  [index, kind (force|impulse), frame, force_N_x.. or impulse_Ns_x..,
//                        duration_s]; perturbation_end [index]
//   current_start       t = 0 [model, velocity_W_m_s_x..]; current_step [velocity_W_m_s_x..]
//   camera_occlusion_start [index, duration_s]; camera_occlusion_end [index]
//   thruster_failure    [index, thruster, name, thrust_factor]
//   gripper_close, gripper_open [gap_m]
//   grasp               [valve, position_error_m, angle_error_deg, approach_error_deg,
//                        bar_error_deg, message, valve_angle_deg]
//   grasp_failed        [same errors, failed (position|angle), position_tolerance_m,
//                        angle_tolerance_deg, message]
//   release             [valve, valve_angle_deg]
//   contact             [part, with, impulse_Ns]; contact_end [part, with, peak_impulse_Ns,
//                        duration_s]  (sim/contacts.hpp)
// The model (the Scenario) is immutable and must outlive the World; the World holds all state.
// Deterministic: the same scenario gives bit-identical states (no clock, seeded streams).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/arm_kinematics.hpp"
#include "core/frames.hpp"
#include "core/scenario.hpp"
#include "core/scene.hpp"
#include "core/thruster_allocation.hpp"
#include "sim/grasp.hpp"
#include "sim/run_observer.hpp"

namespace valvesim {

/// True kinematic state of the vehicle, for sensors, metrics and tests.
struct VehicleState {
  Pose3 X_WB = Pose3::Identity();  // pose of the body frame B (origin at the buoyancy centre)
  Vec3 v_WB_W = Vec3::Zero();      // velocity of the B origin, W axes, m/s
  Vec3 w_WB_W = Vec3::Zero();      // angular velocity, W axes, rad/s
  /// Body-frame linear velocity (u, v, w), m/s.
  Vec3 v_WB_B() const { return X_WB.linear().transpose() * v_WB_W; }
  /// Body-frame angular velocity (p, q, r), rad/s.
  Vec3 w_WB_B() const { return X_WB.linear().transpose() * w_WB_W; }
};

/// Contact statistics between the robot (vehicle, arm, jaws) and the panel and valves. An
/// impulse is the sum of the normal impulses of one pair of parts in one physics step.
struct ContactStats {
  double max_impulse_Ns = 0.0;            // largest so far
  double last_step_max_impulse_Ns = 0.0;  // largest in the last step
  std::int64_t events = 0;                // "contact" events so far
  int pairs_in_contact = 0;               // pairs with any impulse in the last step
};

/// A pair of a robot part and a panel part whose collision shapes touch or overlap.
struct TouchingPair {
  std::string part;          // "vehicle", "arm_slew", ..., "arm_wrist" (with the jaws)
  std::string with;          // "panel", "valve_0", ...
  double penetration_m = 0;  // deepest overlap of the pair's contact points (>= 0)
};

class World {
 public:
  /// Builds everything at the scenario's initial state. Precondition: the scenario passed
  /// ValidateScenario (the loader ensures it); aborts on broken invariants. The World keeps a
  /// reference to the scenario, which must outlive it (a temporary cannot bind).
  explicit World(const Scenario& scenario);
  explicit World(Scenario&&) = delete;
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // --- stages of one physics step, in this order ---
  void ApplyPerturbations();
  void ApplyHydrodynamics();
  void StepPhysics();
  /// All three.
  void Step();

  // --- commands ---
  /// Thruster commands in [-1, 1] (clamped), in VehicleParams::thrusters order; thrust of
  /// thruster i settles at max_thrust_N * u |u| along its direction_B (positive u pushes the
  /// vehicle along direction_B). Precondition: u.size() == num_thrusters().
  void SetThrusterCommands(std::span<const double> u);
  /// Body wrench (X, Y, Z, N) about the B origin, B axes (N, N m), through the allocation
  /// (core/thruster_allocation.hpp): sets the thruster commands. Returns the saturation scale.
  AllocationResult RequestBodyWrench(const Wrench4& tau_B);
  /// Joint position targets (rad; slew, elevation, elbow, roll) with rate feed-forward (rad/s).
  void SetJointTargets(const ArmJoints& q_rad, const ArmJoints& qd_ff_rad_s = ArmJoints::Zero());
  /// Joint rate targets (rad/s), no position hold.
  void SetJointVelocityTargets(const ArmJoints& qd_rad_s);
  /// Gripper: start closing / opening (the result comes as events and in gripper()).
  void CloseGripper();
  void OpenGripper();
  /// An external force (W axes, N) at the B origin for the next step only (tests, tools).
  void AddExternalForce_W(const Vec3& f_W);
  /// An external torque about z_V (N m) on valve k for the next step only (tests).
  void AddValveTorque(int k, double torque_Nm);

  // --- true state ---
  std::int64_t step_index() const;
  double time_s() const;
  VehicleState vehicle() const;
  ArmJoints joint_angles() const;  // rad
  ArmJoints joint_rates() const;   // rad/s
  /// Tool centre point E in W, from the simulated wrist (equals X_WB * X_BA * X_AE(q)).
  Pose3 X_WE() const;
  int num_valves() const;
  double valve_angle_rad(int k) const;  // cross-bar angle from x_P about z_P (continuous)
  double valve_rate_rad_s(int k) const;
  Pose3 X_WV(int k) const;  // valve frame V_k in W at its present angle
  const GripperStatus& gripper() const;
  /// The grasp test on the present poses, without acting (sim/grasp.hpp).
  GraspCheck CheckGrasp() const;
  int num_thrusters() const;
  std::span<const double> thruster_commands() const;
  std::span<const double> thrusts_N() const;  // thrust acting now, N
  Vec3 current_W() const;                     // water velocity in the last step, m/s
  /// Whether the camera sees nothing in this step (scenario.camera_occlusions).
  bool camera_occluded() const;
  const ContactStats& contact_stats() const;
  /// Gauss-Seidel iterations the last step ran with sim.solver "gauss_seidel" or "hybrid": <=
  /// sim.solver_iterations, fewer once the warm-started rows meet the residual threshold
  /// (sim/constraint_solvers.hpp); 0 with "direct", and with "hybrid" while the jaws hold.
  int solver_iterations_last_step() const;
  /// Steps the direct solve was wanted on but handed to Gauss-Seidel so far (0 with
  /// "gauss_seidel").
  int solver_fallbacks() const;
  /// What the camera sees now (true state), for the renderer.
  SceneState scene_state() const;
  /// The robot parts that touch the panel or a valve now: runs the collision detection on the
  /// present poses (it changes nothing a step depends on only on a World not yet stepped, which
  /// is what callers use it for: checking the initial state).
  std::vector<TouchingPair> TouchingPairs();
  /// Moves the pending events (in time order) to the end of `out`.
  void DrainEvents(std::vector<Event>* out);

  // --- mass and hydrostatics facts (constant) ---
  double weight_N() const;           // vehicle + arm
  double buoyancy_N() const;         // hull + arm links
  Vec3 centre_of_gravity_B() const;  // the vehicle's G in use (after trim), B
  double inertial_mass_kg() const;   // rigid + added + arm links
  /// Centre of the inertial masses (hull rigid + added mass, arm links), W, m.
  Vec3 system_com_W() const;
  /// Linear momentum of the same masses, W, kg m/s.
  Vec3 system_momentum_W() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace valvesim
