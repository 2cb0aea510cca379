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
#include "core/vision_model.hpp"

namespace valvesim {

struct SimParams {
  double physics_dt_s = 0.001;   // the one fixed step; every rate divides 1 / physics_dt_s
  double duration_s = 60.0;      // end of the run (the task's timeout)
  double control_rate_hz = 20.0;
  double log_rate_hz = 10.0;     // rows of trajectory.csv

  template <class A>
  void Serialize(A* a) {
    a->Visit("physics_dt_s", &physics_dt_s,
             {.doc = "fixed physics step, s", .min = 1e-5, .max = 0.01});
    a->Visit("duration_s", &duration_s,
             {.doc = "simulated time limit, s", .min = 0.0, .max = 36000.0, .exclusive_min = true});
    a->Visit("control_rate_hz", &control_rate_hz,
             {.doc = "controller rate, Hz", .min = 0.0, .exclusive_min = true});
    a->Visit("log_rate_hz", &log_rate_hz,
             {.doc = "trajectory.csv row rate, Hz", .min = 0.0, .exclusive_min = true});
  }
};

struct TaskParams {
  int valve_index = 1;                     // which valve of panel.valves to turn
  double turn_deg = 90.0;                  // how far to turn it (signed, about z_V)
  double grasp_position_tolerance_m = 0.012;   // jaws centre to cross-bar axis
  double grasp_angle_tolerance_deg = 12.0;     // jaws to cross-bar alignment

  template <class A>
  void Serialize(A* a) {
    a->Visit("valve_index", &valve_index, {.doc = "index into panel.valves", .min = 0});
    a->Visit("turn_deg", &turn_deg, {.doc = "signed turn about z_V, deg", .min = -720.0, .max = 720.0});
    a->Visit("grasp_position_tolerance_m", &grasp_position_tolerance_m,
             {.doc = "closing the gripper grasps only within this distance, m", .min = 0.0});
    a->Visit("grasp_angle_tolerance_deg", &grasp_angle_tolerance_deg,
             {.doc = "... and within this angle of the cross-bar, deg", .min = 0.0, .max = 90.0});
  }
};

struct OutputParams {
  bool trajectory_csv = true;
  int save_frames_every = 0;   // write every N-th camera frame as PNG (0 = never)

  template <class A>
  void Serialize(A* a) {
    a->Visit("trajectory_csv", &trajectory_csv, {.doc = "write trajectory.csv"});
    a->Visit("save_frames_every", &save_frames_every,
             {.doc = "save every N-th camera frame as PNG with the detection drawn (0: none)",
              .min = 0});
  }
};

struct Scenario {
  std::string name = "nominal";
  std::string description;
  std::uint64_t seed = 1;
  SimParams sim;
  VehicleParams vehicle;
  ArmParams arm;
  PanelParams panel;
  TaskParams task;
  std::vector<PushParams> perturbations;
  CurrentParams current;
  SensorParams sensors;
  NavigationParams navigation;
  CameraParams camera;
  VisionParams vision;
  DemonstrationSetParams demonstrations;
  DmpParams dmp;
  ControllerParams controller;
  PilotParams pilot;
  OutputParams output;

  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, {.doc = "scenario name"});
    a->Visit("description", &description, {.doc = "free text"});
    a->Visit("seed", &seed, {.doc = "master seed; every component derives its own stream"});
    a->Visit("sim", &sim, {.doc = "time step, duration and rates"});
    a->Visit("vehicle", &vehicle, {.doc = "Girona500 rigid body, hydrodynamics, thrusters"});
    a->Visit("arm", &arm, {.doc = "ECA 5E Micro arm and gripper"});
    a->Visit("panel", &panel, {.doc = "valve panel pose and valves"});
    a->Visit("task", &task, {.doc = "which valve, how far, grasp tolerances"});
    a->Visit("perturbations", &perturbations, {.doc = "scheduled pushes"});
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
  }
};

/// A violated cross-field constraint: the JSON path it concerns and what is wrong.
struct ScenarioIssue {
  std::string path;     // JSON pointer, e.g. "/task/valve_index"
  std::string message;  // e.g. "must be < 4 (the number of panel.valves), got 7"
};

/// Checks constraints that span fields (rates dividing the physics rate, indices in range,
/// limits ordered, ...). Field-local ranges are checked by the loader. Never throws.
std::vector<ScenarioIssue> ValidateScenario(const Scenario& s);

/// Number of physics steps per period of a task at `rate_hz` (rate must divide 1/dt exactly;
/// ValidateScenario checks it).
std::int64_t StepsPerPeriod(double physics_dt_s, double rate_hz);

}  // namespace valvesim
