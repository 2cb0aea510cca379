#include "core/vehicle_model.hpp"

namespace valvesim {

std::vector<ThrusterParams> Girona500Thrusters() {
  std::vector<ThrusterParams> t(5);
  t[0].name = "surge_port";
  t[0].position_B_m = Vec3(-0.3297, -0.2587, -0.021);
  t[0].direction_B = Vec3::UnitX();
  t[1].name = "surge_starboard";
  t[1].position_B_m = Vec3(-0.3297, 0.2587, -0.021);
  t[1].direction_B = Vec3::UnitX();
  t[2].name = "heave_bow";
  t[2].position_B_m = Vec3(0.5347, 0.0, -0.3137);
  t[2].direction_B = Vec3::UnitZ();
  t[3].name = "heave_stern";
  t[3].position_B_m = Vec3(-0.5827, 0.0, -0.3137);
  t[3].direction_B = Vec3::UnitZ();
  t[4].name = "sway";
  t[4].position_B_m = Vec3(-0.0627, 0.0307, -0.021);
  t[4].direction_B = Vec3::UnitY();
  return t;
}

std::array<Vec3, 3> HullCapsuleCentres_B(const VehicleParams& v) {
  return {Vec3(0.0, -v.hull_lateral_m, -v.hull_vertical_m),
          Vec3(0.0, v.hull_lateral_m, -v.hull_vertical_m), Vec3(0.0, 0.0, v.hull_vertical_m)};
}

}  // namespace valvesim
