#pragma once
// The valve panel and its T-bar valves. Panel frame P (core/frames.hpp): origin at the centre
// of the front face, x right and y down as seen from the front, z into the panel. The panel is
// vertical; its pose in W is a position and the heading a viewer faces to see it squarely.
#include <cmath>
#include <string>
#include <vector>

#include "core/frames.hpp"
#include "core/serialize.hpp"

namespace valvesim {

/// R_WP of a vertical panel whose z_P points at `heading_rad` (from north towards east), y_P
/// down: equal to PanelParams::R_WP() at heading_deg = RadToDeg(heading_rad).
Mat3 PanelRotation(double heading_rad);
/// Heading of the horizontal projection of z_P = R_WP.col(2) (its tilt is ignored).
double PanelHeading(const Mat3& R_WP);

struct ValveParams {
  Eigen::Vector2d position_P_m = Eigen::Vector2d::Zero();  // stem axis on the face, (x, y) in P
  double initial_angle_deg = 0.0;                          // cross-bar angle from x_P about z_P
  double breakaway_torque_Nm = 1.5;  // static friction: below it the valve does not move
  double viscous_Nm_s_rad = 0.5;     // viscous friction once turning
  double inertia_kgm2 = 0.01;        // handle, stem and mechanism about the stem axis
  bool has_end_stops = false;
  double min_angle_deg = -180.0;  // end stops (when has_end_stops)
  double max_angle_deg = 180.0;

  template <class A>
  void Serialize(A* a) {
    a->Visit("position_P_m", &position_P_m,
             {.doc = "stem position on the face (x right, y down), m"});
    a->Visit(
        "initial_angle_deg", &initial_angle_deg,
        {.doc = "cross-bar angle from x_P about z_P at t = 0, deg", .min = -360.0, .max = 360.0});
    a->Visit("breakaway_torque_Nm", &breakaway_torque_Nm,
             {.doc = "static friction torque, N m", .min = 0.0});
    a->Visit("viscous_Nm_s_rad", &viscous_Nm_s_rad,
             {.doc = "viscous friction, N m s/rad", .min = 0.0});
    a->Visit("inertia_kgm2", &inertia_kgm2,
             {.doc = "rotational inertia about the stem (handle + stem + mechanism), kg m^2",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("has_end_stops", &has_end_stops, {.doc = "limit the valve's travel"});
    a->Visit("min_angle_deg", &min_angle_deg, {.doc = "lower end stop, deg"});
    a->Visit("max_angle_deg", &max_angle_deg, {.doc = "upper end stop, deg"});
    a->Check(!has_end_stops || min_angle_deg < max_angle_deg, "max_angle_deg",
             "max_angle_deg > min_angle_deg (with has_end_stops)", [&] {
               return Got("max_angle_deg", max_angle_deg, "<=", "min_angle_deg", min_angle_deg);
             });
    a->Check(!has_end_stops || !(min_angle_deg < max_angle_deg) ||
                 (min_angle_deg <= initial_angle_deg && initial_angle_deg <= max_angle_deg),
             "initial_angle_deg", "initial_angle_deg within the end stops (with has_end_stops)",
             [&] {
               return Cat(FormatNumber(initial_angle_deg), " outside the end stops [",
                          FormatNumber(min_angle_deg), ", ", FormatNumber(max_angle_deg), "] deg");
             });
  }
};

/// The four valves of the PANDORA panel.
std::vector<ValveParams> DefaultValves();

struct PanelParams {
  // Default: where the default vehicle pose (0, 0, 5) is the nominal hover for valve 1
  // (NominalHoverX_WB, core/arm_ik.hpp): 1.27 m from the face, valve 1 right ahead of the arm.
  Vec3 position_W_m = Vec3(1.2744, -0.011, 5.1841);  // centre of the front face in W
  double heading_deg = 0.0;  // direction of z_P (a viewer facing the panel looks this way)
  double width_m = 0.8;
  double height_m = 0.5;
  double depth_m = 0.11;
  double stem_length_m = 0.11;  // face to cross-bar centre
  double crossbar_length_m = 0.10;
  double crossbar_diameter_m = 0.013;
  double stem_diameter_m = 0.012;
  std::vector<ValveParams> valves = DefaultValves();
  std::string template_image = "assets/panel_template.png";

  template <class A>
  void Serialize(A* a) {
    a->Visit("position_W_m", &position_W_m, {.doc = "centre of the front face in W (NED), m"});
    a->Visit(
        "heading_deg", &heading_deg,
        {.doc = "heading of z_P (into the panel) from north, deg", .min = -360.0, .max = 360.0});
    a->Visit("width_m", &width_m, {.doc = "face width along x_P, m", .min = 0.1, .max = 5.0});
    a->Visit("height_m", &height_m, {.doc = "face height along y_P, m", .min = 0.1, .max = 5.0});
    a->Visit("depth_m", &depth_m, {.doc = "panel thickness along z_P, m", .min = 0.01});
    a->Visit("stem_length_m", &stem_length_m,
             {.doc = "from the face to the cross-bar centre, m", .min = 0.01});
    a->Visit("crossbar_length_m", &crossbar_length_m, {.doc = "T-bar length, m", .min = 0.01});
    a->Visit("crossbar_diameter_m", &crossbar_diameter_m,
             {.doc = "T-bar diameter, m", .min = 0.002});
    a->Visit("stem_diameter_m", &stem_diameter_m, {.doc = "valve stem diameter, m", .min = 0.002});
    a->Visit("valves", &valves, {.doc = "the valves on the panel", .max_items = 64});
    a->Visit("template_image", &template_image,
             {.doc = "face texture and detector template (PNG)", .is_path = true});
    for (std::size_t k = 0; k < valves.size(); ++k) {
      const Eigen::Vector2d& xy = valves[k].position_P_m;
      a->Check(std::abs(xy.x()) <= width_m / 2 && std::abs(xy.y()) <= height_m / 2,
               Cat("valves/", std::to_string(k), "/position_P_m"),
               "a position on the panel face (|x| <= width_m / 2, |y| <= height_m / 2)", [&] {
                 return Cat(VectorText(xy), " on a ", FormatNumber(width_m), " x ",
                            FormatNumber(height_m), " m face");
               });
    }
  }

  /// R_WP: z_P horizontal at heading_deg, y_P down (= z_W).
  Mat3 R_WP() const;
  Pose3 X_WP() const;
  /// Pose of valve k's frame in P at cross-bar angle `angle_rad`.
  Pose3 X_PV(int k, double angle_rad) const;
};

}  // namespace valvesim
