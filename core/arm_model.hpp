#pragma once
// Arm parameters: the ECA (CSIP) 5E Micro, 4 revolute joints + a two-jaw gripper, as in the
// PANDORA-era UWSim model. One source of truth for the kinematics (core/) and the multibody
// (sim/). Frames: A is the arm base, fixed in B at mount_position_B_m with R_BA = I. At zero
// joint angles every link frame is parallel to A; each joint's origin is offset from the
// previous one by the *_offset_m vector, expressed in the previous link's frame:
//   slew      about z, at A's origin
//   elevation about y, at elevation_offset_m in the slew link
//   elbow     about y, at elbow_offset_m in the upper-arm link
//   roll      about z, at roll_offset_m in the forearm link
//   E (tool centre point between the jaws) at tool_offset_m in the wrist link; z_E = approach.
#include <array>
#include <string>

#include "core/frames.hpp"
#include "core/serialize.hpp"

namespace valvesim {

struct JointParams {
  double min_rad = -kPi;
  double max_rad = kPi;
  bool continuous = false;        // no limits (the roll joint)
  double max_speed_rad_s = 0.73;  // motor speed limit
  double max_torque_Nm = 40.0;    // motor torque limit
  double link_mass_kg = 1.0;      // dry mass of the link this joint moves (inertia and weight)
  double initial_rad = 0.0;       // joint angle at t = 0
  // Physical model of the link this joint moves (sim/), in the link's own frame (the frame
  // of ArmLinkPoses_A: origin on the joint axis, parallel to A at zero angles).
  Vec3 link_com_m = Vec3::Zero();                   // centre of mass in the link frame
  Vec3 link_inertia_kgm2 = Vec3(1e-3, 1e-3, 1e-3);  // principal moments about the CoM, link axes
  double link_buoyancy_N = 0.0;                     // displaced-water force, acting at the CoM
  double link_radius_m = 0.03;                      // collision capsule radius
  double position_gain_1_s = 10.0;                  // servo: joint rate = gain * angle error

  template <class A>
  void Serialize(A* a) {
    a->Visit("min_rad", &min_rad, {.doc = "lower joint limit, rad"});
    a->Visit("max_rad", &max_rad, {.doc = "upper joint limit, rad"});
    a->Visit("continuous", &continuous, {.doc = "joint without limits"});
    a->Visit("max_speed_rad_s", &max_speed_rad_s,
             {.doc = "joint speed limit, rad/s", .min = 0.0, .exclusive_min = true});
    a->Visit("max_torque_Nm", &max_torque_Nm,
             {.doc = "motor torque limit, N m", .min = 0.0, .exclusive_min = true});
    a->Visit(
        "link_mass_kg", &link_mass_kg,
        {.doc = "mass of the link moved by this joint, kg", .min = 0.0, .exclusive_min = true});
    a->Visit("initial_rad", &initial_rad, {.doc = "joint angle at t = 0, rad"});
    a->Visit("link_com_m", &link_com_m, {.doc = "link centre of mass in the link frame, m"});
    a->Visit("link_inertia_kgm2", &link_inertia_kgm2,
             {.doc = "link principal moments of inertia about its CoM (link axes), kg m^2",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("link_buoyancy_N", &link_buoyancy_N,
             {.doc = "buoyancy of the link (weight of displaced water) at its CoM, N", .min = 0.0});
    a->Visit("link_radius_m", &link_radius_m,
             {.doc = "collision capsule radius of the link, m", .min = 0.0, .exclusive_min = true});
    a->Visit("position_gain_1_s", &position_gain_1_s,
             {.doc = "joint servo: commanded rate = gain * angle error (+ rate feed-forward), "
                     "within max_speed_rad_s and max_torque_Nm, 1/s",
              .min = 0.0,
              .exclusive_min = true});
    a->Check(continuous || min_rad < max_rad, "max_rad", "max_rad > min_rad (unless continuous)",
             [&] { return Got("max_rad", max_rad, "<=", "min_rad", min_rad); });
    a->Check(
        continuous || !(min_rad < max_rad) || (min_rad <= initial_rad && initial_rad <= max_rad),
        "initial_rad", "min_rad <= initial_rad <= max_rad (unless continuous)", [&] {
          return Cat(FormatNumber(initial_rad), " outside [", FormatNumber(min_rad), ", ",
                     FormatNumber(max_rad), "]");
        });
  }
};

struct GripperParams {
  double open_width_m = 0.06;    // distance between jaws when open
  double closed_width_m = 0.01;  // distance between jaws when fully closed (on nothing)
  double close_time_s = 1.0;     // open -> closed
  double jaw_length_m = 0.05;    // along z_E
  // Jaws: two boxes on the wrist link, closing along y_E, jaw_width_m wide along x_E, their
  // tips jaw_tip_beyond_tcp_m past E along z_E; the gap moves kinematically.
  double jaw_width_m = 0.02;
  double jaw_thickness_m = 0.008;
  double jaw_tip_beyond_tcp_m = 0.005;
  double hold_force_N = 500.0;  // the grasp slips beyond this force (N) / torque (N m)

  template <class A>
  void Serialize(A* a) {
    a->Visit("open_width_m", &open_width_m, {.doc = "jaw gap when open, m", .min = 0.0});
    a->Visit("closed_width_m", &closed_width_m, {.doc = "jaw gap when closed, m", .min = 0.0});
    a->Visit("close_time_s", &close_time_s, {.doc = "time to close fully, s", .min = 0.0});
    a->Visit("jaw_length_m", &jaw_length_m, {.doc = "jaw length along z_E, m", .min = 0.0});
    a->Visit("jaw_width_m", &jaw_width_m,
             {.doc = "jaw width along x_E, m", .min = 0.0, .exclusive_min = true});
    a->Visit("jaw_thickness_m", &jaw_thickness_m,
             {.doc = "jaw thickness along y_E (closing direction), m",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("jaw_tip_beyond_tcp_m", &jaw_tip_beyond_tcp_m,
             {.doc = "how far the jaw tips reach past E along z_E, m"});
    a->Visit("hold_force_N", &hold_force_N,
             {.doc = "grasp strength: largest force (N) and torque (N m) the grasp transmits",
              .min = 0.0,
              .exclusive_min = true});
    a->Check(closed_width_m < open_width_m, "closed_width_m", "closed_width_m < open_width_m", [&] {
      return Got("closed_width_m", closed_width_m, ">=", "open_width_m", open_width_m);
    });
  }
};

struct ArmParams {
  Vec3 mount_position_B_m = Vec3(0.74, -0.011, 0.3856);
  Vec3 elevation_offset_m = Vec3(0.1065, 0.0, 0.0);
  Vec3 elbow_offset_m = Vec3(0.23332, 0.0, 0.0);
  Vec3 roll_offset_m = Vec3(0.103, 0.0, 0.201);
  Vec3 tool_offset_m = Vec3(0.0, 0.0, 0.05);
  // Link physics: each link a cylinder of its segment (radius link_radius_m); wet weight about
  // half the dry weight (aluminium housings, oil-filled).
  JointParams slew{.min_rad = -0.43,
                   .max_rad = 1.54,
                   .link_mass_kg = 1.5,
                   .initial_rad = 0.45,
                   .link_com_m = Vec3(0.053, 0.0, 0.0),
                   .link_inertia_kgm2 = Vec3(0.0015, 0.0022, 0.0022),
                   .link_buoyancy_N = 7.36,
                   .link_radius_m = 0.045};
  JointParams elevation{.min_rad = -0.1,
                        .max_rad = 1.45,
                        .link_mass_kg = 2.0,
                        .initial_rad = 1.25,
                        .link_com_m = Vec3(0.117, 0.0, 0.0),
                        .link_inertia_kgm2 = Vec3(0.0012, 0.0097, 0.0097),
                        .link_buoyancy_N = 9.81,
                        .link_radius_m = 0.035};
  JointParams elbow{.min_rad = -1.22,
                    .max_rad = 0.645,
                    .link_mass_kg = 1.5,
                    .initial_rad = -0.30,
                    .link_com_m = Vec3(0.0515, 0.0, 0.1005),
                    .link_inertia_kgm2 = Vec3(0.0053, 0.0064, 0.0020),
                    .link_buoyancy_N = 7.36,
                    .link_radius_m = 0.035};
  JointParams roll{.continuous = true,
                   .link_mass_kg = 1.0,
                   .link_com_m = Vec3(0.0, 0.0, 0.03),
                   .link_inertia_kgm2 = Vec3(0.0012, 0.0012, 0.0005),
                   .link_buoyancy_N = 4.9,
                   .link_radius_m = 0.03};
  GripperParams gripper;

  /// The joints in kinematic order: slew, elevation, elbow, roll.
  std::array<const JointParams*, 4> joints() const { return {&slew, &elevation, &elbow, &roll}; }

  template <class A>
  void Serialize(A* a) {
    a->Visit("mount_position_B_m", &mount_position_B_m, {.doc = "arm base in the body frame, m"});
    a->Visit("elevation_offset_m", &elevation_offset_m,
             {.doc = "elevation joint origin in the slew link, m"});
    a->Visit("elbow_offset_m", &elbow_offset_m, {.doc = "elbow joint origin in the upper arm, m"});
    a->Visit("roll_offset_m", &roll_offset_m, {.doc = "roll joint origin in the forearm, m"});
    a->Visit("tool_offset_m", &tool_offset_m,
             {.doc = "tool centre point (E) in the wrist link, m"});
    a->Visit("slew", &slew, {.doc = "joint 1, about z"});
    a->Visit("elevation", &elevation, {.doc = "joint 2, about y"});
    a->Visit("elbow", &elbow, {.doc = "joint 3, about y"});
    a->Visit("roll", &roll, {.doc = "joint 4, about z (wrist roll)"});
    a->Visit("gripper", &gripper, {.doc = "two-jaw gripper"});
    // The kinematics (core/arm_ik.hpp) are those of a planar arm: the elevation and elbow axes
    // parallel, every link offset in the slew link's x-z plane, the tool on the roll axis.
    const char* planar =
        "0 (a planar arm: link offsets in the x-z plane, the tool on the roll axis)";
    a->Check(elevation_offset_m.y() == 0.0, "elevation_offset_m/1", planar,
             [&] { return FormatNumber(elevation_offset_m.y()); });
    a->Check(elbow_offset_m.y() == 0.0, "elbow_offset_m/1", planar,
             [&] { return FormatNumber(elbow_offset_m.y()); });
    a->Check(roll_offset_m.y() == 0.0, "roll_offset_m/1", planar,
             [&] { return FormatNumber(roll_offset_m.y()); });
    a->Check(tool_offset_m.x() == 0.0, "tool_offset_m/0", planar,
             [&] { return FormatNumber(tool_offset_m.x()); });
    a->Check(tool_offset_m.y() == 0.0, "tool_offset_m/1", planar,
             [&] { return FormatNumber(tool_offset_m.y()); });
  }
};

}  // namespace valvesim
