#pragma once
// The keep-out (docs/architecture.md, "The hierarchical controller"): how far the vehicle's hull
// and the arm's joints are in front of the panel face. The controller keeps them
// controller.keep_out_m off the face it estimates; the run reports the true least clearance
// (metrics.json min_face_clearance_m).
//
// F is the face frame: origin on the face, z_F into the panel (parallel to z_V; the face is
// panel.stem_length_m behind the cross-bar centre V). A point's clearance is its distance in
// front of the face, -z in F; the face is taken as its whole plane (conservative near its edges).
#include <vector>

#include "core/arm_kinematics.hpp"
#include "core/arm_model.hpp"
#include "core/frames.hpp"
#include "core/vehicle_model.hpp"

namespace valvesim {

/// A sphere fixed to the vehicle: centre in B, m.
struct BodySphere {
  Vec3 centre_B_m = Vec3::Zero();
  double radius_m = 0.0;
};

/// Both end spheres of each hull capsule (VehicleParams' collision geometry).
std::vector<BodySphere> HullEndSpheres_B(const VehicleParams& vehicle);

/// The face frame F from the valve frame V (X_WV or X_BV): stem_length_m behind V along z_V.
Pose3 FaceFromValve(const Pose3& X_AV, double stem_length_m);

/// Least clearance to the face (X_BF: F in B) of the arm at q, m: the ends of the slew link,
/// upper arm and forearm (the origins of L2, L3, L4), each less the larger radius of the two
/// links meeting there, and the outer corners of the open jaws' tips. The cross-bar the jaws
/// grasp stands panel.stem_length_m in front of the face (0.11 m: the tips then clear it by
/// ~0.1 m), so the keep-out holds the whole arm off the face and leaves the handle to the grasp.
double ArmFaceClearance_m(const ArmParams& arm, const Pose3& X_BF, const ArmJoints& q);

/// Least clearance of the spheres to the face, m (+inf for none).
double HullFaceClearance_m(const std::vector<BodySphere>& hull_B, const Pose3& X_BF);

}  // namespace valvesim
