#include "sim/grasp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace valvesim {
namespace {

std::string Format(const char* fmt, double a, double b, double c) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace

const char* GripperPhaseName(GripperPhase phase) {
  switch (phase) {
    case GripperPhase::kOpen:
      return "open";
    case GripperPhase::kClosing:
      return "closing";
    case GripperPhase::kGrasped:
      return "grasped";
    case GripperPhase::kClosedEmpty:
      return "closed_empty";
    case GripperPhase::kOpening:
      return "opening";
  }
  return "?";
}

GraspCheck EvaluateGrasp(const Pose3& X_WE, std::span<const Pose3> X_WV,
                         double position_tolerance_m, double angle_tolerance_deg) {
  GraspCheck c;
  c.position_tolerance_m = position_tolerance_m;
  c.angle_tolerance_deg = angle_tolerance_deg;
  double best = 0.0;
  for (std::size_t k = 0; k < X_WV.size(); ++k) {
    const double d = (X_WV[k].translation() - X_WE.translation()).norm();
    if (c.valve < 0 || d < best) {
      best = d;
      c.valve = static_cast<int>(k);
    }
  }
  if (c.valve < 0) {
    c.failed = "position";
    c.message = "there is no valve to grasp";
    return c;
  }
  const Pose3& X = X_WV[static_cast<std::size_t>(c.valve)];
  const Mat3 R_VE = X.linear().transpose() * X_WE.linear();
  const Mat3 flip = Eigen::AngleAxisd(kPi, Vec3::UnitZ()).toRotationMatrix();
  c.position_error_m = best;
  c.angle_error_deg =
      RadToDeg(std::min(RotationAngle(R_VE), RotationAngle(flip.transpose() * R_VE)));
  c.approach_error_deg = RadToDeg(std::acos(std::clamp(R_VE(2, 2), -1.0, 1.0)));
  // y_E expressed in V is R_VE.col(1); its x_V component is the bar-direction leak.
  c.bar_error_deg = RadToDeg(std::asin(std::clamp(std::abs(R_VE(0, 1)), 0.0, 1.0)));
  const double k = static_cast<double>(c.valve);
  if (c.position_error_m > position_tolerance_m) {
    c.failed = "position";
    c.message = Format("E is %.4f m from the grasp point of valve %.0f (tolerance %.4f m)",
                       c.position_error_m, k, position_tolerance_m);
  } else if (c.angle_error_deg > angle_tolerance_deg) {
    c.failed = "angle";
    c.message = Format(
        "the jaws are %.2f deg from the cross-bar alignment of valve %.0f "
        "(tolerance %.2f deg)",
        c.angle_error_deg, k, angle_tolerance_deg);
  } else {
    c.ok = true;
    c.message = Format("valve %.0f grasped %.4f m and %.2f deg from the ideal pose", k,
                       c.position_error_m, c.angle_error_deg);
  }
  return c;
}

}  // namespace valvesim
