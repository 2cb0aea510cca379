#include "core/arm_ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace valvesim {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kAngleTol = 1e-12;

// Angle of a planar (x, z) vector, measured so that Ang(Rot(theta) p) = Ang(p) - theta.
double Ang(const Vec2& p) { return std::atan2(p.y(), p.x()); }

// Ry(theta) restricted to the x-z plane: (x, z) -> (x cos + z sin, -x sin + z cos).
Vec2 Rot(double theta, const Vec2& p) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  return {c * p.x() + s * p.y(), -s * p.x() + c * p.y()};
}

double PositiveMod(double x, double m) {
  const double r = std::fmod(x, m);
  return r < 0.0 ? r + m : r;
}

bool Unlimited(double lo, double hi) { return !(hi - lo < kTwoPi); }

// The representative of `angle` (mod 2 pi) inside [lo, hi], if any.
bool FitWindow(double angle, double lo, double hi, double* out) {
  if (Unlimited(lo, hi)) {
    *out = angle;
    return true;
  }
  const double x = PositiveMod(angle - lo, kTwoPi);
  if (x <= hi - lo + kAngleTol) {
    *out = lo + std::min(x, hi - lo);
    return true;
  }
  if (kTwoPi - x <= kAngleTol) {  // just below lo
    *out = lo;
    return true;
  }
  return false;
}

// Angular distance from `angle` (mod 2 pi) to the window [lo, hi]; 0 inside (as FitWindow).
double Violation(double angle, double lo, double hi) {
  if (Unlimited(lo, hi)) return 0.0;
  const double x = PositiveMod(angle - lo, kTwoPi);
  if (x <= hi - lo + kAngleTol || kTwoPi - x <= kAngleTol) return 0.0;
  return std::min(x - (hi - lo), kTwoPi - x);
}

// The angle in [lo, hi] closest to `angle` modulo 2 pi.
double ClampAngle(double angle, double lo, double hi) {
  double fitted = 0.0;
  if (FitWindow(angle, lo, hi, &fitted)) return fitted;
  const double to_lo = std::abs(WrapAngle(angle - lo));
  const double to_hi = std::abs(WrapAngle(angle - hi));
  return to_lo <= to_hi ? lo : hi;
}

struct Arc {
  Vec2 centre;
  double radius;
  double theta0;  // point(t) = centre + radius (cos(theta0 - t), sin(theta0 - t))
  Vec2 Point(double t) const {
    return centre + radius * Vec2(std::cos(theta0 - t), std::sin(theta0 - t));
  }
};

// Parameter t in [lo, hi] of the arc point closest to `target`, and the squared distance. The
// distance to a circle point grows with the angular gap (up to pi), so the unconstrained
// foot of the perpendicular wins when it lies in the window, else the nearer end does.
void ClosestOnArc(const Arc& arc, const Vec2& target, double lo, double hi, double* t_best,
                  double* dist2_best) {
  const Vec2 d = target - arc.centre;
  const double t_free = d.squaredNorm() > 0.0 ? arc.theta0 - Ang(d) : 0.0;
  if (Unlimited(lo, hi)) {
    *t_best = WrapAngle(t_free);
    *dist2_best = (arc.Point(*t_best) - target).squaredNorm();
    return;
  }
  const double mid = 0.5 * (lo + hi);
  const double t_in = mid + WrapAngle(t_free - mid);
  const double candidates[3] = {std::clamp(t_in, lo, hi), lo, hi};
  for (double t : candidates) {
    const double dist2 = (arc.Point(t) - target).squaredNorm();
    if (dist2 < *dist2_best) {
      *dist2_best = dist2;
      *t_best = t;
    }
  }
}

const char* JointName(int joint) {
  static const char* kNames[3] = {"slew", "elevation", "elbow"};
  return joint >= 0 && joint < 3 ? kNames[joint] : "none";
}

}  // namespace

const char* IkVerdictName(IkVerdict verdict) {
  switch (verdict) {
    case IkVerdict::kReachable:
      return "reachable";
    case IkVerdict::kOutOfReach:
      return "out_of_reach";
    case IkVerdict::kJointLimit:
      return "joint_limit";
  }
  return "unknown";
}

std::string DescribeIk(const IkSolutions& s) {
  std::string text = IkVerdictName(s.verdict);
  if (s.verdict == IkVerdict::kReachable) {
    text += " (" + std::to_string(s.count) + (s.count == 1 ? " solution)" : " solutions)");
  } else if (s.verdict == IkVerdict::kJointLimit) {
    text += std::string(" (") + JointName(s.limiting_joint) + ")";
  }
  return text;
}

ArmIk::ArmIk(const ArmParams& arm) : arm_(arm) {
  auto require_zero = [](double v, const char* what) {
    if (v != 0.0) {
      throw std::invalid_argument(std::string("arm IK needs a planar arm: ") + what +
                                  " must be 0, got " + std::to_string(v));
    }
  };
  require_zero(arm.elevation_offset_m.y(), "arm.elevation_offset_m[1]");
  require_zero(arm.elbow_offset_m.y(), "arm.elbow_offset_m[1]");
  require_zero(arm.roll_offset_m.y(), "arm.roll_offset_m[1]");
  require_zero(arm.tool_offset_m.x(), "arm.tool_offset_m[0]");
  require_zero(arm.tool_offset_m.y(), "arm.tool_offset_m[1]");
  const JointParams* joints[3] = {&arm.slew, &arm.elevation, &arm.elbow};
  for (int i = 0; i < 3; ++i) {
    continuous_[i] = joints[i]->continuous;
    lo_[i] = continuous_[i] ? -kInf : joints[i]->min_rad;
    // clang-tidy 14 takes the infinity constant for a narrowing double -> double.
    hi_[i] = continuous_[i] ? kInf : joints[i]->max_rad;  // NOLINT(bugprone-narrowing-conversions)
  }
  o1_ = {arm.elevation_offset_m.x(), arm.elevation_offset_m.z()};
  o2_ = {arm.elbow_offset_m.x(), arm.elbow_offset_m.z()};
  f_ = {arm.roll_offset_m.x(), arm.roll_offset_m.z() + arm.tool_offset_m.z()};
  r2_ = o2_.norm();
  rf_ = f_.norm();
  // o2 . Rot(b) f = r2 rf cos(b - beta).
  beta_ = std::atan2(o2_.x() * f_.y() - o2_.y() * f_.x(), o2_.dot(f_));
}

double ArmIk::min_reach_m() const { return std::abs(r2_ - rf_); }

ArmIk::Window ArmIk::LimitWindow(int joint, double margin_rad) const {
  if (continuous_[joint]) return {-kInf, kInf};
  return {lo_[joint] + margin_rad, hi_[joint] - margin_rad};
}

Vec2 ArmIk::V(double b) const { return o2_ + Rot(b, f_); }

Vec2 ArmIk::Planar(double e, double b) const { return o1_ + Rot(e, V(b)); }

Vec3 ArmIk::ToolPosition_A(const ArmJoints& q) const {
  const Vec2 p = Planar(q[1], q[2]);
  return {p.x() * std::cos(q[0]), p.x() * std::sin(q[0]), p.y()};
}

bool ArmIk::WithinLimits(const ArmJoints& q, double margin_rad) const {
  for (int i = 0; i < 3; ++i) {
    const Window w = LimitWindow(i, margin_rad);
    if (Violation(q[i], w.lo, w.hi) > 0.0) return false;
  }
  return true;
}

void ArmIk::AddPlanarSolutions(double slew, const Vec2& target, double margin_rad, double roll_rad,
                               IkSolutions* out, double* best_violation) const {
  const Vec2 d = target - o1_;
  const double k = (d.squaredNorm() - r2_ * r2_ - rf_ * rf_) / (2.0 * r2_ * rf_);
  if (std::abs(k) > 1.0 + 1e-12) return;
  out->verdict = IkVerdict::kJointLimit;  // geometric solutions exist; upgraded below
  const double gamma = std::acos(std::clamp(k, -1.0, 1.0));
  for (double sign : {1.0, -1.0}) {
    if (sign < 0.0 && gamma == 0.0) break;
    const double b = beta_ + sign * gamma;
    const double angles[3] = {slew, Ang(V(b)) - Ang(d), b};
    ArmJoints q(0.0, 0.0, 0.0, roll_rad);
    double violation[3] = {0.0, 0.0, 0.0};
    bool fits = true;
    for (int i = 0; i < 3; ++i) {
      const Window w = LimitWindow(i, margin_rad);
      if (!FitWindow(angles[i], w.lo, w.hi, &q[i])) {
        fits = false;
        violation[i] = Violation(angles[i], w.lo, w.hi);
      }
    }
    if (!fits) {
      const double total = violation[0] + violation[1] + violation[2];
      if (total < *best_violation) {
        *best_violation = total;
        out->limiting_joint =
            static_cast<int>(std::max_element(violation, violation + 3) - violation);
      }
      continue;
    }
    bool duplicate = false;
    for (int j = 0; j < out->count; ++j) {
      duplicate = duplicate || (out->q[j] - q).cwiseAbs().maxCoeff() < 1e-12;
    }
    if (!duplicate) out->q[out->count++] = q;
  }
}

IkSolutions ArmIk::Solve(const Vec3& p_AE_A, double margin_rad, double slew_hint_rad,
                         double roll_rad) const {
  IkSolutions out;
  double best_violation = kInf;
  const double rho = std::hypot(p_AE_A.x(), p_AE_A.y());
  const double slew = rho > 1e-12 ? std::atan2(p_AE_A.y(), p_AE_A.x()) : slew_hint_rad;
  AddPlanarSolutions(slew, Vec2(rho, p_AE_A.z()), margin_rad, roll_rad, &out, &best_violation);
  AddPlanarSolutions(slew + kPi, Vec2(-rho, p_AE_A.z()), margin_rad, roll_rad, &out,
                     &best_violation);
  if (out.count > 0) {
    out.verdict = IkVerdict::kReachable;
    out.limiting_joint = -1;
  }
  return out;
}

int ArmIk::ClosestIndex(const IkSolutions& solutions, const ArmJoints& q_ref) {
  int best = -1;
  double best_d2 = kInf;
  for (int i = 0; i < solutions.count; ++i) {
    const double d2 = (solutions.q[i] - q_ref).head<3>().squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  return best;
}

double ArmIk::ClosestPlanar(const Vec2& target, const Window& we, const Window& wb, double* e,
                            double* b) const {
  // Inside the image of the limit box: the planar IK solves it exactly.
  const Vec2 d = target - o1_;
  const double k = (d.squaredNorm() - r2_ * r2_ - rf_ * rf_) / (2.0 * r2_ * rf_);
  if (std::abs(k) <= 1.0) {
    const double gamma = std::acos(k);
    for (double sign : {1.0, -1.0}) {
      double bb = 0.0, ee = 0.0;
      if (FitWindow(beta_ + sign * gamma, wb.lo, wb.hi, &bb) &&
          FitWindow(Ang(V(bb)) - Ang(d), we.lo, we.hi, &ee)) {
        *e = ee;
        *b = bb;
        return 0.0;
      }
    }
  }
  // Outside: the closest point lies on the image of the box's boundary (edges at constant
  // elevation or elbow) or on a fold (elbow at beta or beta - pi: the reach extremes).
  double best = kInf;
  for (double e0 : {we.lo, we.hi}) {
    if (!std::isfinite(e0)) continue;
    const Arc arc{o1_ + Rot(e0, o2_), rf_, Ang(f_) - e0};
    double t = 0.0, dist2 = kInf;
    ClosestOnArc(arc, target, wb.lo, wb.hi, &t, &dist2);
    if (dist2 < best) {
      best = dist2;
      *e = e0;
      *b = t;
    }
  }
  for (double b_candidate : {wb.lo, wb.hi, beta_, beta_ - kPi}) {
    double b0 = 0.0;
    if (!std::isfinite(b_candidate) || !FitWindow(b_candidate, wb.lo, wb.hi, &b0)) continue;
    const Vec2 v = V(b0);
    const Arc arc{o1_, v.norm(), Ang(v)};
    double t = 0.0, dist2 = kInf;
    ClosestOnArc(arc, target, we.lo, we.hi, &t, &dist2);
    if (dist2 < best) {
      best = dist2;
      *e = t;
      *b = b0;
    }
  }
  return best;
}

ArmJoints ArmIk::ClosestFeasible(const Vec3& p_AE_A, double margin_rad) const {
  const Window ws = LimitWindow(0, margin_rad);
  const Window we = LimitWindow(1, margin_rad);
  const Window wb = LimitWindow(2, margin_rad);
  const double rho = std::hypot(p_AE_A.x(), p_AE_A.y());
  const double heading = rho > 1e-12 ? std::atan2(p_AE_A.y(), p_AE_A.x()) : 0.0;
  ArmJoints best_q = ArmJoints::Zero();
  double best = kInf;
  for (double candidate : {heading, heading + kPi}) {
    const double s = ClampAngle(candidate, ws.lo, ws.hi);
    const double lateral = rho * std::sin(heading - s);
    const Vec2 target(rho * std::cos(heading - s), p_AE_A.z());
    double e = 0.0, b = 0.0;
    const double total = lateral * lateral + ClosestPlanar(target, we, wb, &e, &b);
    if (total < best) {
      best = total;
      best_q = ArmJoints(s, e, b, 0.0);
    }
  }
  return best_q;
}

double ArmIk::ApproachAtSlew(double slew, const Vec3& p_AE_A, const Vec3& z_E_A, double margin_rad,
                             ArmJoints* q) const {
  const Window ws = LimitWindow(0, margin_rad);
  const Window we = LimitWindow(1, margin_rad);
  const Window wb = LimitWindow(2, margin_rad);
  const double s = ClampAngle(slew, ws.lo, ws.hi);
  // Desired approach in the slew plane: z_E = (sin phi, 0, cos phi) in the slew link.
  const double zx = std::cos(s) * z_E_A.x() + std::sin(s) * z_E_A.y();
  const double phi = ClampAngle(std::atan2(zx, z_E_A.z()), we.lo + wb.lo, we.hi + wb.hi);
  const double e_lo = std::max(we.lo, phi - wb.hi);
  const double e_hi = std::min(we.hi, phi - wb.lo);
  // With phi fixed the tool runs on a circle of radius |o2| about o1 + Rot(phi) f.
  const Arc arc{o1_ + Rot(phi, f_), r2_, Ang(o2_)};
  const double rho = std::hypot(p_AE_A.x(), p_AE_A.y());
  const double heading = std::atan2(p_AE_A.y(), p_AE_A.x());
  const Vec2 target(rho * std::cos(heading - s), p_AE_A.z());
  double e = 0.5 * (e_lo + e_hi), dist2 = kInf;
  ClosestOnArc(arc, target, e_lo, e_hi, &e, &dist2);
  *q = ArmJoints(s, e, phi - e, 0.0);
  const Vec3 z = ApproachAxis_A(*q);
  return std::atan2(z.cross(z_E_A).norm(), z.dot(z_E_A));
}

ArmJoints ArmIk::ApproachConfiguration(const Vec3& p_AE_A, const Vec3& z_E_A,
                                       double margin_rad) const {
  const double horizontal = std::hypot(z_E_A.x(), z_E_A.y());
  const double rho = std::hypot(p_AE_A.x(), p_AE_A.y());
  const double heading = horizontal > 1e-9 ? std::atan2(z_E_A.y(), z_E_A.x())
                         : rho > 1e-12     ? std::atan2(p_AE_A.y(), p_AE_A.x())
                                           : 0.0;
  ArmJoints q_front, q_back;
  const double err_front = ApproachAtSlew(heading, p_AE_A, z_E_A, margin_rad, &q_front);
  const double err_back = ApproachAtSlew(heading + kPi, p_AE_A, z_E_A, margin_rad, &q_back);
  if (std::abs(err_front - err_back) > 1e-12) return err_front < err_back ? q_front : q_back;
  const double d_front = (ToolPosition_A(q_front) - p_AE_A).squaredNorm();
  const double d_back = (ToolPosition_A(q_back) - p_AE_A).squaredNorm();
  return d_front <= d_back ? q_front : q_back;
}

double ArmIk::RollFor(const ArmJoints& q, const Mat3& R_AE_desired, double roll_reference_rad) {
  const Mat3 R0 = R_AE(ArmJoints(q[0], q[1], q[2], 0.0));
  const Vec3 x = R0.transpose() * R_AE_desired.col(0);
  double roll = 0.0;
  if (std::hypot(x.x(), x.y()) > 1e-9) {
    roll = std::atan2(x.y(), x.x());
  } else {  // desired x_E along the achieved approach: align y_E instead
    const Vec3 y = R0.transpose() * R_AE_desired.col(1);
    roll = std::atan2(y.y(), y.x()) - kPi / 2.0;
  }
  return UnwrapNear(roll, roll_reference_rad);
}

ArmJoints NominalGraspJoints(double valve_angle_rad, double grasp_elevation_rad) {
  return {0.0, grasp_elevation_rad, kPi / 2.0 - grasp_elevation_rad,
          WrapAngle(kPi / 2.0 + valve_angle_rad)};
}

Pose3 NominalHoverX_WB(const ArmParams& arm, const PanelParams& panel, int valve_index,
                       double grasp_elevation_rad) {
  const Pose3 X_WV = panel.X_WP() * panel.X_PV(valve_index, 0.0);
  const Pose3 X_BE_grasp = X_BE(arm, NominalGraspJoints(0.0, grasp_elevation_rad));
  return X_WV * X_BE_grasp.inverse();
}

}  // namespace valvesim
