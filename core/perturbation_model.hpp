#pragma once
// Scheduled disturbances: pushes (a force held for a duration, or an impulse), the water
// current, camera occlusions and thruster failures (sim/perturbations.hpp says when each acts).
// The vehicle feels the current through its damping on the relative velocity.
#include <string>
#include <vector>

#include "core/frames.hpp"
#include "core/serialize.hpp"

namespace valvesim {

struct PushParams {
  std::string type = "force";  // "force": force_N for duration_s; "impulse": impulse_Ns
  double start_s = 0.0;
  double duration_s = 1.0;         // force only
  Vec3 force_N = Vec3::Zero();     // force only
  Vec3 impulse_Ns = Vec3::Zero();  // impulse only (applied over one physics step)
  std::string frame = "body";      // "body" (B axes, at the B origin) or "world" (W axes)

  template <class A>
  void Serialize(A* a) {
    a->Visit("type", &type, {.doc = "force (held) or impulse", .one_of = {"force", "impulse"}});
    a->Visit("start_s", &start_s, {.doc = "start time, s", .min = 0.0});
    a->Visit("duration_s", &duration_s,
             {.doc = "how long the force is held, s", .min = 0.0, .exclusive_min = true});
    a->Visit("force_N", &force_N, {.doc = "force (type force), N"});
    a->Visit("impulse_Ns", &impulse_Ns, {.doc = "impulse (type impulse), N s"});
    a->Visit("frame", &frame, {.doc = "axes of the vector", .one_of = {"body", "world"}});
    a->Check(type != "force" || impulse_Ns.isZero(), "impulse_Ns",
             "no impulse_Ns on a push of type \"force\" (it applies to \"impulse\" only)",
             [&] { return "a non-zero impulse"; });
    a->Check(type != "impulse" || force_N.isZero(), "force_N",
             "no force_N on a push of type \"impulse\" (it applies to \"force\" only)",
             [&] { return "a non-zero force"; });
  }
};

/// The camera sees nothing for a window of time (a silt cloud, a fish, a fouled lens): no frame
/// reaches perception in any camera.mode, so navigation carries the panel on its own.
struct CameraOcclusionParams {
  double start_s = 0.0;
  double duration_s = 1.0;

  template <class A>
  void Serialize(A* a) {
    a->Visit("start_s", &start_s, {.doc = "start of the occlusion, s", .min = 0.0});
    a->Visit("duration_s", &duration_s,
             {.doc = "how long the camera sees nothing, s", .min = 0.0, .exclusive_min = true});
  }
};

/// From start_s to the end of the run, thruster `thruster` (index into vehicle.thrusters)
/// delivers thrust_factor times the thrust it would (0: dead, 0.5: half; a fouled or failing
/// propeller). Nothing tells the controller. Several failures of one thruster multiply.
struct ThrusterFailureParams {
  int thruster = 0;
  double start_s = 0.0;
  double thrust_factor = 0.0;

  template <class A>
  void Serialize(A* a) {
    a->Visit("thruster", &thruster, {.doc = "index into vehicle.thrusters", .min = 0});
    a->Visit("start_s", &start_s, {.doc = "time of the failure, s", .min = 0.0});
    a->Visit("thrust_factor", &thrust_factor,
             {.doc = "fraction of its thrust the thruster still gives (0: none, 1: all)",
              .min = 0.0,
              .max = 1.0});
  }
};

struct CurrentParams {
  std::string model = "none";          // none | constant | step | gauss_markov
  Vec3 velocity_W_m_s = Vec3::Zero();  // constant value, or the value before the step, or the mean
  double step_time_s = 0.0;            // step: when it changes
  Vec3 step_velocity_W_m_s = Vec3::Zero();  // step: the value after
  double time_constant_s = 30.0;            // gauss_markov: correlation time
  Vec3 stddev_m_s = Vec3::Zero();           // gauss_markov: stationary std per axis

  template <class A>
  void Serialize(A* a) {
    a->Visit(
        "model", &model,
        {.doc = "water current model", .one_of = {"none", "constant", "step", "gauss_markov"}});
    a->Visit("velocity_W_m_s", &velocity_W_m_s,
             {.doc = "current in W (constant, before the step, or Gauss-Markov mean), m/s"});
    a->Visit("step_time_s", &step_time_s, {.doc = "step: time of the change, s", .min = 0.0});
    a->Visit("step_velocity_W_m_s", &step_velocity_W_m_s,
             {.doc = "step: current after the change, m/s"});
    a->Visit("time_constant_s", &time_constant_s,
             {.doc = "gauss_markov: correlation time, s", .min = 0.0, .exclusive_min = true});
    a->Visit("stddev_m_s", &stddev_m_s,
             {.doc = "gauss_markov: stationary std per axis, m/s", .min = 0.0});
  }
};

}  // namespace valvesim
