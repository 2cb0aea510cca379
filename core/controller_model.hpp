#pragma once
// Parameters of the hierarchical end-effector controller (core/hierarchical_controller.hpp) and
// of the simulated teleoperating pilot (core/pilot.hpp). Immutable after load; scenario
// sections "controller" and "pilot".
#include "core/frames.hpp"
#include "core/serialize.hpp"

namespace valvesim {

struct ControllerParams {
  // Vehicle body-velocity limits (the ones a pilot used on the real system).
  double max_surge_m_s = 0.5;
  double max_sway_m_s = 0.2;
  double max_heave_m_s = 0.5;
  double max_yaw_rate_rad_s = 0.3;
  // Coarse level: vehicle velocity per metre between the target and where the arm can put E.
  double reach_gain_1_s = 0.8;     // target out of the arm's reach
  double align_gain_1_s = 0.6;     // approach axis misaligned (target reachable)
  double yaw_gain_1_s = 0.8;       // yaw rate per rad of approach heading off approach_slew_rad
  double approach_slew_rad = 0.0;  // aligning, the vehicle turns until the arm's slew is this
  // Station keeping at the pose latched when the arm level takes over.
  double hold_gain_1_s = 0.5;
  double hold_yaw_gain_1_s = 0.5;
  // Hysteresis between the levels (rad of joint-limit margin, deg of approach error).
  double ik_enter_margin_rad = 0.03;  // back to an arm level only this far inside the limits
  double goal_margin_rad = 0.08;      // the vehicle brings the target this far inside
  double align_enter_deg = 2.0;       // the vehicle starts aligning the approach above this
  double align_exit_deg = 0.75;       // ... and stops below this
  // Keep-out: the arm's joints and the hull keep this far in front of the panel face.
  double keep_out_m = 0.03;
  double keep_out_gain_1_s = 0.8;  // approach speed allowed per metre of margin; back-off speed

  template <class A>
  void Serialize(A* a) {
    a->Visit("max_surge_m_s", &max_surge_m_s,
             {.doc = "surge velocity limit, m/s", .min = 0.0, .exclusive_min = true});
    a->Visit("max_sway_m_s", &max_sway_m_s,
             {.doc = "sway velocity limit, m/s", .min = 0.0, .exclusive_min = true});
    a->Visit("max_heave_m_s", &max_heave_m_s,
             {.doc = "heave velocity limit, m/s", .min = 0.0, .exclusive_min = true});
    a->Visit("max_yaw_rate_rad_s", &max_yaw_rate_rad_s,
             {.doc = "yaw rate limit, rad/s", .min = 0.0, .exclusive_min = true});
    a->Visit(
        "reach_gain_1_s", &reach_gain_1_s,
        {.doc = "vehicle velocity per metre of target beyond the arm's reach, 1/s", .min = 0.0});
    a->Visit("align_gain_1_s", &align_gain_1_s,
             {.doc = "vehicle velocity per metre to where the arm realises the approach, 1/s",
              .min = 0.0});
    a->Visit("yaw_gain_1_s", &yaw_gain_1_s,
             {.doc = "aligning: yaw rate per rad of approach heading (in A) off approach_slew_rad, "
                     "1/s",
              .min = 0.0});
    a->Visit("approach_slew_rad", &approach_slew_rad,
             {.doc = "aligning: the vehicle yaws until the desired approach heading in A is this "
                     "slew (0: the vehicle faces along the approach), rad",
              .min = -kPi,
              .max = kPi});
    a->Visit(
        "hold_gain_1_s", &hold_gain_1_s,
        {.doc = "station keeping: velocity per metre from the held position, 1/s", .min = 0.0});
    a->Visit("hold_yaw_gain_1_s", &hold_yaw_gain_1_s,
             {.doc = "station keeping: yaw rate per rad from the held heading, 1/s", .min = 0.0});
    a->Visit("ik_enter_margin_rad", &ik_enter_margin_rad,
             {.doc = "joint-limit margin the IK needs to take over from the vehicle, rad",
              .min = 0.0,
              .max = 0.5});
    a->Visit(
        "goal_margin_rad", &goal_margin_rad,
        {.doc = "joint-limit margin the vehicle aims the target at, rad", .min = 0.0, .max = 0.5});
    a->Visit(
        "align_enter_deg", &align_enter_deg,
        {.doc = "approach error above which the vehicle aligns it, deg", .min = 0.0, .max = 90.0});
    a->Visit(
        "align_exit_deg", &align_exit_deg,
        {.doc = "approach error below which the alignment stops, deg", .min = 0.0, .max = 90.0});
    a->Visit("keep_out_m", &keep_out_m,
             {.doc = "keep-out: the arm's joints (less their link radius) and the hull stay this "
                     "far in front of the panel face, the vehicle backing off before the arm "
                     "swings closer; 0 turns the keep-out off, m",
              .min = 0.0,
              .max = 1.0});
    a->Visit("keep_out_gain_1_s", &keep_out_gain_1_s,
             {.doc = "keep-out: the vehicle approaches the face no faster than this times the "
                     "clearance's margin over keep_out_m, and backs off at this times what the "
                     "clearance lacks, 1/s",
              .min = 0.0,
              .exclusive_min = true});
    // Hysteresis: each level hands over only once well inside the other's region.
    a->Check(align_exit_deg <= align_enter_deg, "align_exit_deg",
             "align_exit_deg <= align_enter_deg", [&] {
               return Got("align_exit_deg", align_exit_deg, ">", "align_enter_deg",
                          align_enter_deg);
             });
    a->Check(ik_enter_margin_rad <= goal_margin_rad, "ik_enter_margin_rad",
             "ik_enter_margin_rad <= goal_margin_rad", [&] {
               return Got("ik_enter_margin_rad", ik_enter_margin_rad, ">", "goal_margin_rad",
                          goal_margin_rad);
             });
  }
};

// The simulated pilot. Every range [min, max] is sampled once per demonstration (uniformly,
// from the demonstration's own random stream), so five demonstrations differ the way five
// human ones would: speed, reaction time, hesitations, hand damping (overshoot), path shape.
struct PilotParams {
  double speed_min_m_s = 0.03;  // cruise speed of the hand along the approach path
  double speed_max_m_s = 0.06;
  double insert_speed_min_m_s = 0.01;  // speed of the final insertion along z_V
  double insert_speed_max_m_s = 0.02;
  double turn_rate_min_rad_s = 0.15;  // how fast orientation corrections are dialled in
  double turn_rate_max_rad_s = 0.30;
  double reaction_min_s = 0.15;  // perception delay: the pilot acts on old images
  double reaction_max_s = 0.35;
  double start_delay_min_s = 0.3;  // before the first move
  double start_delay_max_s = 1.0;
  double hesitation_rate_hz = 0.15;  // mean pauses per second of motion
  double hesitation_min_s = 0.3;
  double hesitation_max_s = 1.2;
  double damping_min = 0.6;  // hand damping ratio (< 1: small overshoots)
  double damping_max = 0.9;
  double hand_bandwidth_rad_s = 3.0;  // natural frequency of the hand
  // The path's midpoint spreads over +-this across demos. Half way to the valve the paths are
  // about 60% as far apart as their midpoints: +-0.12 m keeps adjacent ones >= 3 cm apart there
  // (the paper's Fig. 10; +-0.10 m gave 2.97-4.1 cm over seeds 1-3).
  double via_spread_m = 0.12;
  double via_jitter_m = 0.008;      // random offset of each demo's midpoint in its slot
  double via_outward_max_m = 0.02;  // midpoint pulled away from the panel by up to this
  int path_slots = 5;               // demonstrations the midpoints are spread over
  double standoff_min_m = 0.035;    // pre-grasp distance in front of the cross-bar (-z_V)
  double standoff_max_m = 0.06;
  double pregrasp_error_m = 0.004;  // aim error at the pre-grasp (std, per axis)
  double roll_start_min = 0.3;      // fraction of the approach when jaws start turning
  double roll_start_max = 0.8;
  double correction_gain_min = 0.8;  // move-and-wait corrections undershoot a little
  double correction_gain_max = 1.0;
  double settle_speed_m_s = 0.002;      // the pilot waits for the image to be this still...
  double settle_rate_deg_s = 1.0;       // ... and this
  double pregrasp_tolerance_m = 0.005;  // good enough at the pre-grasp to start aligning
  // Good enough: well inside the gripper's tolerances, and no tighter than the arm on a
  // floating vehicle can hold (its passive roll and pitch sway the approach by 1-2 deg). The
  // pilot sees the scene late (reaction_*_s), so what it accepts is tighter than the 2 deg
  // the grasp must meet: at 2 deg, grasps ended up to 2.4 deg off.
  double align_tolerance_deg = 1.5;     // good enough to insert / to stop
  double position_tolerance_m = 0.004;  // good enough at the grasp
  double dwell_s = 1.0;                 // held within tolerance that long: done
  double timeout_s = 150.0;             // gives up (not done successfully)

  template <class A>
  void Serialize(A* a) {
    a->Visit("speed_min_m_s", &speed_min_m_s,
             {.doc = "slowest approach speed of the hand, m/s", .min = 0.0, .exclusive_min = true});
    a->Visit("speed_max_m_s", &speed_max_m_s,
             {.doc = "fastest approach speed of the hand, m/s", .min = 0.0, .exclusive_min = true});
    a->Visit("insert_speed_min_m_s", &insert_speed_min_m_s,
             {.doc = "slowest insertion speed along z_V, m/s", .min = 0.0, .exclusive_min = true});
    a->Visit("insert_speed_max_m_s", &insert_speed_max_m_s,
             {.doc = "fastest insertion speed along z_V, m/s", .min = 0.0, .exclusive_min = true});
    a->Visit(
        "turn_rate_min_rad_s", &turn_rate_min_rad_s,
        {.doc = "slowest orientation correction rate, rad/s", .min = 0.0, .exclusive_min = true});
    a->Visit(
        "turn_rate_max_rad_s", &turn_rate_max_rad_s,
        {.doc = "fastest orientation correction rate, rad/s", .min = 0.0, .exclusive_min = true});
    a->Visit("reaction_min_s", &reaction_min_s,
             {.doc = "shortest perception delay, s", .min = 0.0, .max = 1.0});
    a->Visit("reaction_max_s", &reaction_max_s,
             {.doc = "longest perception delay, s", .min = 0.0, .max = 1.0});
    a->Visit("start_delay_min_s", &start_delay_min_s,
             {.doc = "shortest wait before the first move, s", .min = 0.0});
    a->Visit("start_delay_max_s", &start_delay_max_s,
             {.doc = "longest wait before the first move, s", .min = 0.0});
    a->Visit("hesitation_rate_hz", &hesitation_rate_hz,
             {.doc = "mean pauses per second of motion, 1/s", .min = 0.0});
    a->Visit("hesitation_min_s", &hesitation_min_s, {.doc = "shortest pause, s", .min = 0.0});
    a->Visit("hesitation_max_s", &hesitation_max_s, {.doc = "longest pause, s", .min = 0.0});
    a->Visit("damping_min", &damping_min,
             {.doc = "lowest hand damping ratio (< 1 overshoots)", .min = 0.2, .max = 2.0});
    a->Visit("damping_max", &damping_max,
             {.doc = "highest hand damping ratio", .min = 0.2, .max = 2.0});
    a->Visit("hand_bandwidth_rad_s", &hand_bandwidth_rad_s,
             {.doc = "natural frequency of the hand dynamics, rad/s", .min = 0.1, .max = 20.0});
    a->Visit("via_spread_m", &via_spread_m,
             {.doc = "path midpoints spread over +- this across demonstrations, m", .min = 0.0});
    a->Visit("via_jitter_m", &via_jitter_m,
             {.doc = "random midpoint offset within a demonstration's slot, m", .min = 0.0});
    a->Visit("via_outward_max_m", &via_outward_max_m,
             {.doc = "midpoint pulled away from the panel by up to this, m", .min = 0.0});
    a->Visit("path_slots", &path_slots,
             {.doc = "number of demonstrations the path midpoints are spread over", .min = 1});
    a->Visit("standoff_min_m", &standoff_min_m,
             {.doc = "shortest pre-grasp distance in front of the cross-bar, m", .min = 0.0});
    a->Visit("standoff_max_m", &standoff_max_m,
             {.doc = "longest pre-grasp distance in front of the cross-bar, m", .min = 0.0});
    a->Visit("pregrasp_error_m", &pregrasp_error_m,
             {.doc = "std of the pilot's aim error at the pre-grasp, per axis, m", .min = 0.0});
    a->Visit("roll_start_min", &roll_start_min,
             {.doc = "earliest fraction of the approach when the jaws start turning",
              .min = 0.0,
              .max = 1.0});
    a->Visit("roll_start_max", &roll_start_max,
             {.doc = "latest fraction of the approach when the jaws start turning",
              .min = 0.0,
              .max = 1.0});
    a->Visit("correction_gain_min", &correction_gain_min,
             {.doc = "smallest fraction of a seen error corrected per move-and-wait step",
              .min = 0.1,
              .max = 1.0});
    a->Visit("correction_gain_max", &correction_gain_max,
             {.doc = "largest fraction of a seen error corrected per move-and-wait step",
              .min = 0.1,
              .max = 1.0});
    a->Visit("settle_speed_m_s", &settle_speed_m_s,
             {.doc = "image still enough to judge: speed below, m/s",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("settle_rate_deg_s", &settle_rate_deg_s,
             {.doc = "image still enough to judge: turn rate below, deg/s",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit(
        "pregrasp_tolerance_m", &pregrasp_tolerance_m,
        {.doc = "position error accepted at the pre-grasp, m", .min = 0.0, .exclusive_min = true});
    a->Visit("align_tolerance_deg", &align_tolerance_deg,
             {.doc = "orientation error accepted before inserting and at the end, deg",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("position_tolerance_m", &position_tolerance_m,
             {.doc = "position error accepted at the grasp, m", .min = 0.0, .exclusive_min = true});
    a->Visit("dwell_s", &dwell_s, {.doc = "time held within tolerance before done, s", .min = 0.0});
    a->Visit("timeout_s", &timeout_s,
             {.doc = "the pilot gives up after this, s",
              .min = 0.0,
              .max = 3600.0,
              .exclusive_min = true});
    Range(a, "speed", speed_min_m_s, speed_max_m_s, "_m_s");
    Range(a, "insert_speed", insert_speed_min_m_s, insert_speed_max_m_s, "_m_s");
    Range(a, "turn_rate", turn_rate_min_rad_s, turn_rate_max_rad_s, "_rad_s");
    Range(a, "reaction", reaction_min_s, reaction_max_s, "_s");
    Range(a, "start_delay", start_delay_min_s, start_delay_max_s, "_s");
    Range(a, "hesitation", hesitation_min_s, hesitation_max_s, "_s");
    Range(a, "damping", damping_min, damping_max, "");
    Range(a, "standoff", standoff_min_m, standoff_max_m, "_m");
    Range(a, "roll_start", roll_start_min, roll_start_max, "");
    Range(a, "correction_gain", correction_gain_min, correction_gain_max, "");
  }

 private:
  // Each [min, max] pair is sampled uniformly: min <= max.
  template <class A>
  static void Range(A* a, const std::string& stem, double lo, double hi, const std::string& unit) {
    const std::string lo_name = Cat(stem, "_min", unit), hi_name = Cat(stem, "_max", unit);
    a->Check(lo <= hi, hi_name, Cat(hi_name, " >= ", lo_name),
             [&] { return Got(hi_name.c_str(), hi, "<", lo_name.c_str(), lo); });
  }
};

}  // namespace valvesim
