#include "core/dmp_report.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

namespace valvesim {
namespace {

std::string Num(double v, const char* format = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

// The 2-norm condition number of the weights on the learning grid, free columns only.
double ConditionNumber(const DmpModel& m) {
  const int K = m.num_basis();
  const int free = m.params.pin_goal ? K - 1 : K;
  const std::size_t N = m.mean_pose.size();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(free, free);
  std::vector<double> h(static_cast<std::size_t>(K));
  const double step = m.duration_s / static_cast<double>(N - 1);
  for (std::size_t k = 0; k < N; ++k) {
    DmpBasisWeights(m, static_cast<double>(k) * step, h.data());
    const Eigen::Map<const Eigen::VectorXd> row(h.data(), free);
    A.selfadjointView<Eigen::Lower>().rankUpdate(row);
  }
  const Eigen::VectorXd ev =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(ev.minCoeff() > 0.0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(ev.maxCoeff() / ev.minCoeff());
}

void MovementSize(const DmpModel& m, DmpReport* r) {
  Vec3 lo = m.mean_pose.front().head<3>(), hi = lo;
  for (const Vec6& x : m.mean_pose) {
    lo = lo.cwiseMin(x.head<3>());
    hi = hi.cwiseMax(x.head<3>());
    r->size_deg = std::max(r->size_deg, OrientationErrorDeg(x, m.goal));
  }
  r->size_m = (hi - lo).norm();
}

void AttractorDistances(const DmpModel& m, DmpReport* r) {
  const bool quaternion = m.params.orientation == "quaternion";
  for (const Vec6& mu : m.attractors) {
    r->max_attractor_distance_m =
        std::max(r->max_attractor_distance_m, (mu.head<3>() - m.goal.head<3>()).norm());
    const double o = quaternion ? mu.tail<3>().norm() : (mu.tail<3>() - m.goal.tail<3>()).norm();
    r->max_attractor_distance_deg = std::max(r->max_attractor_distance_deg, RadToDeg(o));
  }
}

// Accumulates the fit statistics of one rollout sample at phase time tau (<= T).
struct FitAccumulator {
  std::array<double, 6> sq{};
  double sq_m = 0.0, sq_deg = 0.0;
  int n = 0;

  void Add(const DmpModel& m, double tau, const Vec6& x, DmpReport* r) {
    const Vec6 mean = MeanPoseAt(m, tau);
    const Vec6 e = x - mean;
    for (int a = 0; a < 6; ++a) sq[static_cast<std::size_t>(a)] += e[a] * e[a];
    const double dp = e.head<3>().norm(), deg = OrientationErrorDeg(x, mean);
    sq_m += dp * dp;
    sq_deg += deg * deg;
    r->fit_max_m = std::max(r->fit_max_m, dp);
    r->fit_max_deg = std::max(r->fit_max_deg, deg);
    ++n;
  }
  void Finish(DmpReport* r) const {
    for (std::size_t a = 0; a < 6; ++a) r->fit_rms[a] = std::sqrt(sq[a] / n);
    r->fit_rms_m = std::sqrt(sq_m / n);
    r->fit_rms_deg = std::sqrt(sq_deg / n);
  }
};

// The rollout to T (landing on T exactly) and on to 2 T.
void RollOut(const DmpModel& m, DmpReport* r) {
  DmpReproducer rep(m);
  rep.Reset(m.start);
  FitAccumulator fit;
  fit.Add(m, 0.0, rep.state().x, r);
  const double T = m.duration_s;
  while (rep.state().t_s < T) {
    const double left = T - rep.state().t_s;
    const DmpStep& s = rep.Step(left < r->dt_s * (1.0 + 1e-9) ? left : r->dt_s, nullptr);
    fit.Add(m, std::min(s.tau_s, T), s.x, r);
  }
  fit.Finish(r);
  const DmpStep& end = rep.state();
  r->end_error_m = (end.x.head<3>() - m.goal.head<3>()).norm();
  r->end_error_deg = OrientationErrorDeg(end.x, m.goal);
  r->end_speed_m_s = end.xd.head<3>().norm();
  const auto steps = static_cast<long>(std::ceil(T / r->dt_s - 1e-9));
  for (long k = 0; k < steps; ++k) {
    const DmpStep& s = rep.Step(r->dt_s, nullptr);
    const double dev_m = (s.x.head<3>() - m.goal.head<3>()).norm();
    if (!(dev_m <= r->post_end_deviation_m)) {  // a nan is the worst
      r->post_end_deviation_m = dev_m;
      r->post_end_worst_t_s = s.t_s;
    }
    const double dev_deg = OrientationErrorDeg(s.x, m.goal);
    if (!(dev_deg <= r->post_end_deviation_deg)) r->post_end_deviation_deg = dev_deg;
  }
}

}  // namespace

double OrientationErrorDeg(const Vec6& a, const Vec6& b) {
  return RadToDeg(RotationAngle(RotationFromRpy(Vec3(a.tail<3>())) *
                                RotationFromRpy(Vec3(b.tail<3>())).transpose()));
}

DmpReport ReportOnDmp(const DmpModel& model, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("ReportOnDmp: dt_s must be > 0, got " + Num(dt_s));
  }
  DmpReport r;
  r.dt_s = dt_s;
  MovementSize(model, &r);
  r.condition_number = ConditionNumber(model);
  AttractorDistances(model, &r);
  RollOut(model, &r);
  return r;
}

std::string DmpReportProblem(const DmpModel& model, const DmpReport& r) {
  const DmpParams& p = model.params;
  if (!(r.condition_number <= p.max_condition_number)) {
    return "the Gaussian basis is ill-conditioned: condition number " + Num(r.condition_number) +
           " > dmp.max_condition_number (" + Num(p.max_condition_number) +
           "); the Gaussians overlap too much: lower dmp.basis_width (now " + Num(p.basis_width) +
           " centre spacings; 0.7 is the default) or dmp.num_basis (now " +
           std::to_string(p.num_basis) + ")";
  }
  const double allowed_m = p.post_end_tolerance * r.size_m + 1e-6;
  const double allowed_deg = p.post_end_tolerance * r.size_deg + 0.1;
  const bool position_ok = r.post_end_deviation_m <= allowed_m;
  const bool orientation_ok = r.post_end_deviation_deg <= allowed_deg;
  if (position_ok && orientation_ok) return "";
  std::string what =
      position_ok
          ? Num(r.post_end_deviation_deg) + " deg (allowed " + Num(allowed_deg) + " deg)"
          : Num(r.post_end_deviation_m) + " m at t = " + Num(r.post_end_worst_t_s) +
                " s (allowed " + Num(allowed_m) + " m, " + Num(100.0 * p.post_end_tolerance) +
                "% of the movement's " + Num(r.size_m) + " m)";
  std::string cause;
  if (r.end_speed_m_s * model.duration_s > 0.05 * std::max(r.size_m, 1e-9)) {
    cause = "it arrives at the end still moving (" + Num(r.end_speed_m_s) +
            " m/s): the demonstrations do not end at rest; trim them to end at rest, or damp "
            "the end with dmp.kv_mode \"critical\" or a larger dmp.kv (now " +
            Num(model.kv) + " 1/s)";
  } else {
    cause = "it is " + Num(r.end_error_m) + " m and " + Num(r.end_error_deg) +
            " deg from the goal at T; raise dmp.num_basis (now " + std::to_string(p.num_basis) +
            ") or the damping (dmp.kv_mode \"critical\")";
  }
  return "the reproduction does not stay at the goal after the demonstrations' duration T = " +
         Num(model.duration_s) + " s: it strays " + what + "; " + cause +
         ". dmp.post_end_tolerance sets what is allowed";
}

}  // namespace valvesim
