#pragma once
// A scenario: everything one run needs, as plain structs with documented defaults. It is
// loaded strictly from JSON by scenarios/ (unknown keys, wrong types, out-of-range values are
// errors), checked across fields by ValidateScenario, and written back fully resolved beside
// every result. Immutable once a run starts.
#include <cstdint>
#include <string>
#include <vector>

#include "core/arm_model.hpp"
#include "core/camera_model.hpp"
#include "core/controller_model.hpp"
#include "core/demonstration.hpp"
#include "core/dmp_model.hpp"
#include "core/navigation_model.hpp"
#include "core/panel_model.hpp"
#include "core/perturbation_model.hpp"
#include "core/sensor_model.hpp"
#include "core/serialize.hpp"
#include "core/vehicle_model.hpp"
#include "core/velocity_controller.hpp"
#include "core/vision_model.hpp"

namespace valvesim {

/// A rate that divides the physics rate 1/physics_dt_s into a whole number (>= 1) of steps.
bool DividesPhysicsRate(double physics_dt_s, double rate_hz);
/// What such a rate gives: "3 Hz (333.333 steps of 0.001 s)".
std::string RateGot(double physics_dt_s, double rate_hz);
inline constexpr const char* kRateRule =
    "a rate that divides the physics rate 1/sim.physics_dt_s into a whole number of steps (so "
    "the physics step is at most its period)";
inline constexpr double kMaxLogRows = 1e6;

struct SimParams {
  double physics_dt_s = 0.001;  // the one fixed step; every rate divides 1 / physics_dt_s
  double duration_s = 60.0;     // end of the run (the task's timeout)
  double control_rate_hz = 20.0;
  double log_rate_hz = 10.0;  // rows of trajectory.csv
  // Bullet's constraint solver (joint servos, valve friction and end stops, the grasp, contacts):
  // "gauss_seidel" iterates, each joint row starting from its impulse of the step before,
  // solver_iterations times at most; "direct" solves each step's rows exactly (Dantzig's pivoting
  // on the boxed LCP; Gauss-Seidel if that fails): 1.5x faster grasped, 1.3x in contact;
  // "hybrid" is "gauss_seidel" but "direct" while the jaws hold a valve, the closed chain
  // (vehicle - arm - valve - panel) on which Gauss-Seidel does not converge in its iterations.
  std::string solver = "hybrid";
  int solver_iterations = 30;

  template <class A>
  void Serialize(A* a) {
    a->Visit("physics_dt_s", &physics_dt_s,
             {.doc = "fixed physics step, s", .min = 1e-5, .max = 0.01});
    a->Visit("duration_s", &duration_s,
             {.doc = "simulated time limit, s", .min = 0.0, .max = 36000.0, .exclusive_min = true});
    a->Visit("control_rate_hz", &control_rate_hz,
             {.doc = "controller rate, Hz", .min = 0.0, .max = 1000.0, .exclusive_min = true});
    a->Visit(
        "log_rate_hz", &log_rate_hz,
        {.doc = "trajectory.csv row rate, Hz", .min = 0.0, .max = 1000.0, .exclusive_min = true});
    a->Visit("solver", &solver,
             {.doc = "constraint solver: gauss_seidel (iterative, warm-started), direct "
                     "(exact per step), or hybrid (gauss_seidel, direct while the jaws hold a "
                     "valve)",
              .one_of = {"hybrid", "gauss_seidel", "direct"}});
    a->Visit("solver_iterations", &solver_iterations,
             {.doc = "gauss_seidel iterations per physics step at most (joint servos, grasp, "
                     "contacts), and the direct solver's when its pivoting fails",
              .min = 1,
              .max = 1000});
    a->Check(DividesPhysicsRate(physics_dt_s, control_rate_hz), "control_rate_hz", kRateRule,
             [&] { return RateGot(physics_dt_s, control_rate_hz); });
    a->Check(DividesPhysicsRate(physics_dt_s, log_rate_hz), "log_rate_hz", kRateRule,
             [&] { return RateGot(physics_dt_s, log_rate_hz); });
    // trajectory.csv: about 1.2 kB a row (~110 numbers); 1e6 rows are 1.2 GB.
    a->Check(duration_s * log_rate_hz <= kMaxLogRows, "log_rate_hz",
             "duration_s * log_rate_hz <= 1e6 rows of trajectory.csv",
             [&] { return FormatNumber(duration_s * log_rate_hz) + " rows"; });
  }
};

/// Collisions of the vehicle, arm and jaws with the panel and its valves.
struct ContactParams {
  double friction = 0.5;  // Coulomb coefficient of every contact
  double restitution = 0.0;
  double event_impulse_Ns = 0.5;  // a contact whose impulse in one step exceeds this is an event

  template <class A>
  void Serialize(A* a) {
    a->Visit("friction", &friction, {.doc = "contact friction coefficient", .min = 0.0});
    a->Visit("restitution", &restitution, {.doc = "contact restitution", .min = 0.0, .max = 1.0});
    a->Visit("event_impulse_Ns", &event_impulse_Ns,
             {.doc = "contact impulse in one physics step above which a contact is recorded as "
                     "an event, N s",
              .min = 0.0});
  }
};

struct TaskParams {
  int valve_index = 1;                        // which valve of panel.valves to turn
  double turn_deg = 90.0;                     // how far to turn it (signed, about z_V)
  double grasp_position_tolerance_m = 0.012;  // E (between the jaws) to the grasp point V
  double grasp_angle_tolerance_deg = 12.0;    // jaws to cross-bar alignment
  double wait_for_valve_timeout_s = 20.0;     // no panel landmark by then: lost_valve
  double grasp_trigger_distance_m = 0.006;    // close when the estimated |p_VE| is below this ...
  double grasp_trigger_angle_deg = 3.0;       // ... and the estimated jaw-to-bar angle below this
  double grasp_settle_s = 0.5;                // ... for this long, once the reach has played out
  int grasp_retries = 1;                      // re-approaches after a failed or off-centre grasp
  double reach_timeout_s = 30.0;              // after the DMP played out, give up reaching then
  double reach_max_valve_std_m = 0.05;        // the reach pauses while the valve is known worse
  double turn_rate_rad_s = 0.3;               // wrist roll rate while turning
  double turn_tolerance_deg = 5.0;            // turned this close to turn_deg counts as turned
  double collision_impulse_Ns = 20.0;         // a contact impulse above this aborts: collision

  template <class A>
  void Serialize(A* a) {
    a->Visit("valve_index", &valve_index, {.doc = "index into panel.valves", .min = 0});
    a->Visit("turn_deg", &turn_deg,
             {.doc = "signed turn about z_V, deg", .min = -720.0, .max = 720.0});
    a->Visit("grasp_position_tolerance_m", &grasp_position_tolerance_m,
             {.doc = "closing the gripper grasps only within this distance, m", .min = 0.0});
    a->Visit("grasp_angle_tolerance_deg", &grasp_angle_tolerance_deg,
             {.doc = "... and within this angle of the cross-bar, deg", .min = 0.0, .max = 90.0});
    a->Visit("wait_for_valve_timeout_s", &wait_for_valve_timeout_s,
             {.doc = "abort with lost_valve if the panel is not found by then, s",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("grasp_trigger_distance_m", &grasp_trigger_distance_m,
             {.doc = "close the gripper when the estimated E-to-valve distance is below this, m",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("grasp_trigger_angle_deg", &grasp_trigger_angle_deg,
             {.doc = "... and the estimated angle between the jaws and the ideal grasp below "
                     "this, deg",
              .min = 0.0,
              .max = 90.0,
              .exclusive_min = true});
    a->Visit("reach_max_valve_std_m", &reach_max_valve_std_m,
             {.doc = "the reach pauses (vehicle and arm hold, the DMP's phase stops) while the "
                     "valve's position relative to the vehicle is known worse than this (RMS std), "
                     "and resumes below half of it; 0: never pauses, m",
              .min = 0.0});
    a->Visit("grasp_retries", &grasp_retries,
             {.doc = "after a failed grasp, or one the estimate finds off-centre, open, back off "
                     "and re-approach this many times",
              .min = 0,
              .max = 5});
    a->Visit("grasp_settle_s", &grasp_settle_s,
             {.doc = "... held for this long after the DMP has played out, s", .min = 0.0});
    a->Visit("reach_timeout_s", &reach_timeout_s,
             {.doc = "time allowed after the DMP has played out to satisfy the trigger, s",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("turn_rate_rad_s", &turn_rate_rad_s,
             {.doc = "wrist roll rate while turning the valve, rad/s",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("turn_tolerance_deg", &turn_tolerance_deg,
             {.doc = "a turn within this of turn_deg succeeds, deg", .min = 0.0, .max = 90.0});
    a->Visit("collision_impulse_Ns", &collision_impulse_Ns,
             {.doc = "a contact impulse in one step above this aborts the run (collision), N s",
              .min = 0.0,
              .exclusive_min = true});
  }
};

struct OutputParams {
  bool trajectory_csv = true;
  int save_frames_every = 0;  // write every N-th camera frame as PNG (0 = never)
  bool video = false;         // write camera.avi: every rendered camera frame (MJPEG)

  template <class A>
  void Serialize(A* a) {
    a->Visit("trajectory_csv", &trajectory_csv, {.doc = "write trajectory.csv"});
    a->Visit("save_frames_every", &save_frames_every,
             {.doc = "save every N-th camera frame as PNG with the detection, the simulated time "
                     "and the task phase drawn (0: none)",
              .min = 0});
    a->Visit("video", &video,
             {.doc = "write camera.avi: every rendered camera frame (MJPEG at camera.rate_hz) "
                     "with the detection, the simulated time and the task phase drawn; needs "
                     "camera.mode \"render\""});
  }
};

struct Scenario;

/// A rule relating several sections, as the field lists state theirs (core/serialize.hpp).
struct ScenarioRule {
  bool holds = true;
  std::string field;  // JSON pointer without the leading "/", e.g. "camera/rate_hz"
  std::string rule;   // what must hold
  std::string got;    // what was found (or "" when `rule` is the whole message)
};

/// Every rule that spans sections (rates of the sensors and the camera, the valve index, the
/// gripper on the cross-bar, thruster rank, output sizes, the DMP's own checks, ...), whether
/// it holds or not. Scenario::Serialize states them after its fields.
std::vector<ScenarioRule> CrossSectionRules(const Scenario& s);

struct Scenario {
  // "$schema": the JSON Schema the file follows, for editors; the run does not read it. The
  // loader makes a relative reference absolute and fills in the shipped schema when absent
  // (scenarios/scenario_io.hpp), so scenario.resolved.json names it too.
  std::string schema;
  std::string name = "nominal";
  std::string description;
  std::uint64_t seed = 1;
  SimParams sim;
  VehicleParams vehicle;
  VehicleControlParams vehicle_control;
  ArmParams arm;
  PanelParams panel;
  ContactParams contacts;
  TaskParams task;
  std::vector<PushParams> perturbations;
  std::vector<CameraOcclusionParams> camera_occlusions;
  std::vector<ThrusterFailureParams> thruster_failures;
  CurrentParams current;
  SensorParams sensors;
  NavigationParams navigation;
  CameraParams camera;
  VisionParams vision;
  DemonstrationSetParams demonstrations;
  DmpSection dmp;
  ControllerParams controller;
  PilotParams pilot;
  OutputParams output;

  template <class A>
  void Serialize(A* a) {
    a->Visit("$schema", &schema,
             {.doc = "the JSON Schema this file follows (a URI, or a path relative to the "
                     "file), for editors; not used by the run"});
    a->Visit("name", &name, {.doc = "scenario name"});
    a->Visit("description", &description, {.doc = "free text"});
    a->Visit("seed", &seed, {.doc = "master seed; every component derives its own stream"});
    a->Visit("sim", &sim, {.doc = "time step, duration and rates"});
    a->Visit("vehicle", &vehicle, {.doc = "Girona500 rigid body, hydrodynamics, thrusters"});
    a->Visit("vehicle_control", &vehicle_control,
             {.doc = "station keeping and body-velocity control of the vehicle"});
    a->Visit("arm", &arm, {.doc = "ECA 5E Micro arm and gripper"});
    a->Visit("panel", &panel, {.doc = "valve panel pose and valves"});
    a->Visit("contacts", &contacts, {.doc = "collisions with the panel and valves"});
    a->Visit("task", &task, {.doc = "which valve, how far, grasp tolerances"});
    a->Visit("perturbations", &perturbations, {.doc = "scheduled pushes", .max_items = 1000});
    a->Visit("camera_occlusions", &camera_occlusions,
             {.doc = "scheduled windows in which the camera sees nothing", .max_items = 1000});
    a->Visit("thruster_failures", &thruster_failures,
             {.doc = "scheduled thruster failures (zero or reduced thrust from a time on)",
              .max_items = 1000});
    a->Visit("current", &current, {.doc = "water current"});
    a->Visit("sensors", &sensors, {.doc = "navigation sensors"});
    a->Visit("navigation", &navigation, {.doc = "EKF-SLAM: process noise, gates, initial fix"});
    a->Visit("camera", &camera, {.doc = "forward camera"});
    a->Visit("vision", &vision, {.doc = "panel detector and valve-angle estimator"});
    a->Visit("demonstrations", &demonstrations,
             {.doc = "demonstration files, or how many the pilot records"});
    a->Visit("dmp", &dmp, {.doc = "dynamic movement primitive: learning and reproduction"});
    a->Visit("controller", &controller,
             {.doc = "hierarchical end-effector controller: arm and vehicle levels"});
    a->Visit("pilot", &pilot, {.doc = "simulated teleoperator recording demonstrations"});
    a->Visit("output", &output, {.doc = "optional outputs"});
    for (const ScenarioRule& r : CrossSectionRules(*this)) {
      a->Check(r.holds, r.field, r.rule, [&] { return r.got; });
    }
  }
};

/// A violated bound or rule: the JSON path it concerns and what is wrong.
using ScenarioIssue = FieldIssue;

/// Checks a scenario built in memory exactly as the loader checks a file: every field's bounds
/// and options and every rule of the field lists (core/serialize.hpp). Never throws.
std::vector<ScenarioIssue> ValidateScenario(const Scenario& s);

/// Number of physics steps per period of a task at `rate_hz` (rate must divide 1/dt exactly;
/// ValidateScenario checks it).
std::int64_t StepsPerPeriod(double physics_dt_s, double rate_hz);

}  // namespace valvesim
