#include "core/panel_model.hpp"

#include <cmath>

namespace valvesim {

std::vector<ValveParams> DefaultValves() {
  std::vector<ValveParams> v(4);
  v[0].position_P_m = {-0.25, -0.125};
  v[1].position_P_m = {0.0, -0.125};
  v[2].position_P_m = {0.0, 0.125};
  v[3].position_P_m = {0.25, -0.125};
  return v;
}

Mat3 PanelRotation(double heading_rad) {
  const Vec3 z_P_W(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const Vec3 y_P_W = Vec3::UnitZ();
  Mat3 R;
  R.col(0) = y_P_W.cross(z_P_W);
  R.col(1) = y_P_W;
  R.col(2) = z_P_W;
  return R;
}

double PanelHeading(const Mat3& R_WP) { return std::atan2(R_WP(1, 2), R_WP(0, 2)); }

Mat3 PanelParams::R_WP() const { return PanelRotation(DegToRad(heading_deg)); }

Pose3 PanelParams::X_WP() const { return MakePose(R_WP(), position_W_m); }

Pose3 PanelParams::X_PV(int k, double angle_rad) const {
  const ValveParams& v = valves.at(static_cast<std::size_t>(k));
  const Vec3 p_PV_P(v.position_P_m.x(), v.position_P_m.y(), -stem_length_m);
  return MakePose(Eigen::AngleAxisd(angle_rad, Vec3::UnitZ()).toRotationMatrix(), p_PV_P);
}

}  // namespace valvesim
