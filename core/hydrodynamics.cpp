#include "core/hydrodynamics.hpp"

#include <cmath>

namespace valvesim {
namespace {

// Inertia of a point mass m at offset d from the reference point: m (|d|^2 I - d d^T).
Mat3 PointMassInertia(double m, const Vec3& d) {
  return m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

}  // namespace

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

double LagFactor(double dt_s, double tau_s) {
  if (tau_s <= 0.0) return 1.0;
  return -std::expm1(-dt_s / tau_s);
}

std::array<LinkLoad, 4> ArmLinkLoads_B(const VehicleParams& vehicle, const ArmParams& arm,
                                       const ArmJoints& q) {
  const std::array<Pose3, 5> X_AL = ArmLinkPoses_A(arm, q);
  const Pose3 X_BA_ = X_BA(arm);
  const auto joints = arm.joints();
  std::array<LinkLoad, 4> loads;
  for (std::size_t i = 0; i < 4; ++i) {
    const JointParams& j = *joints[i];
    loads[i].p_BoLcm_B = X_BA_ * X_AL[i] * j.link_com_m;
    loads[i].mass_kg = j.link_mass_kg;
    loads[i].wet_weight_N = j.link_mass_kg * vehicle.gravity_m_s2 - j.link_buoyancy_N;
  }
  return loads;
}

double HullBuoyancy_N(const VehicleParams& vehicle, const ArmParams& arm) {
  double total = vehicle.mass_kg * vehicle.gravity_m_s2;
  for (const JointParams* j : arm.joints())
    total += j->link_mass_kg * vehicle.gravity_m_s2 - j->link_buoyancy_N;
  return total + vehicle.net_buoyancy_N;
}

Vec3 EffectiveCentreOfGravity_B(const VehicleParams& vehicle, const ArmParams& arm) {
  Vec3 p_G = vehicle.p_BoG_B_m;
  if (!vehicle.trim_for_arm) return p_G;
  // Level vehicle: every load is along z_B, so its moment about the origin has
  // (x, y) = W * (y, -x). Zero total moment fixes G's x and y.
  Vec3 first_moment = Vec3::Zero();  // sum of wet_weight * position over the links
  for (const LinkLoad& l : ArmLinkLoads_B(vehicle, arm, InitialJoints(arm))) {
    first_moment += l.wet_weight_N * l.p_BoLcm_B;
  }
  const double W = vehicle.mass_kg * vehicle.gravity_m_s2;
  if (W <= 0.0) return p_G;
  p_G.x() = -first_moment.x() / W;
  p_G.y() = -first_moment.y() / W;
  return p_G;
}

BaseMassProperties VehicleBaseMassProperties(const VehicleParams& vehicle, const Vec3& p_BoG_B) {
  BaseMassProperties mp;
  const double m = vehicle.mass_kg;
  const double ma = vehicle.added_mass_kg.x();
  mp.mass_kg = m + ma;
  mp.p_BoC_B_m = (m * p_BoG_B) / mp.mass_kg;  // the added mass sits at the origin
  mp.I_C_B_kgm2 = vehicle.inertia_kgm2.asDiagonal();
  mp.I_C_B_kgm2 += vehicle.added_inertia_kgm2.x() * Mat3::Identity();
  mp.I_C_B_kgm2 += PointMassInertia(m, p_BoG_B - mp.p_BoC_B_m);
  mp.I_C_B_kgm2 += PointMassInertia(ma, -mp.p_BoC_B_m);
  return mp;
}

}  // namespace valvesim
