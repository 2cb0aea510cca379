#pragma once
// Private to sim/world*.cpp: the parts of the World, in construction order (Bullet first, so
// that it is destroyed last, after every part has removed its objects from it).
#include <array>
#include <vector>

#include "sim/arm_servos.hpp"
#include "sim/bullet_world.hpp"
#include "sim/contacts.hpp"
#include "sim/gripper.hpp"
#include "sim/panel_multibody.hpp"
#include "sim/perturbations.hpp"
#include "sim/thrusters.hpp"
#include "sim/vehicle_multibody.hpp"
#include "sim/world.hpp"

namespace valvesim {

struct World::Impl {
  explicit Impl(const Scenario& s);

  const Scenario& scenario;
  BulletWorld bullet;
  VehicleMultibody vehicle;
  PanelMultibody panel;
  ArmServos servos;
  Gripper gripper;
  Thrusters thrusters;
  Perturbations perturbations;
  ContactMonitor contacts;
  std::vector<Event> events;
  std::vector<double> scratch_commands;
  std::array<double, 4> link_wet_weight_N{};
  double hull_buoyancy_N = 0.0;
  double vehicle_weight_N = 0.0;
  Vec3 external_force_W = Vec3::Zero();
  std::int64_t step = 0;
};

}  // namespace valvesim
