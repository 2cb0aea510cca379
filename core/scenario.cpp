// The rules that relate several sections of a scenario (the per-section ones are beside their
// fields in core/*_model.hpp), and the in-memory check that applies them all.
#include "core/scenario.hpp"

#include <cmath>

#include "core/dmp.hpp"
#include "core/thruster_allocation.hpp"

namespace valvesim {
namespace {

// Limits of what a run may produce, chosen so that it finishes and fits on a disk:
// one million 640 x 480 frames (about 3 h of rendering at the measured ~10 ms a frame) ...
constexpr double kMaxRenderedPixels = 1e6 * 640.0 * 480.0;
// ... and 10,000 saved PNG frames (about 0.5 kB to 1 MB each at 640 x 480).
constexpr double kMaxSavedFrames = 1e4;
// ... and videos of 18,000 frames (30 min at 10 Hz; ~43 kB a 640 x 480 MJPEG frame: 0.8 GB).
constexpr double kMaxVideoFrames = 18000.0;

class Rules {
 public:
  template <class F>
  void Add(bool holds, std::string field, std::string rule, F&& got) {
    rules_.push_back({holds, std::move(field), std::move(rule), holds ? "" : got()});
  }
  void Rate(const std::string& field, double dt_s, double rate_hz) {
    Add(DividesPhysicsRate(dt_s, rate_hz), field, kRateRule,
        [&] { return RateGot(dt_s, rate_hz); });
  }
  std::vector<ScenarioRule> Take() { return std::move(rules_); }

 private:
  std::vector<ScenarioRule> rules_;
};

void SensorAndCameraRules(const Scenario& s, Rules* r) {
  const double dt = s.sim.physics_dt_s;
  r->Rate("sensors/imu/rate_hz", dt, s.sensors.imu.rate_hz);
  r->Rate("sensors/dvl/rate_hz", dt, s.sensors.dvl.rate_hz);
  r->Rate("sensors/depth/rate_hz", dt, s.sensors.depth.rate_hz);
  r->Rate("camera/rate_hz", dt, s.camera.rate_hz);
  const double frames = s.sim.duration_s * s.camera.rate_hz;
  const double pixels = frames * s.camera.width_px * s.camera.height_px;
  r->Add(s.camera.mode != "render" || pixels <= kMaxRenderedPixels, "camera/rate_hz",
         "sim.duration_s * camera.rate_hz * width_px * height_px <= 3.07e11 rendered pixels (one "
         "million 640 x 480 frames)",
         [&] { return FormatNumber(pixels) + " pixels"; });
  const int every = s.output.save_frames_every;
  r->Add(s.camera.mode != "render" || every == 0 || frames / every <= kMaxSavedFrames,
         "output/save_frames_every",
         "at most 10000 saved frames (sim.duration_s * camera.rate_hz / save_frames_every)",
         [&] { return FormatNumber(frames / every) + " frames"; });
  r->Add(!s.output.video || s.camera.mode == "render", "output/video",
         "camera.mode \"render\" (the video is of the rendered camera)",
         [&] { return "camera.mode \"" + s.camera.mode + "\""; });
  r->Add(!s.output.video || frames <= kMaxVideoFrames, "output/video",
         "at most 18000 video frames (sim.duration_s * camera.rate_hz)",
         [&] { return FormatNumber(frames) + " frames"; });
  r->Add(s.camera.mode != "model" || s.sensors.detection_model.max_range_m > s.camera.near_m,
         "sensors/detection_model/max_range_m",
         "max_range_m > camera.near_m (or the model never sees the panel)", [&] {
           return Got("max_range_m", s.sensors.detection_model.max_range_m, "<=", "near_m",
                      s.camera.near_m);
         });
}

void PanelAndArmRules(const Scenario& s, Rules* r) {
  const int num_valves = static_cast<int>(s.panel.valves.size());
  r->Add(s.task.valve_index < num_valves, "task/valve_index",
         "valve_index < the number of panel.valves",
         [&] { return std::to_string(s.task.valve_index) + " of " + std::to_string(num_valves); });
  for (int k = 0; k < num_valves; ++k) {
    const ValveParams& v = s.panel.valves[static_cast<std::size_t>(k)];
    // The viscous friction is applied explicitly: keep viscous * dt / inertia well below 1.
    const double needed = 2.0 * v.viscous_Nm_s_rad * s.sim.physics_dt_s;
    r->Add(v.inertia_kgm2 >= needed, "panel/valves/" + std::to_string(k) + "/inertia_kgm2",
           "inertia_kgm2 >= 2 * viscous_Nm_s_rad * sim.physics_dt_s (for the explicit viscous "
           "friction to be stable)",
           [&] { return Got("inertia_kgm2", v.inertia_kgm2, "<", "the bound", needed); });
  }
  const GripperParams& g = s.arm.gripper;
  const double d = s.panel.crossbar_diameter_m;
  r->Add(!(g.closed_width_m < g.open_width_m) || (g.closed_width_m < d && d < g.open_width_m),
         "panel/crossbar_diameter_m",
         "arm.gripper.closed_width_m < crossbar_diameter_m < arm.gripper.open_width_m (for the "
         "jaws to close on the cross-bar)",
         [&] {
           return FormatNumber(d) + " with jaws from " + FormatNumber(g.closed_width_m) + " to " +
                  FormatNumber(g.open_width_m);
         });
}

void VehicleAndTaskRules(const Scenario& s, Rules* r) {
  if (!s.vehicle.thrusters.empty()) {
    const int rank = ControlledRank(s.vehicle.thrusters);
    r->Add(rank >= 4, "vehicle/thrusters",
           "thrusters that produce surge, sway, heave and yaw independently (rank 4 of the "
           "configuration matrix rows X, Y, Z, N)",
           [&] { return "rank " + std::to_string(rank); });
  }
  for (std::size_t i = 0; i < s.perturbations.size(); ++i) {
    const PushParams& p = s.perturbations[i];
    r->Add(p.start_s < s.sim.duration_s, "perturbations/" + std::to_string(i) + "/start_s",
           "start_s < sim.duration_s",
           [&] { return Got("start_s", p.start_s, ">=", "duration_s", s.sim.duration_s); });
  }
  for (std::size_t i = 0; i < s.camera_occlusions.size(); ++i) {
    const double start_s = s.camera_occlusions[i].start_s;
    r->Add(start_s < s.sim.duration_s, "camera_occlusions/" + std::to_string(i) + "/start_s",
           "start_s < sim.duration_s",
           [&] { return Got("start_s", start_s, ">=", "duration_s", s.sim.duration_s); });
  }
  const int num_thrusters = static_cast<int>(s.vehicle.thrusters.size());
  for (std::size_t i = 0; i < s.thruster_failures.size(); ++i) {
    const ThrusterFailureParams& f = s.thruster_failures[i];
    const std::string path = "thruster_failures/" + std::to_string(i);
    r->Add(f.start_s < s.sim.duration_s, path + "/start_s", "start_s < sim.duration_s",
           [&] { return Got("start_s", f.start_s, ">=", "duration_s", s.sim.duration_s); });
    r->Add(f.thruster < num_thrusters, path + "/thruster",
           "thruster < the number of vehicle.thrusters",
           [&] { return std::to_string(f.thruster) + " of " + std::to_string(num_thrusters); });
  }
  for (const DmpParamIssue& issue : DmpParamIssues(s.dmp)) {
    r->Add(false, "dmp/" + issue.field, issue.message, [] { return ""; });
  }
  r->Add(
      !s.dmp.model.empty() || !s.demonstrations.files.empty() || s.demonstrations.pilot_count >= 1,
      "demonstrations/pilot_count",
      "pilot_count >= 1 when demonstrations.files and dmp.model are empty",
      [&] { return std::to_string(s.demonstrations.pilot_count); });
}

}  // namespace

bool DividesPhysicsRate(double physics_dt_s, double rate_hz) {
  const double steps = 1.0 / (rate_hz * physics_dt_s);
  return std::isfinite(steps) && steps >= 1.0 - 1e-9 && std::abs(steps - std::round(steps)) <= 1e-6;
}

std::string RateGot(double physics_dt_s, double rate_hz) {
  return FormatNumber(rate_hz) + " Hz (" + FormatNumber(1.0 / (rate_hz * physics_dt_s)) +
         " steps of " + FormatNumber(physics_dt_s) + " s)";
}

std::vector<ScenarioRule> CrossSectionRules(const Scenario& s) {
  Rules r;
  SensorAndCameraRules(s, &r);
  PanelAndArmRules(s, &r);
  VehicleAndTaskRules(s, &r);
  return r.Take();
}

std::int64_t StepsPerPeriod(double physics_dt_s, double rate_hz) {
  return static_cast<std::int64_t>(std::llround(1.0 / (rate_hz * physics_dt_s)));
}

std::vector<ScenarioIssue> ValidateScenario(const Scenario& s) {
  Scenario copy = s;  // Serialize takes a mutable struct; the checker only reads
  return FieldChecker::Check(copy);
}

}  // namespace valvesim
