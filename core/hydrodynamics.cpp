#include "core/hydrodynamics.hpp"

#include <cmath>

namespace valvesim {

Vec6 DampingWrench_B(const VehicleParams& p, const Vec6& nu_r_B) {
  Vec6 tau;
  for (int i = 0; i < 6; ++i) {
    const double v = nu_r_B[i];
    tau[i] = -(p.linear_damping[static_cast<std::size_t>(i)] +
               p.quadratic_damping[static_cast<std::size_t>(i)] * std::abs(v)) *
             v;
  }
  return tau;
}

Vec3 BuoyancyForce_W(double buoyancy_N) { return Vec3(0.0, 0.0, -buoyancy_N); }

Vec3 RestoringMoment_B(const Mat3& R_WB, const Vec3& p_BoG_B, double weight_N) {
  const Vec3 weight_B = R_WB.transpose() * Vec3(0.0, 0.0, weight_N);
  return p_BoG_B.cross(weight_B);
}

}  // namespace valvesim
