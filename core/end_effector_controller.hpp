#pragma once
// The end-effector controller of the intervention (docs/architecture.md, "The intervention"):
// the interface a controller of one's own implements to take the place of the hierarchical
// controller (core/hierarchical_controller.hpp, the one valvesim ships and uses by default).
//
// Every control tick of the reach, grasp and retreat, the intervention asks it to turn a
// desired pose of the tool centre point E into commands:
//   in   DesiredEePose target  the desired X_BE (E in the body frame B; position m, rotation),
//                              whether to align the approach axis z_E with the vehicle, and
//                              the estimated panel face X_BF (for a keep-out), if known;
//        ArmJoints q           the joint encoders (slew, elevation, elbow, roll), rad;
//        Pose3 X_WB            the vehicle pose estimate in W (EKF position, IMU attitude).
//   out  ControllerOutput      q_target (joint position targets, rad, for the arm's servos)
//                              and nu_B (body velocity setpoint (u, v, w [m/s], r [rad/s]) in
//                              B for the vehicle's velocity controller); level, switched and
//                              ik_fallback go to trajectory.csv and events.jsonl, the rest is
//                              informative.
// Reset(X_WB) is called when the reach starts (the valve is found) and again before each
// re-approach after a retreat. Implementations must be deterministic (no clock, no global
// random state) for a run to stay reproducible, and should not allocate per tick.
//
// Plug one in through EpisodeSpec::controller (sim/simulation.hpp); it must outlive the
// Simulation. The turn and the release keep the intervention's own wrist and station-keeping
// commands.
//
// The types of the interface (DesiredEePose, ControllerOutput, ControlLevel, BodyVelocity) are
// declared with the hierarchical controller, which this header includes at its end.
#include <cstdint>

#include "core/arm_kinematics.hpp"
#include "core/frames.hpp"

namespace valvesim {

struct DesiredEePose;
struct ControllerOutput;

class EndEffectorController {
 public:
  virtual ~EndEffectorController() = default;

  /// Starts over at the vehicle pose estimate X_WB (W).
  virtual void Reset(const Pose3& X_WB) = 0;
  /// One control tick (see the file comment for the frames and units).
  virtual ControllerOutput Step(const DesiredEePose& target, const ArmJoints& q,
                                const Pose3& X_WB) = 0;
  /// Ticks that fell back from the arm to the vehicle (ControllerOutput::ik_fallback) so far:
  /// metrics.json's ik_fallbacks.
  virtual std::int64_t ik_fallbacks() const = 0;
};

}  // namespace valvesim

// The interface's types (after the interface: that header derives from it).
#include "core/hierarchical_controller.hpp"
