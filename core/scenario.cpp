#include "core/scenario.hpp"

#include <cmath>
#include <sstream>

#include "core/thruster_allocation.hpp"

#include "core/dmp.hpp"

namespace valvesim {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

class Checker {
 public:
  void Add(std::string path, std::string message) {
    issues_.push_back({std::move(path), std::move(message)});
  }
  void Rate(const std::string& path, double dt_s, double rate_hz) {
    const double steps = 1.0 / (rate_hz * dt_s);
    if (steps < 1.0 - 1e-9 || std::abs(steps - std::round(steps)) > 1e-6) {
      Add(path, "must divide the physics rate 1/physics_dt_s = " + Num(1.0 / dt_s) +
                    " Hz into a whole number of steps, got " + Num(rate_hz) + " Hz (" +
                    Num(steps) + " steps)");
    }
  }
  void Joint(const std::string& path, const JointParams& j) {
    if (j.continuous) return;
    if (!(j.min_rad < j.max_rad)) {
      Add(path + "/max_rad", "must be > min_rad (" + Num(j.min_rad) + "), got " + Num(j.max_rad));
    } else if (j.initial_rad < j.min_rad || j.initial_rad > j.max_rad) {
      Add(path + "/initial_rad", "must be within [" + Num(j.min_rad) + ", " + Num(j.max_rad) +
                                     "], got " + Num(j.initial_rad));
    }
  }
  void UnitVector(const std::string& path, const Vec3& v) {
    if (std::abs(v.norm() - 1.0) > 1e-6) {
      Add(path, "must be a unit vector, got norm " + Num(v.norm()));
    }
  }
  // A scheduled event must start within the run.
  void Before(const std::string& path, double start_s, double duration_s) {
    if (start_s >= duration_s) {
      Add(path, "must be before sim.duration_s (" + Num(duration_s) + " s), got " + Num(start_s));
    }
  }
  std::vector<ScenarioIssue> Take() { return std::move(issues_); }

 private:
  std::vector<ScenarioIssue> issues_;
};

}  // namespace

std::int64_t StepsPerPeriod(double physics_dt_s, double rate_hz) {
  return static_cast<std::int64_t>(std::llround(1.0 / (rate_hz * physics_dt_s)));
}

std::vector<ScenarioIssue> ValidateScenario(const Scenario& s) {
  Checker c;
  const double dt = s.sim.physics_dt_s;
  c.Rate("/sim/control_rate_hz", dt, s.sim.control_rate_hz);
  c.Rate("/sim/log_rate_hz", dt, s.sim.log_rate_hz);
  c.Rate("/sensors/imu/rate_hz", dt, s.sensors.imu.rate_hz);
  c.Rate("/sensors/dvl/rate_hz", dt, s.sensors.dvl.rate_hz);
  c.Rate("/sensors/depth/rate_hz", dt, s.sensors.depth.rate_hz);
  c.Rate("/camera/rate_hz", dt, s.camera.rate_hz);

  const int num_valves = static_cast<int>(s.panel.valves.size());
  if (s.task.valve_index >= num_valves) {
    c.Add("/task/valve_index", "must be < " + std::to_string(num_valves) +
                                   " (the number of panel.valves), got " +
                                   std::to_string(s.task.valve_index));
  }
  for (int k = 0; k < num_valves; ++k) {
    const ValveParams& v = s.panel.valves[static_cast<std::size_t>(k)];
    const std::string path = "/panel/valves/" + std::to_string(k);
    if (std::abs(v.position_P_m.x()) > s.panel.width_m / 2 ||
        std::abs(v.position_P_m.y()) > s.panel.height_m / 2) {
      c.Add(path + "/position_P_m", "must lie on the panel face (|x| <= width/2, |y| <= height/2)");
    }
    if (v.has_end_stops && !(v.min_angle_deg < v.max_angle_deg)) {
      c.Add(path + "/max_angle_deg", "must be > min_angle_deg when has_end_stops");
    } else if (v.has_end_stops &&
               (v.initial_angle_deg < v.min_angle_deg || v.initial_angle_deg > v.max_angle_deg)) {
      c.Add(path + "/initial_angle_deg", "must lie within the end stops [" + Num(v.min_angle_deg) +
                                             ", " + Num(v.max_angle_deg) + "] deg, got " +
                                             Num(v.initial_angle_deg));
    }
    // The viscous friction is applied explicitly: keep viscous * dt / inertia well below 1.
    if (v.viscous_Nm_s_rad * dt > 0.5 * v.inertia_kgm2) {
      c.Add(path + "/inertia_kgm2",
            "must be >= 2 * viscous_Nm_s_rad * sim.physics_dt_s = " +
                Num(2.0 * v.viscous_Nm_s_rad * dt) +
                " kg m^2 for the explicit viscous friction to be stable, got " + Num(v.inertia_kgm2));
    }
  }

  c.Joint("/arm/slew", s.arm.slew);
  c.Joint("/arm/elevation", s.arm.elevation);
  c.Joint("/arm/elbow", s.arm.elbow);
  c.Joint("/arm/roll", s.arm.roll);
  if (!(s.arm.gripper.closed_width_m < s.arm.gripper.open_width_m)) {
    c.Add("/arm/gripper/closed_width_m", "must be < open_width_m");
  } else if (!(s.arm.gripper.closed_width_m < s.panel.crossbar_diameter_m &&
               s.panel.crossbar_diameter_m < s.arm.gripper.open_width_m)) {
    c.Add("/panel/crossbar_diameter_m",
          "must lie between arm.gripper.closed_width_m (" + Num(s.arm.gripper.closed_width_m) +
              ") and open_width_m (" + Num(s.arm.gripper.open_width_m) +
              ") for the jaws to close on the cross-bar, got " + Num(s.panel.crossbar_diameter_m));
  }

  const Vec3& ma = s.vehicle.added_mass_kg;
  if (ma.x() != ma.y() || ma.x() != ma.z()) {
    c.Add("/vehicle/added_mass_kg",
          "must be equal on the three axes (isotropic added mass is modelled exactly; see "
          "sim/world.hpp)");
  }
  const Vec3& ia = s.vehicle.added_inertia_kgm2;
  if (ia.x() != ia.y() || ia.x() != ia.z()) {
    c.Add("/vehicle/added_inertia_kgm2", "must be equal on the three axes");
  }
  if (s.vehicle.thrusters.empty()) {
    c.Add("/vehicle/thrusters", "must hold at least one thruster");
  } else if (const int rank = ControlledRank(s.vehicle.thrusters); rank < 4) {
    c.Add("/vehicle/thrusters", "must produce surge, sway, heave and yaw independently (rank 4 "
                                "of the configuration matrix rows X, Y, Z, N), got rank " +
                                    std::to_string(rank));
  }
  for (std::size_t i = 0; i < s.vehicle.thrusters.size(); ++i) {
    const std::string& name = s.vehicle.thrusters[i].name;
    const std::string path = "/vehicle/thrusters/" + std::to_string(i) + "/name";
    if (name.empty() || name.size() > 32 ||
        name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
      c.Add(path, "must be 1-32 characters of a-z, 0-9 and _ (it names a trajectory column), got \"" +
                      name + "\"");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (s.vehicle.thrusters[j].name == name) c.Add(path, "must be unique, \"" + name + "\" repeats");
    }
    c.UnitVector("/vehicle/thrusters/" + std::to_string(i) + "/direction_B",
                 s.vehicle.thrusters[i].direction_B);
  }

  for (std::size_t i = 0; i < s.perturbations.size(); ++i) {
    const PushParams& p = s.perturbations[i];
    const std::string path = "/perturbations/" + std::to_string(i);
    c.Before(path + "/start_s", p.start_s, s.sim.duration_s);
    if (p.type == "force" && !p.impulse_Ns.isZero()) {
      c.Add(path + "/impulse_Ns", "applies to type \"impulse\" only; this push is a force");
    }
    if (p.type == "impulse" && !p.force_N.isZero()) {
      c.Add(path + "/force_N", "applies to type \"force\" only; this push is an impulse");
    }
  }

  for (std::size_t i = 0; i < s.camera_occlusions.size(); ++i) {
    c.Before("/camera_occlusions/" + std::to_string(i) + "/start_s", s.camera_occlusions[i].start_s,
             s.sim.duration_s);
  }
  for (std::size_t i = 0; i < s.thruster_failures.size(); ++i) {
    const ThrusterFailureParams& f = s.thruster_failures[i];
    const std::string path = "/thruster_failures/" + std::to_string(i);
    c.Before(path + "/start_s", f.start_s, s.sim.duration_s);
    if (f.thruster >= static_cast<int>(s.vehicle.thrusters.size())) {
      c.Add(path + "/thruster", "must be < " + std::to_string(s.vehicle.thrusters.size()) +
                                    " (the number of vehicle.thrusters), got " +
                                    std::to_string(f.thruster));
    }
  }

  if (!(s.camera.near_m < s.camera.far_m)) c.Add("/camera/far_m", "must be > near_m");
  if (s.camera.mode == "model" &&
      !(s.sensors.detection_model.max_range_m > s.camera.near_m)) {
    c.Add("/sensors/detection_model/max_range_m",
          "must be > camera.near_m (" + Num(s.camera.near_m) +
              " m) or the model never sees the panel, got " +
              Num(s.sensors.detection_model.max_range_m));
  }

  for (const DmpParamIssue& issue : DmpParamIssues(s.dmp)) {
    c.Add("/dmp/" + issue.field, issue.message);
  }
  if (s.demonstrations.files.empty() && s.demonstrations.pilot_count < 1) {
    c.Add("/demonstrations/pilot_count",
          "`demonstrations.pilot_count >= 1` when demonstrations.files is empty, got " +
              std::to_string(s.demonstrations.pilot_count));
  }
  return c.Take();
}

}  // namespace valvesim
