#include "core/keep_out.hpp"

#include <algorithm>
#include <limits>

namespace valvesim {
namespace {

double Clearance_m(const Pose3& X_FB, const Vec3& p_B) { return -(X_FB * p_B).z(); }

}  // namespace

std::vector<BodySphere> HullEndSpheres_B(const VehicleParams& vehicle) {
  const double half_m = std::max(0.0, vehicle.hull_length_m / 2.0 - vehicle.hull_radius_m);
  std::vector<BodySphere> spheres;
  for (const Vec3& c : HullCapsuleCentres_B(vehicle)) {
    spheres.push_back({c + half_m * Vec3::UnitX(), vehicle.hull_radius_m});
    spheres.push_back({c - half_m * Vec3::UnitX(), vehicle.hull_radius_m});
  }
  return spheres;
}

Pose3 FaceFromValve(const Pose3& X_AV, double stem_length_m) {
  return X_AV * MakePose(Mat3::Identity(), Vec3(0.0, 0.0, stem_length_m));
}

double ArmFaceClearance_m(const ArmParams& arm, const Pose3& X_BF, const ArmJoints& q) {
  const Pose3 X_FA = X_BF.inverse() * X_BA(arm);
  const auto X_AL = ArmLinkPoses_A(arm, q);
  const double radius_m[3] = {std::max(arm.slew.link_radius_m, arm.elevation.link_radius_m),
                              std::max(arm.elevation.link_radius_m, arm.elbow.link_radius_m),
                              std::max(arm.elbow.link_radius_m, arm.roll.link_radius_m)};
  double clearance_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 3; ++i) {
    clearance_m = std::min(clearance_m, -(X_FA * X_AL[i + 1].translation()).z() - radius_m[i]);
  }
  // The jaws: the outer corners of their tips, open (the widest they get).
  const Pose3 X_FE = X_FA * X_AL[4];
  const GripperParams& g = arm.gripper;
  const double y_m = g.open_width_m / 2.0 + g.jaw_thickness_m, x_m = g.jaw_width_m / 2.0;
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      const Vec3 p_E(sx * x_m, sy * y_m, g.jaw_tip_beyond_tcp_m);
      clearance_m = std::min(clearance_m, -(X_FE * p_E).z());
    }
  }
  return clearance_m;
}

double HullFaceClearance_m(const std::vector<BodySphere>& hull_B, const Pose3& X_BF) {
  const Pose3 X_FB = X_BF.inverse();
  double clearance_m = std::numeric_limits<double>::infinity();
  for (const BodySphere& s : hull_B) {
    clearance_m = std::min(clearance_m, Clearance_m(X_FB, s.centre_B_m) - s.radius_m);
  }
  return clearance_m;
}

}  // namespace valvesim
