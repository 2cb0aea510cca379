// The DMP's parameter checks, weights and reproduction; learning is in core/dmp_learn.cpp.
#include "core/dmp.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/dmp_internal.hpp"

namespace valvesim {
namespace {

// h below 1e-12 of the largest weight is dropped: exp(-27.63...) = 1e-12.
constexpr double kWeightCutoff = 27.631021115928547;

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

class IssueList {
 public:
  // "`dmp.<condition>`<note>, got <got>"
  void Require(bool ok, const char* field, const std::string& condition, const std::string& got,
               const std::string& note = "") {
    if (!ok) issues_.push_back({field, "`dmp." + condition + "`" + note + ", got " + got});
  }
  std::vector<DmpParamIssue> Take() { return std::move(issues_); }

 private:
  std::vector<DmpParamIssue> issues_;
};

bool OneOf(const std::string& v, std::initializer_list<const char*> options) {
  return std::any_of(options.begin(), options.end(), [&](const char* o) { return v == o; });
}

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }

// Spatial angular velocity of R = Rz(yaw) Ry(pitch) Rx(roll) from the rpy rates:
// w = E(rpy) * rpy_rate.
Mat3 RpyRateToAngularVelocity(const Vec3& rpy) {
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Mat3 E;
  E << cy * cp, -sy, 0.0, sy * cp, cy, 0.0, -sp, 0.0, 1.0;
  return E;
}

Vec3 UnwrapRpyNear(const Vec3& rpy, const Vec3& reference) {
  return {UnwrapNear(rpy.x(), reference.x()), UnwrapNear(rpy.y(), reference.y()),
          UnwrapNear(rpy.z(), reference.z())};
}

}  // namespace

std::vector<DmpParamIssue> DmpParamIssues(const DmpParams& p) {
  IssueList c;
  c.Require(p.num_basis >= 2, "num_basis", "num_basis >= 2", std::to_string(p.num_basis));
  c.Require(p.num_samples >= 3, "num_samples", "num_samples >= 3", std::to_string(p.num_samples));
  c.Require(p.num_samples >= p.num_basis, "num_samples", "num_samples >= dmp.num_basis",
            std::to_string(p.num_samples), " (" + std::to_string(p.num_basis) + ")");
  c.Require(std::isfinite(p.kp) && p.kp > 0.0, "kp", "kp > 0", Num(p.kp));
  c.Require(std::isfinite(p.kv) && p.kv >= 0.0, "kv", "kv >= 0", Num(p.kv));
  c.Require(OneOf(p.kv_mode, {"fixed", "critical"}), "kv_mode", "kv_mode in {fixed, critical}",
            Quoted(p.kv_mode));
  c.Require(OneOf(p.stiffness, {"learned", "scalar"}), "stiffness",
            "stiffness in {learned, scalar}", Quoted(p.stiffness));
  c.Require(std::isfinite(p.kp_min) && p.kp_min > 0.0, "kp_min", "kp_min > 0", Num(p.kp_min));
  c.Require(std::isfinite(p.kp_max) && p.kp_min <= p.kp_max, "kp_max", "kp_min <= dmp.kp_max",
            Num(p.kp_min) + " > " + Num(p.kp_max));
  c.Require(std::isfinite(p.regularization) && p.regularization >= 0.0, "regularization",
            "regularization >= 0", Num(p.regularization));
  c.Require(p.stiffness != "learned" || p.regularization > 0.0, "regularization",
            "regularization > 0", Num(p.regularization),
            " with stiffness \"learned\" (a residual covariance can be singular)");
  c.Require(std::isfinite(p.alpha) && p.alpha > 0.0, "alpha", "alpha > 0", Num(p.alpha));
  c.Require(std::isfinite(p.variance_factor) && p.variance_factor > 0.0, "variance_factor",
            "variance_factor > 0", Num(p.variance_factor));
  c.Require(OneOf(p.orientation, {"rpy", "quaternion"}), "orientation",
            "orientation in {rpy, quaternion}", Quoted(p.orientation));
  c.Require(p.smoothing_points >= 1 && p.smoothing_points % 2 == 1, "smoothing_points",
            "smoothing_points >= 1", std::to_string(p.smoothing_points), " and odd");
  c.Require(p.smoothing_points < p.num_samples, "smoothing_points",
            "smoothing_points < dmp.num_samples", std::to_string(p.smoothing_points),
            " (" + std::to_string(p.num_samples) + ")");
  c.Require(std::isfinite(p.max_substep_s) && p.max_substep_s > 0.0, "max_substep_s",
            "max_substep_s > 0", Num(p.max_substep_s));
  c.Require(OneOf(p.phase, {"time", "stopping"}), "phase", "phase in {time, stopping}",
            Quoted(p.phase));
  c.Require(std::isfinite(p.phase_stop_gain_per_m2) && p.phase_stop_gain_per_m2 >= 0.0,
            "phase_stop_gain_per_m2", "phase_stop_gain_per_m2 >= 0", Num(p.phase_stop_gain_per_m2));
  c.Require(std::isfinite(p.phase_stop_rotation_weight_m_per_rad) &&
                p.phase_stop_rotation_weight_m_per_rad >= 0.0,
            "phase_stop_rotation_weight_m_per_rad", "phase_stop_rotation_weight_m_per_rad >= 0",
            Num(p.phase_stop_rotation_weight_m_per_rad));
  return c.Take();
}

void DmpBasisWeights(const DmpModel& model, double tau_s, double* h) {
  const int K = model.num_basis();
  double d2_min = std::numeric_limits<double>::infinity();
  for (int i = 0; i < K; ++i) {
    const double d = tau_s - model.centers_s[static_cast<std::size_t>(i)];
    h[i] = d * d;
    d2_min = std::min(d2_min, h[i]);
  }
  // Relative to the nearest centre, so the weights stay finite however far tau is from T.
  const double inv_2var = 0.5 / model.variance_s2;
  double sum = 0.0;
  for (int i = 0; i < K; ++i) {
    const double e = (h[i] - d2_min) * inv_2var;
    h[i] = e > kWeightCutoff ? 0.0 : std::exp(-e);
    sum += h[i];
  }
  for (int i = 0; i < K; ++i) h[i] /= sum;
}

std::string DmpModelProblem(const DmpModel& m) {
  const auto issues = DmpParamIssues(m.params);
  if (!issues.empty()) return issues.front().message;
  const std::size_t K = m.centers_s.size();
  if (K < 2) return "needs at least 2 Gaussians, got " + std::to_string(K);
  if (m.attractors.size() != K || m.stiffness.size() != K) {
    return "needs one attractor and one stiffness matrix per Gaussian (" + std::to_string(K) +
           "), got " + std::to_string(m.attractors.size()) + " and " +
           std::to_string(m.stiffness.size());
  }
  if (!(std::isfinite(m.duration_s) && m.duration_s > 0.0)) {
    return "duration_s must be > 0, got " + Num(m.duration_s);
  }
  if (!(std::isfinite(m.variance_s2) && m.variance_s2 > 0.0)) {
    return "variance_s2 must be > 0, got " + Num(m.variance_s2);
  }
  if (!(std::isfinite(m.kv) && m.kv >= 0.0)) return "kv must be >= 0, got " + Num(m.kv);
  for (std::size_t i = 0; i < K; ++i) {
    if (!std::isfinite(m.centers_s[i]) || (i > 0 && !(m.centers_s[i] > m.centers_s[i - 1]))) {
      return "centers_s must be finite and increasing (entry " + std::to_string(i) + ")";
    }
    if (!m.attractors[i].allFinite()) return "attractor " + std::to_string(i) + " is not finite";
    const Mat6& S = m.stiffness[i];
    if (!S.allFinite() || (S - S.transpose()).norm() > 1e-9 * S.norm() ||
        S.llt().info() != Eigen::Success) {
      return "stiffness " + std::to_string(i) + " is not symmetric positive definite";
    }
  }
  if (m.mean_pose.size() < 2) {
    return "needs at least 2 mean poses, got " + std::to_string(m.mean_pose.size());
  }
  for (const Vec6& x : m.mean_pose) {
    if (!x.allFinite()) return "mean_pose is not finite";
  }
  if (!m.start.allFinite() || !m.goal.allFinite()) return "start or goal is not finite";
  if (m.demo_sources.size() != m.demo_durations_s.size()) {
    return "needs one source per demonstration duration";
  }
  return "";
}

// --- Reproduction ---

DmpReproducer::DmpReproducer(const DmpModel& model) : model_(model) {
  const std::string problem = DmpModelProblem(model_);
  if (!problem.empty()) throw std::invalid_argument("DmpReproducer: invalid model: " + problem);
  quaternion_ = model_.params.orientation == "quaternion";
  stopping_ = model_.params.phase == "stopping";
  h_.assign(model_.centers_s.size(), 0.0);
  if (quaternion_) {
    for (const Vec6& mu : model_.attractors) {
      q_mu_.emplace_back(RotationFromRpy(Vec3(mu.tail<3>())));
    }
  }
  Reset(model_.start);
}

void DmpReproducer::Reset(const Vec6& x0, const Vec6& xd0) {
  Vec6 x = x0;
  x.tail<3>() = UnwrapRpyNear(x0.tail<3>(), model_.start.tail<3>());
  out_ = DmpStep{};
  out_.x = x;
  SetState(x, xd0);
}

void DmpReproducer::SetState(const Vec6& x, const Vec6& xd) {
  x_ = x;
  x_.tail<3>() = UnwrapRpyNear(x.tail<3>(), out_.x.tail<3>());
  xd_ = xd;
  if (quaternion_) {
    q_ = Eigen::Quaterniond(RotationFromRpy(Vec3(x_.tail<3>())));
    xd_.tail<3>() = RpyRateToAngularVelocity(x_.tail<3>()) * xd.tail<3>();
  }
  out_.x = x_;
  UpdateOutput();
}

Vec6 DmpReproducer::Acceleration(double tau_s) const {
  DmpBasisWeights(model_, tau_s, h_.data());
  Vec6 acc = Vec6::Zero();
  const Eigen::Quaterniond q_inv = q_.conjugate();
  for (std::size_t i = 0; i < h_.size(); ++i) {
    if (h_[i] == 0.0) continue;
    Vec6 e;
    if (quaternion_) {
      e.head<3>() = model_.attractors[i].head<3>() - x_.head<3>();
      e.tail<3>() = dmp_internal::LogRotation(q_mu_[i] * q_inv);
    } else {
      e = model_.attractors[i] - x_;
    }
    acc.noalias() += h_[i] * (model_.stiffness[i] * e);
  }
  // The weights sum to 1, so sum_i h_i (-kv xd) = -kv xd.
  acc -= model_.kv * xd_;
  return acc;
}

void DmpReproducer::Substep(double h_s) {
  const Vec6 acc = Acceleration(out_.tau_s);
  xd_ += h_s * acc;
  if (quaternion_) {
    x_.head<3>() += h_s * xd_.head<3>();
    q_ = (dmp_internal::ExpRotation(h_s * Vec3(xd_.tail<3>())) * q_).normalized();
  } else {
    x_ += h_s * xd_;
  }
}

const DmpStep& DmpReproducer::Step(double dt_s, const Vec6* x_actual) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("DmpReproducer::Step: dt_s must be > 0, got " + Num(dt_s));
  }
  double rate = 1.0;
  out_.tracking_error_m = 0.0;
  if (stopping_ && x_actual != nullptr) {
    const DmpParams& p = model_.params;
    const Vec3 dp = x_actual->head<3>() - out_.x.head<3>();
    const Mat3 R_rel = RotationFromRpy(Vec3(x_actual->tail<3>())) *
                       RotationFromRpy(Vec3(out_.x.tail<3>())).transpose();
    const double w_theta = p.phase_stop_rotation_weight_m_per_rad * RotationAngle(R_rel);
    const double e2 = dp.squaredNorm() + w_theta * w_theta;
    out_.tracking_error_m = std::sqrt(e2);
    rate = 1.0 / (1.0 + p.phase_stop_gain_per_m2 * e2);
  }
  const double n = std::max(1.0, std::ceil(dt_s / model_.params.max_substep_s - 1e-9));
  const double h = dt_s / n;
  for (int k = 0; k < static_cast<int>(n); ++k) {
    Substep(h);
    out_.tau_s += rate * h;  // s' = -alpha s rate  <=>  tau' = rate
  }
  out_.t_s += dt_s;
  UpdateOutput();
  return out_;
}

void DmpReproducer::UpdateOutput() {
  if (quaternion_) {
    out_.x.head<3>() = x_.head<3>();
    const Vec3 rpy = RpyFromRotation(q_.toRotationMatrix());
    out_.x.tail<3>() = UnwrapRpyNear(rpy, out_.x.tail<3>());
    x_.tail<3>() = out_.x.tail<3>();
    out_.xd.head<3>() = xd_.head<3>();
    out_.w_VE_V_rad_s = xd_.tail<3>();
    const Mat3 E = RpyRateToAngularVelocity(out_.x.tail<3>());
    // Euler rates are undefined at pitch = +-pi/2; report 0 there.
    out_.xd.tail<3>() =
        std::abs(std::cos(out_.x[4])) > 1e-9 ? Vec3(E.inverse() * out_.w_VE_V_rad_s) : Vec3::Zero();
  } else {
    out_.x = x_;
    out_.xd = xd_;
    out_.w_VE_V_rad_s = RpyRateToAngularVelocity(x_.tail<3>()) * xd_.tail<3>();
  }
  out_.s = std::exp(-model_.params.alpha * out_.tau_s);
  out_.finished = out_.tau_s >= model_.duration_s * (1.0 - 1e-12);
}

DmpRollout Rollout(const DmpModel& model, const Vec6& x0, double dt_s, double duration_s) {
  if (!(dt_s > 0.0) || !(duration_s >= 0.0)) {
    throw std::invalid_argument("Rollout: needs dt_s > 0 and duration_s >= 0, got " + Num(dt_s) +
                                " and " + Num(duration_s));
  }
  DmpReproducer rep(model);
  rep.Reset(x0);
  const auto steps = static_cast<std::size_t>(std::floor(duration_s / dt_s + 1e-9));
  DmpRollout r;
  auto record = [&r](const DmpStep& st) {
    r.t_s.push_back(st.t_s);
    r.tau_s.push_back(st.tau_s);
    r.s.push_back(st.s);
    r.x.push_back(st.x);
    r.xd.push_back(st.xd);
  };
  record(rep.state());
  for (std::size_t k = 0; k < steps; ++k) record(rep.Step(dt_s, nullptr));
  return r;
}

double RmsToDemoMean(const DmpModel& model, const std::vector<double>& tau_s,
                     const std::vector<Vec3>& p_VE_V_m) {
  if (tau_s.empty() || tau_s.size() != p_VE_V_m.size()) {
    throw std::invalid_argument(
        "RmsToDemoMean: needs as many phase times as positions (> 0), got " +
        std::to_string(tau_s.size()) + " and " + std::to_string(p_VE_V_m.size()));
  }
  const std::size_t N = model.mean_pose.size();
  const double step = model.duration_s / static_cast<double>(N - 1);
  double sum = 0.0;
  for (std::size_t k = 0; k < tau_s.size(); ++k) {
    const double u = std::clamp(tau_s[k], 0.0, model.duration_s) / step;
    const std::size_t j = std::min(static_cast<std::size_t>(u), N - 2);
    const double f = u - static_cast<double>(j);
    const Vec3 mean =
        (1.0 - f) * model.mean_pose[j].head<3>() + f * model.mean_pose[j + 1].head<3>();
    sum += (p_VE_V_m[k] - mean).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(tau_s.size()));
}

double RmsToDemoMean(const DmpModel& model, const DmpRollout& rollout) {
  std::vector<Vec3> p;
  p.reserve(rollout.x.size());
  for (const Vec6& x : rollout.x) p.emplace_back(x.head<3>());
  return RmsToDemoMean(model, rollout.tau_s, p);
}

}  // namespace valvesim
