// The DMP's parameter checks (DmpParamIssues) and model checks (DmpModelProblem).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/dmp.hpp"
#include "core/dmp_internal.hpp"

namespace valvesim {
namespace {

constexpr int kMaxBasis = 500;      // learning solves a num_samples x K least-squares problem
constexpr int kMaxSamples = 20000;  // 80 MB of basis matrix with the most Gaussians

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

bool Finite(double v, double lo) { return std::isfinite(v) && v >= lo; }

void CheckModel(const DmpParams& p, IssueList* c) {
  c->Require(p.num_basis >= 2, "num_basis", "num_basis >= 2", std::to_string(p.num_basis));
  c->Require(p.num_basis <= kMaxBasis, "num_basis", "num_basis <= " + std::to_string(kMaxBasis),
             std::to_string(p.num_basis));
  c->Require(std::isfinite(p.kp) && p.kp > 0.0, "kp", "kp > 0", Num(p.kp));
  c->Require(Finite(p.kv, 0.0), "kv", "kv >= 0", Num(p.kv));
  c->Require(OneOf(p.kv_mode, {"fixed", "critical"}), "kv_mode", "kv_mode in {fixed, critical}",
             Quoted(p.kv_mode));
  c->Require(OneOf(p.stiffness, {"learned", "scalar"}), "stiffness",
             "stiffness in {learned, scalar}", Quoted(p.stiffness));
  c->Require(std::isfinite(p.kp_min) && p.kp_min > 0.0, "kp_min", "kp_min > 0", Num(p.kp_min));
  c->Require(std::isfinite(p.kp_max) && p.kp_min <= p.kp_max, "kp_max", "kp_min <= dmp.kp_max",
             Num(p.kp_min) + " > " + Num(p.kp_max));
  c->Require(Finite(p.regularization, 0.0), "regularization", "regularization >= 0",
             Num(p.regularization));
  c->Require(p.stiffness != "learned" || p.regularization > 0.0, "regularization",
             "regularization > 0", Num(p.regularization),
             " with stiffness \"learned\" (a residual covariance can be singular)");
  c->Require(std::isfinite(p.alpha) && p.alpha > 0.0, "alpha", "alpha > 0", Num(p.alpha));
  c->Require(std::isfinite(p.basis_width) && p.basis_width > 0.0, "basis_width", "basis_width > 0",
             Num(p.basis_width));
  c->Require(Finite(p.ridge, 0.0), "ridge", "ridge >= 0", Num(p.ridge));
  c->Require(OneOf(p.orientation, {"rpy", "quaternion"}), "orientation",
             "orientation in {rpy, quaternion}", Quoted(p.orientation));
}

void CheckSamplingAndChecks(const DmpParams& p, IssueList* c) {
  c->Require(p.num_samples >= 3, "num_samples", "num_samples >= 3", std::to_string(p.num_samples));
  c->Require(p.num_samples <= kMaxSamples, "num_samples",
             "num_samples <= " + std::to_string(kMaxSamples), std::to_string(p.num_samples));
  c->Require(p.num_samples >= p.num_basis, "num_samples", "num_samples >= dmp.num_basis",
             std::to_string(p.num_samples), " (" + std::to_string(p.num_basis) + ")");
  c->Require(p.smoothing_points >= 1 && p.smoothing_points % 2 == 1, "smoothing_points",
             "smoothing_points >= 1", std::to_string(p.smoothing_points), " and odd");
  c->Require(p.smoothing_points < p.num_samples, "smoothing_points",
             "smoothing_points < dmp.num_samples", std::to_string(p.smoothing_points),
             " (" + std::to_string(p.num_samples) + ")");
  c->Require(Finite(p.max_condition_number, 1.0), "max_condition_number",
             "max_condition_number >= 1", Num(p.max_condition_number));
  c->Require(std::isfinite(p.post_end_tolerance) && p.post_end_tolerance > 0.0,
             "post_end_tolerance", "post_end_tolerance > 0", Num(p.post_end_tolerance));
}

void CheckReproduction(const DmpParams& p, IssueList* c) {
  c->Require(std::isfinite(p.max_substep_s) && p.max_substep_s > 0.0, "max_substep_s",
             "max_substep_s > 0", Num(p.max_substep_s));
  // Semi-implicit Euler on the stiffest attractor stays stable and accurate with h w <= 0.5
  // and h kv <= 0.5 (w = sqrt of the largest stiffness).
  const bool learned = p.stiffness == "learned";
  const double k_top = learned ? p.kp_max : p.kp;
  const double kv = p.kv_mode == "critical" ? 2.0 * std::sqrt(p.kp) : p.kv;
  if (std::isfinite(k_top) && k_top > 0.0 && p.max_substep_s > 0.0) {
    c->Require(p.max_substep_s * std::sqrt(k_top) <= 0.5, "max_substep_s",
               std::string("max_substep_s <= 0.5 / sqrt(dmp.") + (learned ? "kp_max" : "kp") + ")",
               Num(p.max_substep_s) + " with " + (learned ? "kp_max " : "kp ") + Num(k_top),
               " (a stable integration of the stiffest attractor)");
  }
  if (std::isfinite(kv) && kv > 0.0 && p.max_substep_s > 0.0) {
    c->Require(p.max_substep_s * kv <= 0.5, "max_substep_s", "max_substep_s <= 0.5 / kv",
               Num(p.max_substep_s) + " with kv " + Num(kv), " (a stable integration)");
  }
  c->Require(OneOf(p.phase, {"time", "stopping"}), "phase", "phase in {time, stopping}",
             Quoted(p.phase));
  c->Require(Finite(p.phase_stop_gain_per_m2, 0.0), "phase_stop_gain_per_m2",
             "phase_stop_gain_per_m2 >= 0", Num(p.phase_stop_gain_per_m2));
  c->Require(Finite(p.phase_stop_rotation_weight_m_per_rad, 0.0),
             "phase_stop_rotation_weight_m_per_rad", "phase_stop_rotation_weight_m_per_rad >= 0",
             Num(p.phase_stop_rotation_weight_m_per_rad));
}

bool Near(double a, double b, double scale) { return std::abs(a - b) <= 1e-9 * scale; }

// A problem of a model: the model file's key it concerns (a JSON pointer without the leading
// "/") and what is wrong; an empty message when there is none.
struct Problem {
  std::string field, message;
  explicit operator bool() const { return !message.empty(); }
};

// The derived fields of `m` agree with its parameters and demonstrations.
Problem DerivedProblem(const DmpModel& m) {
  const std::size_t K = m.centers_s.size();
  if (!(std::isfinite(m.duration_s) && m.duration_s > 0.0)) {
    return {"duration_s", "duration_s must be > 0, got " + Num(m.duration_s)};
  }
  const double dc = m.duration_s / static_cast<double>(K - 1);
  for (std::size_t i = 0; i < K; ++i) {
    if (!Near(m.centers_s[i], dc * static_cast<double>(i), m.duration_s)) {
      return {"centers_s/" + std::to_string(i),
              "centers_s must be i duration_s / (K - 1): entry " + std::to_string(i) + " is " +
                  Num(m.centers_s[i]) + ", expected " + Num(dc * static_cast<double>(i))};
    }
  }
  const double sigma = m.params.basis_width * dc;
  if (!Near(m.variance_s2, sigma * sigma, sigma * sigma)) {
    return {"variance_s2", "variance_s2 must be (basis_width duration_s / (K - 1))^2 = " +
                               Num(sigma * sigma) + ", got " + Num(m.variance_s2)};
  }
  const double kv = m.params.kv_mode == "critical" ? 2.0 * std::sqrt(m.params.kp) : m.params.kv;
  if (!Near(m.kv, kv, std::max(kv, 1.0))) {
    return {"kv", "kv must be " + Num(kv) + " (params/kv, params/kv_mode), got " + Num(m.kv)};
  }
  if (m.mean_pose.size() != static_cast<std::size_t>(m.params.num_samples)) {
    return {"mean_pose", "needs params/num_samples (" + std::to_string(m.params.num_samples) +
                             ") mean poses, got " + std::to_string(m.mean_pose.size())};
  }
  if (m.demo_sources.size() != m.demo_durations_s.size()) {
    return {"demonstrations/sources", "needs one source per demonstration duration"};
  }
  double mean = 0.0;
  for (double d : m.demo_durations_s) {
    if (!(std::isfinite(d) && d > 0.0)) {
      return {"demonstrations/durations_s", "demonstration durations must be > 0"};
    }
    mean += d / static_cast<double>(m.demo_durations_s.size());
  }
  if (!m.demo_durations_s.empty() && !Near(mean, m.duration_s, 1e3 * m.duration_s)) {
    return {"duration_s", "duration_s must be the mean demonstration duration " + Num(mean) +
                              ", got " + Num(m.duration_s)};
  }
  return {};
}

// Symmetric positive definite, eigenvalues as the stiffness mode makes them.
Problem StiffnessProblem(const DmpModel& m, std::size_t i) {
  const Mat6& S = m.stiffness[i];
  const std::string field = "stiffness/" + std::to_string(i);
  const std::string name = "stiffness " + std::to_string(i);
  if (!S.allFinite() || (S - S.transpose()).norm() > 1e-9 * S.norm() ||
      S.llt().info() != Eigen::Success) {
    return {field, name + " is not symmetric positive definite"};
  }
  const Vec6 ev = Eigen::SelfAdjointEigenSolver<Mat6>(S, Eigen::EigenvaluesOnly).eigenvalues();
  const DmpParams& p = m.params;
  const double lo = p.stiffness == "learned" ? p.kp_min : p.kp;
  const double hi = p.stiffness == "learned" ? p.kp_max : p.kp;
  if (ev.minCoeff() < lo * (1.0 - 1e-9) || ev.maxCoeff() > hi * (1.0 + 1e-9)) {
    return {field, name + " has eigenvalues in [" + Num(ev.minCoeff()) + ", " + Num(ev.maxCoeff()) +
                       "], outside [" + Num(lo) + ", " + Num(hi) + "] (params/stiffness " +
                       Quoted(p.stiffness) + ")"};
  }
  return {};
}

Problem ModelProblem(const DmpModel& m) {
  const auto issues = DmpParamIssues(m.params);
  if (!issues.empty()) return {"params/" + issues.front().field, issues.front().message};
  const std::size_t K = m.centers_s.size();
  if (K != static_cast<std::size_t>(m.params.num_basis)) {
    return {"centers_s", "needs params/num_basis (" + std::to_string(m.params.num_basis) +
                             ") Gaussians, got " + std::to_string(K)};
  }
  if (m.attractors.size() != K || m.stiffness.size() != K) {
    return {m.attractors.size() != K ? "attractors" : "stiffness",
            "needs one attractor and one stiffness matrix per Gaussian (" + std::to_string(K) +
                "), got " + std::to_string(m.attractors.size()) + " and " +
                std::to_string(m.stiffness.size())};
  }
  for (double c : m.centers_s) {
    if (!std::isfinite(c)) return {"centers_s", "centers_s is not finite"};
  }
  if (!std::isfinite(m.variance_s2)) return {"variance_s2", "variance_s2 is not finite"};
  if (!std::isfinite(m.kv)) return {"kv", "kv is not finite"};
  if (Problem p = DerivedProblem(m)) return p;
  for (std::size_t i = 0; i < K; ++i) {
    if (!m.attractors[i].allFinite()) {
      return {"attractors/" + std::to_string(i),
              "attractor " + std::to_string(i) + " is not finite"};
    }
    if (Problem p = StiffnessProblem(m, i)) return p;
  }
  for (const Vec6& x : m.mean_pose) {
    if (!x.allFinite()) return {"mean_pose", "mean_pose is not finite"};
  }
  if (!m.start.allFinite()) return {"start", "start is not finite"};
  if (!m.goal.allFinite()) return {"goal", "goal is not finite"};
  return {};
}

}  // namespace

std::vector<DmpParamIssue> DmpParamIssues(const DmpParams& p) {
  IssueList c;
  CheckModel(p, &c);
  CheckSamplingAndChecks(p, &c);
  CheckReproduction(p, &c);
  return c.Take();
}

std::string DmpModelProblem(const DmpModel& m, std::string* field) {
  Problem p = ModelProblem(m);
  if (field) *field = p.field;
  return p.message;
}

}  // namespace valvesim
