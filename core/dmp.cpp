// The DMP's weights and reproduction; parameter and model checks are in core/dmp_params.cpp,
// learning in core/dmp_learn.cpp.
#include "core/dmp.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/dmp_internal.hpp"

namespace valvesim {
namespace {

using dmp_internal::UnwrapRpyNear;

// A basis weight below 1e-12 of the largest is dropped: exp(-27.63...) = 1e-12.
constexpr double kWeightCutoff = 27.631021115928547;

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

double MinJerk(double u) { return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u); }

}  // namespace

namespace dmp_internal {

int BasisWindowReach(const DmpModel& m) {
  // Centres are equally spaced (DmpModelProblem): only those within sqrt(2 cutoff) sigma of
  // the nearest one can carry weight; one more on each side for rounding.
  const double sigma = std::sqrt(m.variance_s2);
  return static_cast<int>(std::ceil(std::sqrt(2.0 * kWeightCutoff) * sigma / CenterSpacing(m))) + 1;
}

void BasisWeightsWindow(const DmpModel& m, double tau_s, double* h, int* lo, int* hi) {
  const int K = m.num_basis();
  if (tau_s >= m.duration_s) {  // past the end blend: the last attractor alone
    *lo = K - 1;
    *hi = K;
    h[K - 1] = 1.0;
    return;
  }
  const double dc = CenterSpacing(m);
  const int reach = BasisWindowReach(m);
  const int nearest = static_cast<int>(std::clamp(std::round(tau_s / dc), 0.0, K - 1.0));
  *lo = std::max(0, nearest - reach);
  *hi = std::min(K, nearest + reach + 1);
  double d2_min = std::numeric_limits<double>::infinity();
  for (int i = *lo; i < *hi; ++i) {
    const double d = tau_s - m.centers_s[static_cast<std::size_t>(i)];
    h[i] = d * d;
    d2_min = std::min(d2_min, h[i]);
  }
  // Relative to the nearest centre, so the weights stay finite however far tau is from it.
  const double inv_2var = 0.5 / m.variance_s2;
  double sum = 0.0;
  for (int i = *lo; i < *hi; ++i) {
    const double e = (h[i] - d2_min) * inv_2var;
    h[i] = e > kWeightCutoff ? 0.0 : std::exp(-e);
    sum += h[i];
  }
  const double blend_start_s = m.duration_s - dc;
  const double b = tau_s > blend_start_s ? MinJerk((tau_s - blend_start_s) / dc) : 0.0;
  const double scale = (1.0 - b) / sum;
  for (int i = *lo; i < *hi; ++i) h[i] *= scale;
  if (b > 0.0) {
    if (*hi < K) {  // the last centre lies within the window whenever b > 0; kept general
      for (int i = *hi; i < K; ++i) h[i] = 0.0;
      *hi = K;
    }
    h[K - 1] += b;
  }
}

}  // namespace dmp_internal

void DmpBasisWeights(const DmpModel& model, double tau_s, double* h) {
  int lo = 0, hi = 0;
  dmp_internal::BasisWeightsWindow(model, tau_s, h, &lo, &hi);
  for (int i = 0; i < lo; ++i) h[i] = 0.0;
  for (int i = hi; i < model.num_basis(); ++i) h[i] = 0.0;
}

// --- Reproduction ---

DmpReproducer::DmpReproducer(const DmpModel& model) : model_(model) {
  const std::string problem = DmpModelProblem(model_);
  if (!problem.empty()) throw std::invalid_argument("DmpReproducer: invalid model: " + problem);
  quaternion_ = model_.params.orientation == "quaternion";
  stopping_ = model_.params.phase == "stopping";
  h_.assign(model_.centers_s.size(), 0.0);
  R_goal_ = RotationFromRpy(Vec3(model_.goal.tail<3>()));
  z_start_.head<3>() = model_.start.head<3>();
  z_start_.tail<3>() = model_.start.tail<3>();
  if (quaternion_) {
    // The start's rotation vector, continuous along the mean demonstration from the goal
    // (where it is 0) back to the start, as learning took it.
    Vec3 r = Vec3::Zero();
    for (auto it = model_.mean_pose.rbegin(); it != model_.mean_pose.rend(); ++it) {
      const Mat3 R = RotationFromRpy(Vec3(it->tail<3>())) * R_goal_.transpose();
      r = dmp_internal::UnwrapRotationVector(dmp_internal::LogRotation(R), r);
    }
    z_start_.tail<3>() = r;
  }
  Reset(model_.start);
}

Vec6 DmpReproducer::ToCoordinates(const Vec6& x, const Vec6& reference) const {
  Vec6 z;
  z.head<3>() = x.head<3>();
  if (quaternion_) {
    const Mat3 R = RotationFromRpy(Vec3(x.tail<3>())) * R_goal_.transpose();
    z.tail<3>() =
        dmp_internal::UnwrapRotationVector(dmp_internal::LogRotation(R), reference.tail<3>());
  } else {
    z.tail<3>() = UnwrapRpyNear(x.tail<3>(), reference.tail<3>());
  }
  return z;
}

void DmpReproducer::Reset(const Vec6& x0, const Vec6& xd0, double tau0_s) {
  out_ = DmpStep{};
  out_.tau_s = std::isfinite(tau0_s) ? std::clamp(tau0_s, 0.0, model_.duration_s) : 0.0;
  z_ = ToCoordinates(x0, z_start_);
  out_.x.head<3>() = x0.head<3>();
  out_.x.tail<3>() =
      quaternion_ ? UnwrapRpyNear(x0.tail<3>(), model_.start.tail<3>()) : Vec3(z_.tail<3>());
  SetState(x0, xd0);
}

void DmpReproducer::SetState(const Vec6& x, const Vec6& xd) {
  z_ = ToCoordinates(x, z_);
  zd_ = xd;
  if (quaternion_) {
    const Vec3 rpy = UnwrapRpyNear(x.tail<3>(), out_.x.tail<3>());
    const Vec3 w = dmp_internal::RpyRateToAngularVelocity(rpy) * xd.tail<3>();
    zd_.tail<3>() = dmp_internal::LeftJacobianInverse(z_.tail<3>()) * w;
  }
  UpdateOutput();
}

Vec6 DmpReproducer::Acceleration(double tau_s) const {
  int lo = 0, hi = 0;
  dmp_internal::BasisWeightsWindow(model_, tau_s, h_.data(), &lo, &hi);
  Vec6 acc = Vec6::Zero();
  for (int i = lo; i < hi; ++i) {
    const double h = h_[static_cast<std::size_t>(i)];
    if (h == 0.0) continue;
    const auto k = static_cast<std::size_t>(i);
    acc.noalias() += h * (model_.stiffness[k] * (model_.attractors[k] - z_));
  }
  // The weights sum to 1, so sum_i h_i (-kv zd) = -kv zd.
  acc -= model_.kv * zd_;
  return acc;
}

void DmpReproducer::Substep(double h_s) {
  zd_ += h_s * Acceleration(out_.tau_s);
  z_ += h_s * zd_;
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
  out_.x.head<3>() = z_.head<3>();
  out_.xd.head<3>() = zd_.head<3>();
  if (quaternion_) {
    const Vec3 r = z_.tail<3>();
    const Mat3 R = dmp_internal::ExpRotation(r).toRotationMatrix() * R_goal_;
    out_.x.tail<3>() = UnwrapRpyNear(RpyFromRotation(R), out_.x.tail<3>());
    out_.w_VE_V_rad_s = dmp_internal::LeftJacobian(r) * zd_.tail<3>();
    const Mat3 E = dmp_internal::RpyRateToAngularVelocity(out_.x.tail<3>());
    // Euler rates are undefined at pitch = +-pi/2; report 0 there.
    out_.xd.tail<3>() =
        std::abs(std::cos(out_.x[4])) > 1e-9 ? Vec3(E.inverse() * out_.w_VE_V_rad_s) : Vec3::Zero();
  } else {
    out_.x.tail<3>() = z_.tail<3>();
    out_.xd.tail<3>() = zd_.tail<3>();
    out_.w_VE_V_rad_s = dmp_internal::RpyRateToAngularVelocity(Vec3(z_.tail<3>())) * zd_.tail<3>();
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

Vec6 MeanPoseAt(const DmpModel& model, double tau_s) {
  const std::size_t N = model.mean_pose.size();
  const double step = model.duration_s / static_cast<double>(N - 1);
  const double u = std::clamp(tau_s, 0.0, model.duration_s) / step;
  const std::size_t j = std::min(static_cast<std::size_t>(u), N - 2);
  const double f = u - static_cast<double>(j);
  return (1.0 - f) * model.mean_pose[j] + f * model.mean_pose[j + 1];
}

double PhaseAtDistance(const DmpModel& model, double distance_m) {
  const std::size_t N = model.mean_pose.size();
  if (!(distance_m > 0.0)) return model.duration_s;
  const Vec3 goal = model.goal.head<3>();
  for (std::size_t k = N; k-- > 0;) {
    if ((model.mean_pose[k].head<3>() - goal).norm() >= distance_m) {
      return model.duration_s * static_cast<double>(k) / static_cast<double>(N - 1);
    }
  }
  return 0.0;
}

double RmsToDemoMean(const DmpModel& model, const std::vector<double>& tau_s,
                     const std::vector<Vec3>& p_VE_V_m) {
  if (tau_s.empty() || tau_s.size() != p_VE_V_m.size()) {
    throw std::invalid_argument(
        "RmsToDemoMean: needs as many phase times as positions (> 0), got " +
        std::to_string(tau_s.size()) + " and " + std::to_string(p_VE_V_m.size()));
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < tau_s.size(); ++k) {
    sum += (p_VE_V_m[k] - MeanPoseAt(model, tau_s[k]).head<3>()).squaredNorm();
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
