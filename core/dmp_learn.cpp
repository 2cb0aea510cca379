// LearnDmp: preprocessing of the demonstrations, attractors by least squares, stiffness from
// the residual covariance (the steps are documented in core/dmp.hpp).
#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "core/dmp.hpp"
#include "core/dmp_internal.hpp"

namespace valvesim {
namespace {

using Traj = std::vector<Vec6>;
using Matrix = Eigen::MatrixXd;

// Learning data: every demonstration on the common grid tau_k = k dt, k < N, in learning
// coordinates (p and rpy, or p and the rotation vector relative to R_ref).
struct Data {
  int num_demos = 0;
  int N = 0;
  double T = 0.0;
  double dt = 0.0;
  std::vector<Traj> x, xd, xdd;
  Traj mean_pose;                 // p and rpy, mean over the demonstrations (unsmoothed)
  Mat3 R_ref = Mat3::Identity();  // quaternion mode: the chart's origin (mean end orientation)
};

void CheckInputs(const std::vector<Demonstration>& demos, const DmpParams& params) {
  std::string text;
  for (const auto& issue : DmpParamIssues(params))
    text += (text.empty() ? "" : "\n") + issue.message;
  if (!text.empty()) throw std::invalid_argument(text);
  if (demos.empty()) throw std::invalid_argument("LearnDmp: needs at least one demonstration");
  for (std::size_t m = 0; m < demos.size(); ++m) {
    const std::string problem = DemonstrationProblem(demos[m]);
    if (!problem.empty()) {
      throw std::invalid_argument("demonstration " + std::to_string(m) +
                                  (demos[m].source.empty() ? "" : " (" + demos[m].source + ")") +
                                  ": " + problem);
    }
  }
}

// Unwrapped along each demonstration, then shifted by whole turns to start within pi of the
// first demonstration's start, so that the demonstrations can be averaged angle by angle.
std::vector<Demonstration> Align(const std::vector<Demonstration>& demos) {
  std::vector<Demonstration> out = demos;
  for (auto& d : out) UnwrapDemonstration(&d);
  const Vec3 ref = out.front().rpy_VE_rad.front();
  for (auto& d : out) {
    Vec3 shift;
    for (int a = 0; a < 3; ++a)
      shift[a] = UnwrapNear(d.rpy_VE_rad[0][a], ref[a]) - d.rpy_VE_rad[0][a];
    for (auto& rpy : d.rpy_VE_rad) rpy += shift;
  }
  return out;
}

// N poses (p, rpy) at equal steps over the demonstration's own duration, linear interpolation.
Traj Resample(const Demonstration& d, int N) {
  Traj out(static_cast<std::size_t>(N));
  const double t0 = d.t_s.front();
  const double D = d.duration_s();
  std::size_t j = 0;
  for (int k = 0; k < N; ++k) {
    const double t = k == N - 1 ? d.t_s.back() : t0 + D * k / (N - 1);
    while (j + 2 < d.t_s.size() && d.t_s[j + 1] < t) ++j;
    const double f = std::clamp((t - d.t_s[j]) / (d.t_s[j + 1] - d.t_s[j]), 0.0, 1.0);
    Vec6& x = out[static_cast<std::size_t>(k)];
    x.head<3>() = (1.0 - f) * d.p_VE_V_m[j] + f * d.p_VE_V_m[j + 1];
    x.tail<3>() = (1.0 - f) * d.rpy_VE_rad[j] + f * d.rpy_VE_rad[j + 1];
  }
  return out;
}

// Centred moving average of `width` (odd) samples; the window shrinks at the ends.
Traj Smooth(const Traj& in, int width) {
  const int N = static_cast<int>(in.size());
  Traj out(in.size());
  for (int k = 0; k < N; ++k) {
    const int r = std::min({width / 2, k, N - 1 - k});
    Vec6 sum = Vec6::Zero();
    for (int j = k - r; j <= k + r; ++j) sum += in[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(k)] = sum / (2 * r + 1);
  }
  return out;
}

// Central differences inside, one-sided at the two ends.
Traj Differentiate(const Traj& in, double dt) {
  const std::size_t N = in.size();
  Traj out(N);
  out[0] = (in[1] - in[0]) / dt;
  out[N - 1] = (in[N - 1] - in[N - 2]) / dt;
  for (std::size_t k = 1; k + 1 < N; ++k) out[k] = (in[k + 1] - in[k - 1]) / (2.0 * dt);
  return out;
}

Data Preprocess(const std::vector<Demonstration>& demos, const DmpParams& p) {
  const std::vector<Demonstration> aligned = Align(demos);
  Data data;
  data.num_demos = static_cast<int>(demos.size());
  data.N = p.num_samples;
  for (const auto& d : aligned) data.T += d.duration_s() / data.num_demos;
  data.dt = data.T / (data.N - 1);
  std::vector<Traj> poses;
  for (const auto& d : aligned) poses.push_back(Resample(d, data.N));
  data.mean_pose.assign(static_cast<std::size_t>(data.N), Vec6::Zero());
  for (const Traj& pose : poses) {
    for (int k = 0; k < data.N; ++k) data.mean_pose[k] += pose[k] / data.num_demos;
  }
  const bool quaternion = p.orientation == "quaternion";
  data.R_ref = RotationFromRpy(Vec3(data.mean_pose.back().tail<3>()));
  for (Traj& x : poses) {
    if (quaternion) {
      for (Vec6& pose : x) {
        const Mat3 R_rel = RotationFromRpy(Vec3(pose.tail<3>())) * data.R_ref.transpose();
        pose.tail<3>() = dmp_internal::LogRotation(Eigen::Quaterniond(R_rel));
      }
    }
    Traj xd = Differentiate(Smooth(x, p.smoothing_points), data.dt);
    data.xdd.push_back(Differentiate(Smooth(xd, p.smoothing_points), data.dt));
    data.xd.push_back(std::move(xd));
    data.x.push_back(std::move(x));
  }
  return data;
}

// Row k: the normalised weights at tau_k.
Matrix BasisMatrix(const DmpModel& model, const Data& data) {
  const int K = model.num_basis();
  Matrix H(data.N, K);
  std::vector<double> h(static_cast<std::size_t>(K));
  for (int k = 0; k < data.N; ++k) {
    DmpBasisWeights(model, k * data.dt, h.data());
    for (int i = 0; i < K; ++i) H(k, i) = h[static_cast<std::size_t>(i)];
  }
  return H;
}

// Mean over the demonstrations, sample by sample, of f(m, k) (a Vec6), as an N x 6 matrix.
template <class F>
Matrix MeanOver(const Data& data, F f) {
  Matrix out = Matrix::Zero(data.N, 6);
  for (int m = 0; m < data.num_demos; ++m) {
    for (int k = 0; k < data.N; ++k) out.row(k) += f(m, k).transpose() / data.num_demos;
  }
  return out;
}

// Least squares H * M = B for the K x 6 matrix M; with `pinned`, the last row of M is fixed.
Matrix SolveAttractors(const Matrix& H, const Matrix& B, const Vec6* pinned) {
  const Eigen::Index K = H.cols();
  const Eigen::Index free = pinned ? K - 1 : K;
  Matrix rhs = B;
  if (pinned) rhs -= H.col(K - 1) * pinned->transpose();
  Eigen::ColPivHouseholderQR<Matrix> qr(H.leftCols(free));
  if (qr.rank() < free) {
    throw std::invalid_argument("LearnDmp: the attractors are not identifiable (rank " +
                                std::to_string(qr.rank()) + " < " + std::to_string(free) +
                                "); use fewer Gaussians or more samples");
  }
  Matrix M(K, 6);
  M.topRows(free) = qr.solve(rhs);
  if (pinned) M.row(K - 1) = pinned->transpose();
  return M;
}

Vec6 Target(const Data& d, int m, int k, double kp, double kv) {
  return d.x[m][k] + d.xd[m][k] * (kv / kp) + d.xdd[m][k] / kp;
}

// Step 4 of core/dmp.hpp: W_i = (S_i + reg I)^-1, eigenvalues rescaled together.
std::vector<Mat6> LearnStiffness(const Data& data, const Matrix& H, const Matrix& MU,
                                 const DmpParams& p, double kv) {
  const Eigen::Index K = H.cols();
  std::vector<Mat6> S(static_cast<std::size_t>(K), Mat6::Zero());
  std::vector<double> wsum(static_cast<std::size_t>(K), 0.0);
  for (int m = 0; m < data.num_demos; ++m) {
    for (int k = 0; k < data.N; ++k) {
      const Vec6 y = Target(data, m, k, p.kp, kv);
      for (Eigen::Index i = 0; i < K; ++i) {
        const double h = H(k, i);
        if (h == 0.0) continue;
        const Vec6 r = y - MU.row(i).transpose();
        S[i].noalias() += h * r * r.transpose();
        wsum[i] += h;
      }
    }
  }
  std::vector<Mat6> V(S.size());
  std::vector<Vec6> lambda(S.size());
  double lmin = std::numeric_limits<double>::infinity(), lmax = 0.0;
  for (std::size_t i = 0; i < S.size(); ++i) {
    const Mat6 C = S[i] / wsum[i] + p.regularization * Mat6::Identity();
    Eigen::SelfAdjointEigenSolver<Mat6> es(C);
    V[i] = es.eigenvectors();
    lambda[i] = es.eigenvalues().cwiseInverse();  // eigenvalues of W_i = C^-1
    lmin = std::min(lmin, lambda[i].minCoeff());
    lmax = std::max(lmax, lambda[i].maxCoeff());
  }
  std::vector<Mat6> stiffness(S.size());
  const bool flat = !(lmax - lmin > 1e-12 * lmax);
  for (std::size_t i = 0; i < S.size(); ++i) {
    Vec6 mapped;
    for (int a = 0; a < 6; ++a) {
      mapped[a] = flat ? std::clamp(p.kp, p.kp_min, p.kp_max)
                       : p.kp_min + (p.kp_max - p.kp_min) * (lambda[i][a] - lmin) / (lmax - lmin);
    }
    const Mat6 Ki = V[i] * mapped.asDiagonal() * V[i].transpose();
    stiffness[i] = 0.5 * (Ki + Ki.transpose());  // exactly symmetric
  }
  return stiffness;
}

// Step 5 of core/dmp.hpp: with m_i = K_i mu_i the problem is linear with the same H.
Matrix RefitAttractors(const Data& data, const Matrix& H, const std::vector<Mat6>& Kp,
                       const Vec6* pinned, double kv) {
  const Matrix xbar = MeanOver(data, [&](int m, int k) { return data.x[m][k]; });
  Matrix B =
      MeanOver(data, [&](int m, int k) { return Vec6(data.xdd[m][k] + kv * data.xd[m][k]); });
  for (int k = 0; k < data.N; ++k) {
    Mat6 Keff = Mat6::Zero();
    for (Eigen::Index i = 0; i < H.cols(); ++i) Keff += H(k, i) * Kp[static_cast<std::size_t>(i)];
    B.row(k) += (Keff * xbar.row(k).transpose()).transpose();
  }
  Vec6 pinned_m;
  if (pinned) pinned_m = Kp.back() * *pinned;
  Matrix M = SolveAttractors(H, B, pinned ? &pinned_m : nullptr);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    M.row(i) = Kp[static_cast<std::size_t>(i)].ldlt().solve(Vec6(M.row(i).transpose())).transpose();
  }
  return M;
}

// Attractors from learning coordinates to poses (p, rpy).
std::vector<Vec6> ToPoses(const Matrix& MU, const Data& data, bool quaternion) {
  std::vector<Vec6> out(static_cast<std::size_t>(MU.rows()));
  Vec3 previous = data.mean_pose.front().tail<3>();
  for (Eigen::Index i = 0; i < MU.rows(); ++i) {
    Vec6 x = MU.row(i).transpose();
    if (quaternion) {
      const Mat3 R = dmp_internal::ExpRotation(Vec3(x.tail<3>())).toRotationMatrix() * data.R_ref;
      const Vec3 rpy = RpyFromRotation(R);
      for (int a = 0; a < 3; ++a) x[3 + a] = UnwrapNear(rpy[a], previous[a]);
      previous = x.tail<3>();
    }
    out[static_cast<std::size_t>(i)] = x;
  }
  return out;
}

}  // namespace

DmpModel LearnDmp(const std::vector<Demonstration>& demos, const DmpParams& params) {
  CheckInputs(demos, params);
  const Data data = Preprocess(demos, params);
  DmpModel model;
  model.params = params;
  model.duration_s = data.T;
  const int K = params.num_basis;
  model.variance_s2 = params.variance_factor * data.T / K;
  model.kv = params.kv_mode == "critical" ? 2.0 * std::sqrt(params.kp) : params.kv;
  for (int i = 0; i < K; ++i) model.centers_s.push_back(data.T * i / (K - 1));

  const Matrix H = BasisMatrix(model, data);
  const double kp = params.kp, kv = model.kv;
  const Matrix Y = MeanOver(data, [&](int m, int k) { return Target(data, m, k, kp, kv); });
  const Vec6 goal_coords = MeanOver(data, [&](int m, int) { return data.x[m].back(); }).row(0);
  const Vec6* pinned = params.pin_goal ? &goal_coords : nullptr;
  Matrix MU = SolveAttractors(H, Y, pinned);

  if (params.stiffness == "learned") {
    model.stiffness = LearnStiffness(data, H, MU, params, kv);
    if (params.refit_attractors) MU = RefitAttractors(data, H, model.stiffness, pinned, kv);
  } else {
    model.stiffness.assign(static_cast<std::size_t>(K), kp * Mat6::Identity());
  }
  model.attractors = ToPoses(MU, data, params.orientation == "quaternion");
  model.start = data.mean_pose.front();
  model.goal = data.mean_pose.back();
  model.mean_pose = data.mean_pose;
  for (const auto& d : demos) {
    model.demo_durations_s.push_back(d.duration_s());
    model.demo_sources.push_back(d.source);
  }
  return model;
}

}  // namespace valvesim
