#pragma once
// Vehicle parameters: the Girona500 as modelled for UWSim in the PANDORA era (docs/architecture.md,
// "Reference numbers"). Body frame B: x forward, y starboard, z down, origin at the centre of
// buoyancy. Immutable after load. How the simulation uses them (core/hydrodynamics.hpp):
//   - buoyancy: net_buoyancy_N is buoyancy minus the *total* weight of vehicle and arm, so 0
//     is neutral whatever the arm's links weigh; the hull's share acts at the B origin;
//   - trim_for_arm moves G in x and y (ballast trim) so the vehicle floats level with the arm at
//     its initial joint angles (the applied G is in World::centre_of_gravity_B() and the
//     "vehicle_trim" event);
//   - added mass: a point mass at the B origin plus isotropic added inertia, exact for equal
//     added masses (the loader requires it); the inertial mass in surge, sway and heave is
//     mass_kg + added_mass_kg + the arm links' masses;
//   - damping acts on the velocity of the B origin relative to the water current.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/frames.hpp"
#include "core/serialize.hpp"

namespace valvesim {

/// One thruster. Command u in [-1, 1] -> steady thrust max_thrust_N * u |u| along
/// direction_B at position_B_m, reached through a first-order lag (sim/thrusters.hpp).
struct ThrusterParams {
  std::string name;
  Vec3 position_B_m = Vec3::Zero();  // thrust application point in B
  Vec3 direction_B = Vec3::UnitX();  // unit direction of positive thrust in B
  double max_thrust_N = 150.0;       // saturation of |thrust|
  double time_constant_s = 0.2;      // first-order lag from command to thrust
  double noise_std_N = 0.0;          // seeded white noise on the produced thrust

  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, {.doc = "thruster name (for logs)"});
    a->Visit("position_B_m", &position_B_m, {.doc = "thrust point in the body frame, m"});
    a->Visit("direction_B", &direction_B, {.doc = "unit direction of positive thrust in B"});
    a->Visit("max_thrust_N", &max_thrust_N,
             {.doc = "saturation of |thrust|, N", .min = 0.0, .exclusive_min = true});
    a->Visit("time_constant_s", &time_constant_s,
             {.doc = "first-order lag command -> thrust, s", .min = 0.0});
    a->Visit("noise_std_N", &noise_std_N, {.doc = "white thrust noise std, N", .min = 0.0});
    a->Check(
        !name.empty() && name.size() <= 32 &&
            name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos,
        "name", "1-32 characters of a-z, 0-9 and _ (it names a trajectory column)",
        [&] { return Cat("\"", name.substr(0, 40), "\""); });
    a->Check(std::abs(direction_B.norm() - 1.0) <= 1e-6, "direction_B", "a unit vector",
             [&] { return Cat("norm ", FormatNumber(direction_B.norm())); });
  }
};

/// The five Girona500 thrusters: 2 surge/yaw, 2 heave/pitch, 1 sway.
std::vector<ThrusterParams> Girona500Thrusters();

struct VehicleParams {
  double mass_kg = 98.0;                          // rigid-body (dry) mass
  Vec3 inertia_kgm2 = Vec3(8.0, 8.0, 8.0);        // principal inertia about G, in B axes
  Vec3 p_BoG_B_m = Vec3(0.0, 0.0, 0.05);          // centre of gravity below the buoyancy centre
  double net_buoyancy_N = 0.0;                    // buoyancy minus the weight of vehicle + arm
  bool trim_for_arm = true;                       // move G horizontally so the vehicle floats level
  Vec3 added_mass_kg = Vec3(49.0, 49.0, 49.0);    // surge, sway, heave added mass
  Vec3 added_inertia_kgm2 = Vec3(0.0, 0.0, 0.0);  // roll, pitch, yaw added inertia
  std::vector<double> linear_damping{0, 0, 0, 130, 130, 130};           // N/(m/s), N m/(rad/s)
  std::vector<double> quadratic_damping{148, 148, 148, 180, 180, 180};  // N/(m/s)^2, ...
  std::vector<ThrusterParams> thrusters = Girona500Thrusters();
  double water_density_kg_m3 = 1025.0;
  double gravity_m_s2 = 9.81;
  // Collision geometry: three hulls (capsules along x_B), two upper ones at y = +-lateral,
  // z = -vertical and a lower one at y = 0, z = +vertical; ~1.5 x 1.0 x 1.0 m overall.
  double hull_length_m = 1.4;  // tip to tip
  double hull_radius_m = 0.15;
  double hull_lateral_m = 0.3;
  double hull_vertical_m = 0.25;
  Vec3 initial_position_W_m = Vec3(0.0, 0.0, 5.0);  // B origin in W (NED), m
  Vec3 initial_rpy_deg = Vec3(0.0, 0.0, 0.0);       // roll, pitch, yaw of B in W, deg

  template <class A>
  void Serialize(A* a) {
    a->Visit("mass_kg", &mass_kg,
             {.doc = "rigid-body mass, kg", .min = 0.0, .exclusive_min = true});
    a->Visit("inertia_kgm2", &inertia_kgm2,
             {.doc = "principal inertia about the centre of gravity (B axes), kg m^2",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("p_BoG_B_m", &p_BoG_B_m,
             {.doc = "centre of gravity relative to the centre of buoyancy (B origin), m"});
    a->Visit("net_buoyancy_N", &net_buoyancy_N,
             {.doc = "buoyancy minus total weight (vehicle + arm); > 0 floats up, N"});
    a->Visit("trim_for_arm", &trim_for_arm,
             {.doc = "ballast trim: shift the centre of gravity in x, y (B) so that the vehicle "
                     "with the arm at its initial joint angles floats level"});
    a->Visit("added_mass_kg", &added_mass_kg,
             {.doc = "added mass on surge, sway, heave, kg", .min = 0.0});
    a->Visit("added_inertia_kgm2", &added_inertia_kgm2,
             {.doc = "added inertia on roll, pitch, yaw, kg m^2", .min = 0.0});
    a->Visit("linear_damping", &linear_damping,
             {.doc = "linear damping on (u, v, w, p, q, r): N/(m/s) and N m/(rad/s)",
              .min = 0.0,
              .fixed_size = true});
    a->Visit("quadratic_damping", &quadratic_damping,
             {.doc = "quadratic damping on (u, v, w, p, q, r): N/(m/s)^2 and N m/(rad/s)^2",
              .min = 0.0,
              .fixed_size = true});
    a->Visit("thrusters", &thrusters,
             {.doc = "thruster layout (default: Girona500's five)", .max_items = 32});
    a->Visit("water_density_kg_m3", &water_density_kg_m3,
             {.doc = "sea water density, kg/m^3", .min = 900.0, .max = 1100.0});
    a->Visit("gravity_m_s2", &gravity_m_s2, {.doc = "gravity, m/s^2", .min = 0.0});
    a->Visit("hull_length_m", &hull_length_m,
             {.doc = "collision hulls: length along x_B, tip to tip, m",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("hull_radius_m", &hull_radius_m,
             {.doc = "collision hulls: radius, m", .min = 0.0, .exclusive_min = true});
    a->Visit("hull_lateral_m", &hull_lateral_m,
             {.doc = "collision hulls: |y_B| of the two upper hulls, m", .min = 0.0});
    a->Visit("hull_vertical_m", &hull_vertical_m,
             {.doc = "collision hulls: upper hulls at z_B = -this, the lower one at +this, m",
              .min = 0.0});
    a->Visit("initial_position_W_m", &initial_position_W_m,
             {.doc = "initial vehicle position in W (NED), m"});
    a->Visit("initial_rpy_deg", &initial_rpy_deg,
             {.doc = "initial roll, pitch, yaw of B in W, deg", .min = -360.0, .max = 360.0});
    // Added mass is modelled exactly only when isotropic (see sim/world.hpp).
    a->Check(added_mass_kg.x() == added_mass_kg.y() && added_mass_kg.x() == added_mass_kg.z(),
             "added_mass_kg", "equal values on the three axes (isotropic added mass)",
             [&] { return VectorText(added_mass_kg); });
    a->Check(added_inertia_kgm2.x() == added_inertia_kgm2.y() &&
                 added_inertia_kgm2.x() == added_inertia_kgm2.z(),
             "added_inertia_kgm2", "equal values on the three axes",
             [&] { return VectorText(added_inertia_kgm2); });
    a->Check(!thrusters.empty(), "thrusters", "at least one thruster", [] { return "none"; });
    for (std::size_t i = 0; i < thrusters.size(); ++i) {
      bool unique = true;
      for (std::size_t j = 0; j < i; ++j) unique = unique && thrusters[j].name != thrusters[i].name;
      a->Check(unique, Cat("thrusters/", std::to_string(i), "/name"),
               "a name no other thruster has",
               [&] { return Cat("\"", thrusters[i].name, "\" again"); });
    }
  }
};

/// Centres in B of the three hull capsules (VehicleParams' collision geometry), each along x_B,
/// hull_length_m tip to tip: the two upper ones, then the lower one.
std::array<Vec3, 3> HullCapsuleCentres_B(const VehicleParams& v);

}  // namespace valvesim
