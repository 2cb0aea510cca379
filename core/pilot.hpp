#pragma once
// A seeded, human-like teleoperator that records demonstrations the way the paper's pilot did
// in ROV mode: it watches the end-effector relative to the valve and sends joystick increments
// (core/teleop.hpp) to the hierarchical controller.
//
// The task, in the valve frame V (core/frames.hpp: z_V into the panel, x_V along the bar):
//   approach  from wherever E starts, along a curved path through a midpoint that differs per
//             demonstration, to a pre-grasp point `standoff` in front of the bar (-z_V); the
//             jaws start turning toward the bar (wrist roll) partway;
//   align     at the pre-grasp: turn E to the grasp orientation R_VE = I (z_E = z_V, x_E = x_V,
//             so the jaws, which close along y_E, straddle the bar) - the approach axis through
//             the controller's vehicle level, the jaws by the roll;
//   insert    straight along z_V to the grasp pose X_VE = I, never past it (E's z_V <= 0: no
//             closer to the panel face than the grasp requires);
//   settle    small corrections until within tolerance for dwell_s: done.
// Human traits, drawn per demonstration from its own stream Rng(seed, "pilot/<index>"): speed,
// perception delay (it acts on what it saw reaction_s ago), a start delay, hesitations
// (random pauses), a second-order "hand" with damping < 1 (small overshoots), move-and-wait
// corrections that undershoot a little, and the path's midpoint, spread over path_slots
// demonstrations so that five of them take visibly different routes.
//
// Inputs each control tick: the time, the observed X_VE (from navigation in the real loop)
// and R_BV, the valve's orientation seen from the vehicle (to express corrections in the
// joystick's vehicle axes). Output: one JoystickIncrement. No allocation per tick. The pilot
// keeps the last 256 observations: at control rates above ~100 Hz the longest delays plus its
// 1 s look-back no longer fit and it uses the oldest it has.
#include <array>
#include <cstdint>
#include <optional>

#include "core/controller_model.hpp"
#include "core/frames.hpp"
#include "core/rng.hpp"
#include "core/teleop.hpp"

namespace valvesim {

enum class PilotPhase { kWaiting, kApproach, kPregrasp, kAlign, kInsert, kSettle, kDone, kGaveUp };

/// "waiting", "approach", "pregrasp", "align", "insert", "settle", "done", "gave_up".
const char* PilotPhaseName(PilotPhase phase);

/// What one demonstration drew (for logs and tests).
struct PilotPlan {
  double speed_m_s = 0.0;
  double insert_speed_m_s = 0.0;
  double turn_rate_rad_s = 0.0;
  double reaction_s = 0.0;
  double start_delay_s = 0.0;
  double damping = 0.0;
  double correction_gain = 0.0;
  double standoff_m = 0.0;
  double roll_start = 0.0;     // fraction of the approach path
  double via_lateral_m = 0.0;  // midpoint offset across the straight path, in the panel plane
  double via_outward_m = 0.0;  // midpoint offset away from the panel
  Vec3 pregrasp_error_V_m = Vec3::Zero();
};

/// First problem with the parameters ("pilot.speed_max_m_s must be >= speed_min_m_s"), or "".
std::string PilotParamsProblem(const PilotParams& params);

class Pilot {
 public:
  /// Throws std::invalid_argument when PilotParamsProblem reports one, or demo_index < 0.
  Pilot(const PilotParams& params, std::uint64_t seed, int demo_index);

  /// One control tick; t_s increases from call to call. X_VE: observed pose of E in V.
  JoystickIncrement Step(double t_s, const Pose3& X_VE, const Mat3& R_BV);

  bool done() const { return phase_ == PilotPhase::kDone || phase_ == PilotPhase::kGaveUp; }
  bool succeeded() const { return phase_ == PilotPhase::kDone; }
  PilotPhase phase() const { return phase_; }
  const PilotPlan& plan() const { return plan_; }

 private:
  struct Seen {  // one observation
    double t_s = 0.0;
    Vec3 p_VE_V = Vec3::Zero();
    Eigen::Quaterniond q_VE = Eigen::Quaterniond::Identity();
  };
  static constexpr int kHistory = 256;

  void Record(double t_s, const Pose3& X_VE);
  const Seen& SeenAt(double t_s) const;
  bool Settled(double t_s) const;
  bool HandIdle() const;
  void StartApproach(double t_s);
  void Approach(double t_s, double dt_s, const Seen& seen);
  void Pregrasp(double t_s, const Seen& seen);
  void Align(double t_s, const Seen& seen);
  void Insert(double t_s, double dt_s);
  void Settle(double t_s, const Seen& seen);
  bool Hesitating(double t_s, double dt_s);
  void CorrectPosition(const Vec3& goal_V, const Seen& seen);
  JoystickIncrement Hand(double t_s, double dt_s, const Seen& seen, const Mat3& R_BV);
  Vec3 PathPoint(double s) const;

  PilotParams params_;
  PilotPlan plan_;
  Rng rng_;
  PilotPhase phase_ = PilotPhase::kWaiting;
  bool started_ = false;
  double t_start_s_ = 0.0;
  double t_prev_s_ = 0.0;
  double t_active_s_ = 0.0;              // last time the hand or a turn was moving
  std::optional<double> t_within_s_;     // since when the grasp has been within tolerance
  std::optional<double> pause_until_s_;  // a hesitation's end
  std::array<Seen, kHistory> seen_{};
  int seen_head_ = 0;
  int seen_count_ = 0;
  Vec3 hand_V_ = Vec3::Zero();  // where the pilot has put the target (its bookkeeping), V
  Vec3 hand_rate_V_ = Vec3::Zero();
  Vec3 aim_V_ = Vec3::Zero();        // where it wants the target
  Vec3 turn_left_V_ = Vec3::Zero();  // rotation still to dial in (rotation vector, V axes)
  bool roll_only_ = true;
  bool roll_started_ = false;
  Vec3 path_start_V_ = Vec3::Zero(), path_ctrl_V_ = Vec3::Zero(), pregrasp_V_ = Vec3::Zero();
  double path_length_m_ = 0.0;
  double progress_ = 0.0;
};

}  // namespace valvesim
