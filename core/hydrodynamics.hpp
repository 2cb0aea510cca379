#pragma once
// Hydrodynamic and hydrostatic force laws of the vehicle and its arm (Fossen's notation), pure
// math. Velocities and wrenches are 6-vectors (u, v, w, p, q, r) / (X, Y, Z, K, M, N) in body
// axes B, about the B origin (the centre of buoyancy of the hull).
//
// Hydrostatics of vehicle + arm (W is NED, so "down" is +z_W):
//   - each arm link: its weight m_i g and its buoyancy b_i both act at the link CoM (the
//     link's centre of volume is taken at its CoM), i.e. a net downward "wet weight" there;
//   - the vehicle: its weight m g at the centre of gravity G, and the hull buoyancy at the
//     B origin, sized so that buoyancy minus *total* weight (vehicle + arm) equals
//     VehicleParams::net_buoyancy_N;
//   - with trim_for_arm, G is moved horizontally (ballast trim) so that vehicle and arm at
//     the arm's initial joint angles float level.
// Added mass (see VehicleBaseMassProperties): modelled exactly for the Girona500's isotropic
// translational added mass, as a point mass at the B origin plus an isotropic rotational added
// inertia, so that the vehicle is an ordinary rigid body of larger inertia.
#include <array>

#include "core/arm_kinematics.hpp"
#include "core/arm_model.hpp"
#include "core/frames.hpp"
#include "core/vehicle_model.hpp"

namespace valvesim {

/// Damping wrench -(D_lin + D_quad |nu_r|) nu_r on the velocity relative to the water, B axes.
Vec6 DampingWrench_B(const VehicleParams& p, const Vec6& nu_r_B);

/// Buoyancy force in W (upward, -z_W) of magnitude `buoyancy_N`; it acts at the B origin.
Vec3 BuoyancyForce_W(double buoyancy_N);

/// Restoring moment about the B origin, in B axes, of weight `weight_N` acting at p_BoG_B
/// (buoyancy acts at the origin so contributes no moment): r_G x (R_WB^T * [0, 0, W]).
Vec3 RestoringMoment_B(const Mat3& R_WB, const Vec3& p_BoG_B, double weight_N);

/// Exact discrete factor of a first-order lag x' = (target - x) / tau over one step dt:
/// x += (target - x) * LagFactor(dt, tau), LagFactor = 1 - exp(-dt / tau); 1 when tau == 0.
double LagFactor(double dt_s, double tau_s);

/// One arm link's hydrostatic load: where its CoM is in B and its wet weight.
struct LinkLoad {
  Vec3 p_BoLcm_B = Vec3::Zero();  // link CoM in B, m
  double mass_kg = 0.0;           // dry mass
  double wet_weight_N = 0.0;      // weight minus buoyancy; > 0 pulls down
};

/// The four links' loads at joint angles q (slew, elevation, elbow, roll).
std::array<LinkLoad, 4> ArmLinkLoads_B(const VehicleParams& vehicle, const ArmParams& arm,
                                       const ArmJoints& q);

/// Hull buoyancy (N, acting at the B origin): total weight of vehicle and arm, minus the
/// arm links' own buoyancy, plus net_buoyancy_N.
double HullBuoyancy_N(const VehicleParams& vehicle, const ArmParams& arm);

/// The vehicle's centre of gravity actually used, in B: p_BoG_B, moved in x and y when
/// trim_for_arm so that the vehicle weight and the arm links' wet weights (arm at its initial
/// joint angles, vehicle level) have no moment about the B origin.
Vec3 EffectiveCentreOfGravity_B(const VehicleParams& vehicle, const ArmParams& arm);

/// Mass properties of the floating base (vehicle hull, without the arm links) as integrated:
/// rigid mass_kg at p_BoG_B with inertia_kgm2 about it, plus the added mass as a point mass
/// added_mass_kg.x() at the B origin and the added inertia added_inertia_kgm2.x() * I.
/// Exact when the translational added masses are equal and the rotational ones too (the
/// Kirchhoff equations of a body with M_RB + M_A are then those of a rigid body): the
/// loader rejects unequal ones. Not modelled: the inertial force of an accelerating current.
struct BaseMassProperties {
  double mass_kg = 0.0;            // rigid + added
  Vec3 p_BoC_B_m = Vec3::Zero();   // composite centre C in B
  Mat3 I_C_B_kgm2 = Mat3::Zero();  // inertia tensor about C, B axes
};
BaseMassProperties VehicleBaseMassProperties(const VehicleParams& vehicle, const Vec3& p_BoG_B);

}  // namespace valvesim
