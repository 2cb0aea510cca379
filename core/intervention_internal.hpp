#pragma once
// What core/intervention.cpp and core/intervention_grasp.cpp share; not part of the API.
#include "core/frames.hpp"

namespace valvesim::intervention_internal {

/// Rotation angle from R_VE to the nearer of the two ideal grasps (R_VE = I or Rz(pi): the jaws
/// are symmetric), rad.
double GraspAngleError(const Mat3& R_VE);

}  // namespace valvesim::intervention_internal
