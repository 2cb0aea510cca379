#include "core/pilot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace valvesim {
namespace {

constexpr double kLookBack_s = 1.0;  // how long the pilot watches to judge the image still

// Speed factor along a path at progress s in [0, 1]: eases in and out.
double EaseFactor(double s) { return std::clamp(std::min(s, 1.0 - s) / 0.15, 0.15, 1.0); }

// Rotation (vector, V axes) about E's approach axis that turns the jaws x_E onto the bar x_V.
Vec3 RollError_V(const Mat3& R_VE) {
  const Vec3 z = R_VE.col(2);
  const Vec3 x = R_VE.col(0);
  Vec3 x_bar = Vec3::UnitX() - Vec3::UnitX().dot(z) * z;
  if (x_bar.norm() < 1e-9) return Vec3::Zero();
  x_bar.normalize();
  return std::atan2(x.cross(x_bar).dot(z), x.dot(x_bar)) * z;
}

// Rotation (vector, V axes) that takes R_VE to the grasp orientation I: I = R_err * R_VE.
Vec3 GraspRotationError_V(const Mat3& R_VE) {
  const Eigen::AngleAxisd aa(Mat3(R_VE.transpose()));
  return aa.angle() * aa.axis();
}

}  // namespace

const char* PilotPhaseName(PilotPhase phase) {
  switch (phase) {
    case PilotPhase::kWaiting:
      return "waiting";
    case PilotPhase::kApproach:
      return "approach";
    case PilotPhase::kPregrasp:
      return "pregrasp";
    case PilotPhase::kAlign:
      return "align";
    case PilotPhase::kInsert:
      return "insert";
    case PilotPhase::kSettle:
      return "settle";
    case PilotPhase::kDone:
      return "done";
    case PilotPhase::kGaveUp:
      return "gave_up";
  }
  return "unknown";
}

std::string PilotParamsProblem(const PilotParams& p) {
  struct Range {
    const char* lo_name;
    const char* hi_name;
    double lo, hi;
  };
  const Range ranges[] = {
      {"speed_min_m_s", "speed_max_m_s", p.speed_min_m_s, p.speed_max_m_s},
      {"insert_speed_min_m_s", "insert_speed_max_m_s", p.insert_speed_min_m_s,
       p.insert_speed_max_m_s},
      {"turn_rate_min_rad_s", "turn_rate_max_rad_s", p.turn_rate_min_rad_s, p.turn_rate_max_rad_s},
      {"reaction_min_s", "reaction_max_s", p.reaction_min_s, p.reaction_max_s},
      {"start_delay_min_s", "start_delay_max_s", p.start_delay_min_s, p.start_delay_max_s},
      {"hesitation_min_s", "hesitation_max_s", p.hesitation_min_s, p.hesitation_max_s},
      {"damping_min", "damping_max", p.damping_min, p.damping_max},
      {"standoff_min_m", "standoff_max_m", p.standoff_min_m, p.standoff_max_m},
      {"roll_start_min", "roll_start_max", p.roll_start_min, p.roll_start_max},
      {"correction_gain_min", "correction_gain_max", p.correction_gain_min, p.correction_gain_max},
  };
  for (const Range& r : ranges) {
    if (!(r.hi >= r.lo)) {
      return std::string("pilot.") + r.hi_name + " must be >= " + r.lo_name + " (" +
             std::to_string(r.lo) + "), got " + std::to_string(r.hi);
    }
  }
  if (p.reaction_max_s + kLookBack_s > 2.0) {
    return "pilot.reaction_max_s must be <= " + std::to_string(2.0 - kLookBack_s) + " s, got " +
           std::to_string(p.reaction_max_s);
  }
  return "";
}

Pilot::Pilot(const PilotParams& params, std::uint64_t seed, int demo_index)
    : params_(params), rng_(seed, "pilot/" + std::to_string(demo_index)) {
  const std::string problem = PilotParamsProblem(params);
  if (!problem.empty()) throw std::invalid_argument(problem);
  if (demo_index < 0) throw std::invalid_argument("pilot demo_index must be >= 0");
  PilotPlan& plan = plan_;
  plan.speed_m_s = rng_.Uniform(params.speed_min_m_s, params.speed_max_m_s);
  plan.insert_speed_m_s = rng_.Uniform(params.insert_speed_min_m_s, params.insert_speed_max_m_s);
  plan.turn_rate_rad_s = rng_.Uniform(params.turn_rate_min_rad_s, params.turn_rate_max_rad_s);
  plan.reaction_s = rng_.Uniform(params.reaction_min_s, params.reaction_max_s);
  plan.start_delay_s = rng_.Uniform(params.start_delay_min_s, params.start_delay_max_s);
  plan.damping = rng_.Uniform(params.damping_min, params.damping_max);
  plan.correction_gain = rng_.Uniform(params.correction_gain_min, params.correction_gain_max);
  plan.standoff_m = rng_.Uniform(params.standoff_min_m, params.standoff_max_m);
  plan.roll_start = rng_.Uniform(params.roll_start_min, params.roll_start_max);
  // Midpoints spread evenly over the slots, taken in an interleaved order (5: 0, 2, 4, 1, 3).
  const int n = params.path_slots;
  const int stride = (n % 2 == 1 && n > 2) ? 2 : 1;
  const int slot = (stride * demo_index) % n;
  const double centre = n > 1 ? -1.0 + 2.0 * slot / (n - 1.0) : 0.0;
  plan.via_lateral_m = params.via_spread_m * centre + rng_.Uniform(-1.0, 1.0) * params.via_jitter_m;
  plan.via_outward_m = rng_.Uniform(0.0, params.via_outward_max_m);
  for (int i = 0; i < 3; ++i)
    plan.pregrasp_error_V_m[i] = rng_.Normal(0.0, params.pregrasp_error_m);
}

void Pilot::Record(double t_s, const Pose3& X_VE) {
  seen_head_ = (seen_head_ + 1) % kHistory;
  seen_[seen_head_] = {t_s, X_VE.translation(), Eigen::Quaterniond(X_VE.linear())};
  seen_count_ = std::min(seen_count_ + 1, kHistory);
}

const Pilot::Seen& Pilot::SeenAt(double t_s) const {
  // The newest observation no later than t_s, or the oldest one kept.
  int index = seen_head_;
  for (int k = 0; k < seen_count_ - 1; ++k) {
    if (seen_[index].t_s <= t_s) break;
    index = (index + kHistory - 1) % kHistory;
  }
  return seen_[index];
}

bool Pilot::HandIdle() const {
  return (aim_V_ - hand_V_).norm() < 5e-4 && hand_rate_V_.norm() < 1e-3 && turn_left_V_.isZero();
}

bool Pilot::Settled(double t_s) const {
  // The pilot has stopped moving the stick long enough to see the effect, and the (delayed)
  // image has been still for a moment.
  if (!HandIdle() || t_s - t_active_s_ < plan_.reaction_s + kLookBack_s) return false;
  const Seen& now = SeenAt(t_s - plan_.reaction_s);
  const Seen& before = SeenAt(t_s - plan_.reaction_s - kLookBack_s);
  const double dt = std::max(now.t_s - before.t_s, 1e-9);
  const double speed = (now.p_VE_V - before.p_VE_V).norm() / dt;
  const double rate = now.q_VE.angularDistance(before.q_VE) / dt;
  return speed < params_.settle_speed_m_s && rate < DegToRad(params_.settle_rate_deg_s);
}

bool Pilot::Hesitating(double t_s, double dt_s) {
  if (pause_until_s_ && t_s < *pause_until_s_) return true;
  if (rng_.Uniform() < params_.hesitation_rate_hz * dt_s) {
    pause_until_s_ = t_s + rng_.Uniform(params_.hesitation_min_s, params_.hesitation_max_s);
    return true;
  }
  return false;
}

Vec3 Pilot::PathPoint(double s) const {
  // Quadratic Bezier from the start through the midpoint (at s = 0.5) to the pre-grasp.
  return (1 - s) * (1 - s) * path_start_V_ + 2 * (1 - s) * s * path_ctrl_V_ + s * s * pregrasp_V_;
}

void Pilot::StartApproach(double) {
  pregrasp_V_ = Vec3(0.0, 0.0, -plan_.standoff_m) + plan_.pregrasp_error_V_m;
  pregrasp_V_.z() = std::min(pregrasp_V_.z(), -0.5 * plan_.standoff_m);
  path_start_V_ = hand_V_;
  const Vec3 chord = pregrasp_V_ - path_start_V_;
  Vec3 across = Vec3::UnitZ().cross(chord);  // in the panel plane, across the straight path
  across = across.norm() > 1e-6 ? across.normalized() : Vec3::UnitX();
  const Vec3 via = 0.5 * (path_start_V_ + pregrasp_V_) + plan_.via_lateral_m * across -
                   plan_.via_outward_m * Vec3::UnitZ();
  path_ctrl_V_ = 2.0 * via - 0.5 * (path_start_V_ + pregrasp_V_);
  path_length_m_ = 0.0;
  for (int k = 0; k < 32; ++k)
    path_length_m_ += (PathPoint((k + 1) / 32.0) - PathPoint(k / 32.0)).norm();
  path_length_m_ = std::max(path_length_m_, 1e-3);
  progress_ = 0.0;
  phase_ = PilotPhase::kApproach;
}

void Pilot::Approach(double t_s, double dt_s, const Seen& seen) {
  if (!Hesitating(t_s, dt_s)) {
    progress_ += dt_s * plan_.speed_m_s * EaseFactor(progress_) / path_length_m_;
    progress_ = std::min(progress_, 1.0);
  }
  aim_V_ = PathPoint(progress_);
  if (!roll_started_ && progress_ >= plan_.roll_start) {
    roll_started_ = true;
    roll_only_ = true;
    turn_left_V_ = RollError_V(seen.q_VE.toRotationMatrix());
  }
  if (progress_ >= 1.0) phase_ = PilotPhase::kPregrasp;
}

void Pilot::CorrectPosition(const Vec3& goal_V, const Seen& seen) {
  aim_V_ += plan_.correction_gain * (goal_V - seen.p_VE_V);
  aim_V_.z() = std::min(aim_V_.z(), 0.0);
}

void Pilot::Pregrasp(double t_s, const Seen& seen) {
  if (!Settled(t_s)) return;
  const Vec3 roll = RollError_V(seen.q_VE.toRotationMatrix());
  const bool at_pregrasp = (pregrasp_V_ - seen.p_VE_V).norm() <= params_.pregrasp_tolerance_m;
  if (at_pregrasp && roll.norm() <= 2.0 * DegToRad(params_.align_tolerance_deg)) {
    phase_ = PilotPhase::kAlign;
    return;
  }
  if (!at_pregrasp) CorrectPosition(pregrasp_V_, seen);
  roll_only_ = true;
  turn_left_V_ = plan_.correction_gain * roll;
}

void Pilot::Align(double t_s, const Seen& seen) {
  if (!Settled(t_s)) return;
  const Vec3 turn = GraspRotationError_V(seen.q_VE.toRotationMatrix());
  const bool at_pregrasp = (pregrasp_V_ - seen.p_VE_V).norm() <= params_.pregrasp_tolerance_m;
  if (at_pregrasp && turn.norm() <= DegToRad(params_.align_tolerance_deg)) {
    path_start_V_ = aim_V_;
    path_length_m_ = std::max(aim_V_.norm(), 1e-3);
    progress_ = 0.0;
    phase_ = PilotPhase::kInsert;
    return;
  }
  if (!at_pregrasp) CorrectPosition(pregrasp_V_, seen);
  roll_only_ = false;
  turn_left_V_ = plan_.correction_gain * turn;
}

void Pilot::Insert(double t_s, double dt_s) {
  if (!Hesitating(t_s, dt_s)) {
    progress_ += dt_s * plan_.insert_speed_m_s * EaseFactor(progress_) / path_length_m_;
    progress_ = std::min(progress_, 1.0);
  }
  aim_V_ = (1.0 - progress_) * path_start_V_;  // straight to the grasp point, the origin of V
  if (progress_ >= 1.0) phase_ = PilotPhase::kSettle;
}

void Pilot::Settle(double t_s, const Seen& seen) {
  if (!Settled(t_s)) {
    if (!HandIdle()) t_within_s_.reset();
    return;
  }
  const Vec3 turn = GraspRotationError_V(seen.q_VE.toRotationMatrix());
  const bool within = seen.p_VE_V.norm() <= params_.position_tolerance_m &&
                      turn.norm() <= DegToRad(params_.align_tolerance_deg);
  if (within) {
    if (!t_within_s_) t_within_s_ = t_s;
    if (t_s - *t_within_s_ >= params_.dwell_s) phase_ = PilotPhase::kDone;
    return;
  }
  t_within_s_.reset();
  CorrectPosition(Vec3::Zero(), seen);
  roll_only_ = false;
  turn_left_V_ = plan_.correction_gain * turn;
}

JoystickIncrement Pilot::Hand(double t_s, double dt_s, const Seen& seen, const Mat3& R_BV) {
  JoystickIncrement inc;
  // Second-order hand toward the aim; the target never goes past the grasp depth.
  const double w = params_.hand_bandwidth_rad_s;
  hand_rate_V_ += dt_s * (w * w * (aim_V_ - hand_V_) - 2.0 * plan_.damping * w * hand_rate_V_);
  Vec3 next = hand_V_ + dt_s * hand_rate_V_;
  if (next.z() > 0.0) {
    next.z() = 0.0;
    hand_rate_V_.z() = std::min(hand_rate_V_.z(), 0.0);
  }
  inc.dp_B_m = R_BV * (next - hand_V_);
  hand_V_ = next;
  // Turns at the pilot's rate, as roll only or split over roll, pitch and yaw.
  const double left = turn_left_V_.norm();
  if (left > 0.0) {
    const double step = std::min(left, plan_.turn_rate_rad_s * dt_s);
    const Vec3 d_V = turn_left_V_ * (step / left);
    turn_left_V_ = step >= left ? Vec3::Zero() : Vec3(turn_left_V_ - d_V);
    const Vec3 d_B = R_BV * d_V;
    const Vec3 z_E_B = R_BV * (seen.q_VE * Vec3::UnitZ());
    if (roll_only_) {
      inc.droll_rad = d_B.dot(z_E_B);
    } else {
      Mat3 axes;
      axes << z_E_B, Vec3::UnitY(), Vec3::UnitZ();
      const Vec3 x = axes.colPivHouseholderQr().solve(d_B);
      inc.droll_rad = x[0];
      inc.dpitch_rad = x[1];
      inc.dyaw_rad = x[2];
    }
  }
  if (!HandIdle()) t_active_s_ = t_s;
  return inc;
}

JoystickIncrement Pilot::Step(double t_s, const Pose3& X_VE, const Mat3& R_BV) {
  const double dt_s = started_ ? std::max(t_s - t_prev_s_, 0.0) : 0.0;
  t_prev_s_ = t_s;
  Record(t_s, X_VE);
  if (!started_) {
    started_ = true;
    t_start_s_ = t_s;
    t_active_s_ = t_s;
    hand_V_ = aim_V_ = X_VE.translation();
  }
  if (done()) return {};
  if (t_s - t_start_s_ > params_.timeout_s) {
    phase_ = PilotPhase::kGaveUp;
    return {};
  }
  const Seen& seen = SeenAt(t_s - plan_.reaction_s);
  switch (phase_) {
    case PilotPhase::kWaiting:
      if (t_s - t_start_s_ >= plan_.start_delay_s) StartApproach(t_s);
      break;
    case PilotPhase::kApproach:
      Approach(t_s, dt_s, seen);
      break;
    case PilotPhase::kPregrasp:
      Pregrasp(t_s, seen);
      break;
    case PilotPhase::kAlign:
      Align(t_s, seen);
      break;
    case PilotPhase::kInsert:
      Insert(t_s, dt_s);
      break;
    case PilotPhase::kSettle:
      Settle(t_s, seen);
      break;
    case PilotPhase::kDone:
    case PilotPhase::kGaveUp:
      break;
  }
  return Hand(t_s, dt_s, seen, R_BV);
}

}  // namespace valvesim
