#pragma once
// Vehicle velocity and station-keeping control, pure math. Degrees of freedom: the four the
// thrusters control, body surge u, sway v, heave w (m/s, B axes) and yaw rate r (rad/s about
// z_B); roll and pitch are left to the passive restoring moment.
//
//   StationKeepingController  pose in W to hold -> body-velocity command (u, v, w, r)
//   VelocityController        body-velocity command and measurement -> wrench (X, Y, Z, N)
//   ThrusterAllocator         wrench -> thruster commands (core/thruster_allocation.hpp)
//
// Both take the *estimated* vehicle state in a run (navigation's output); tests feed the true
// state. They hold only controller state (the PID integral and the last measurement).
#include <vector>

#include "core/frames.hpp"
#include "core/serialize.hpp"
#include "core/thruster_allocation.hpp"
#include "core/vehicle_model.hpp"

namespace valvesim {

using Vec4 = Eigen::Vector4d;

struct VelocityControllerParams {
  // Per axis (u, v, w, r). Defaults: a PI loop of about 1 rad/s natural frequency on the
  // ~153 kg surge/sway/heave mass (vehicle + added mass + arm), softer on yaw, whose strong
  // hydrodynamic damping already dominates.
  std::vector<double> kp{300.0, 300.0, 300.0, 100.0};         // N/(m/s); N m/(rad/s) for r
  std::vector<double> ki{150.0, 150.0, 150.0, 200.0};         // N/m; N m/rad for r
  std::vector<double> kd{0.0, 0.0, 0.0, 0.0};                 // N/(m/s^2), on the measurement
  std::vector<double> max_wrench{300.0, 150.0, 300.0, 75.0};  // |X|, |Y|, |Z| N; |N| N m
  bool damping_feedforward = true;  // add the model's damping at the setpoint

  template <class A>
  void Serialize(A* a) {
    a->Visit("kp", &kp,
             {.doc = "proportional gains on (u, v, w, r): N/(m/s), N m/(rad/s)",
              .min = 0.0,
              .fixed_size = true});
    a->Visit(
        "ki", &ki,
        {.doc = "integral gains on (u, v, w, r): N/m, N m/rad", .min = 0.0, .fixed_size = true});
    a->Visit("kd", &kd,
             {.doc = "derivative gains on the measured (u, v, w, r): N/(m/s^2), N m/(rad/s^2)",
              .min = 0.0,
              .fixed_size = true});
    a->Visit("max_wrench", &max_wrench,
             {.doc = "output limits |X|, |Y|, |Z| (N) and |N| (N m); the integral stops winding "
                     "up at them",
              .min = 0.0,
              .exclusive_min = true,
              .fixed_size = true});
    a->Visit("damping_feedforward", &damping_feedforward,
             {.doc = "add the vehicle's damping model at the setpoint to the PID output"});
  }
};

struct StationKeepingParams {
  std::vector<double> gain_1_s{0.4, 0.4, 0.4, 0.5};      // x, y, z (m -> m/s), yaw (rad -> rad/s)
  std::vector<double> max_velocity{0.5, 0.2, 0.5, 0.3};  // u, v, w m/s; r rad/s

  template <class A>
  void Serialize(A* a) {
    a->Visit("gain_1_s", &gain_1_s,
             {.doc = "position (x, y, z in B) and yaw error to velocity command gains, 1/s",
              .min = 0.0,
              .fixed_size = true});
    a->Visit("max_velocity", &max_velocity,
             {.doc = "command limits on u, v, w (m/s) and r (rad/s)",
              .min = 0.0,
              .exclusive_min = true,
              .fixed_size = true});
  }
};

struct VehicleControlParams {
  VelocityControllerParams velocity;
  StationKeepingParams station_keeping;

  template <class A>
  void Serialize(A* a) {
    a->Visit("velocity", &velocity, {.doc = "body-velocity PID feeding the thruster allocation"});
    a->Visit("station_keeping", &station_keeping,
             {.doc = "pose hold: position/yaw error to body-velocity command"});
  }
};

class VelocityController {
 public:
  /// `vehicle` supplies the damping model for the feedforward. Vectors in `params` have 4
  /// elements (the loader enforces it).
  VelocityController(const VelocityControllerParams& params, const VehicleParams& vehicle);

  /// Forgets the integral and the last measurement.
  void Reset();

  /// One control tick: setpoint and measurement (u, v, w, r) -> wrench (X, Y, Z, N) about the
  /// B origin, each axis within +-max_wrench. Anti-windup: the integral of an axis is frozen
  /// while its output is saturated in the direction of its error, and its contribution is
  /// clamped to max_wrench. Precondition: dt_s > 0.
  Wrench4 Update(const BodyVelocity& nu_ref, const BodyVelocity& nu, double dt_s);

  const Vec4& integral() const { return integral_; }

 private:
  Vec4 kp_, ki_, kd_, max_;
  Vec4 lin_, quad_;  // damping of (u, v, w, r) for the feedforward (zero when disabled)
  Vec4 integral_ = Vec4::Zero();
  BodyVelocity last_nu_;
  bool has_last_ = false;
};

class StationKeepingController {
 public:
  explicit StationKeepingController(const StationKeepingParams& params);

  /// Body-velocity command (u, v, w, r) that drives the vehicle at X_WB toward the position
  /// p_WB_des_W (B origin, W, m) and heading yaw_des_rad. The position error is rotated into
  /// B; the translational command is scaled as a whole (direction kept) to respect the
  /// limits, the yaw command is clamped on its own.
  BodyVelocity Update(const Pose3& X_WB, const Vec3& p_WB_des_W, double yaw_des_rad) const;

 private:
  Vec4 gain_, max_;
};

}  // namespace valvesim
