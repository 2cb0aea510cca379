#pragma once
// Hydrodynamic and hydrostatic force laws of a rigid vehicle (Fossen's notation), pure math.
// Velocities and wrenches are 6-vectors (u, v, w, p, q, r) / (X, Y, Z, K, M, N) in body axes B,
// about the B origin (the centre of buoyancy).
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

}  // namespace valvesim
