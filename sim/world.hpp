#pragma once
// The physical world, simulated with Bullet's Featherstone multibody solver: the vehicle as
// the floating base of one btMultiBody, with weight, buoyancy and hydrodynamic damping applied
// explicitly every step (Bullet's gravity is off). Model (the scenario) is immutable; Step()
// changes only the state held here.
//
// Added mass: the three translational added masses are equal on the Girona500, so the added
// mass matrix is isotropic and commutes with every rotation; it is modelled exactly by adding
// it to the inertial mass Bullet integrates (the weight still uses the rigid-body mass only).
// The same holds for the rotational added inertia. Unequal added masses are rejected at load.
#include <memory>

#include "core/frames.hpp"
#include "core/scenario.hpp"

namespace valvesim {

/// True kinematic state of the vehicle, for sensors, metrics and tests.
struct VehicleState {
  Pose3 X_WB = Pose3::Identity();  // pose of the body frame B (origin at the buoyancy centre)
  Vec3 v_WB_W = Vec3::Zero();      // velocity of the B origin, W axes, m/s
  Vec3 w_WB_W = Vec3::Zero();      // angular velocity, W axes, rad/s
};

class World {
 public:
  explicit World(const Scenario& scenario);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Adds an external force (W axes, N) acting at the B origin for the next step only.
  void AddExternalForce_W(const Vec3& f_W);
  /// Water current velocity in W for the damping on the relative velocity.
  void SetCurrent_W(const Vec3& v_current_W);

  /// Stage "hydrodynamics": accumulates buoyancy, weight, damping and external forces for
  /// the coming step, from the current state.
  void ApplyHydrodynamics();
  /// Stage "physics": advances Bullet by one step dt (forces are consumed).
  void StepPhysics();
  /// Both of the above.
  void Step() {
    ApplyHydrodynamics();
    StepPhysics();
  }

  VehicleState vehicle() const;
  double time_s() const { return time_s_; }
  /// Wet weight and buoyancy actually applied (N), for tests and reports.
  double weight_N() const;
  double buoyancy_N() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double time_s_ = 0.0;
};

}  // namespace valvesim
