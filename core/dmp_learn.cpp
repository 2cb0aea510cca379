// LearnDmp: preprocessing of the demonstrations, attractors by regularised least squares,
// stiffness from the residual covariance (the steps are documented in core/dmp.hpp).
#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "core/dmp.hpp"
#include "core/dmp_internal.hpp"

namespace valvesim {
namespace {

using Traj = std::vector<Vec6>;
using Matrix = Eigen::MatrixXd;
using dmp_internal::LogRotation;

// Learning data: every demonstration on the common grid tau_k = k dt, k < N, in learning
// coordinates (p and rpy, or p and the rotation vector relative to R_goal).
struct Data {
  int num_demos = 0;
  int N = 0;
  double T = 0.0;
  double dt = 0.0;
  std::vector<Traj> x, xd, xdd;
  Traj mean_pose;                   // p and rpy, mean over the demonstrations (unsmoothed)
  Vec6 goal_coords = Vec6::Zero();  // the mean end pose in learning coordinates
  Vec3 goal_rpy = Vec3::Zero();     // the goal orientation (quaternion mode: R_goal's rpy)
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

// The Karcher mean of the rotations: R with sum_m log(R_m R^T) = 0 (a few fixed-point steps
// from the first one; they converge quadratically for orientations within ~90 deg).
Mat3 MeanRotation(const std::vector<Mat3>& Rs) {
  Mat3 R = Rs.front();
  for (int iter = 0; iter < 20; ++iter) {
    Vec3 mean = Vec3::Zero();
    for (const Mat3& Rm : Rs) mean += LogRotation(Mat3(Rm * R.transpose()));
    mean /= static_cast<double>(Rs.size());
    R = dmp_internal::ExpRotation(mean).toRotationMatrix() * R;
    if (mean.norm() < 1e-15) break;
  }
  return R;
}

// Quaternion mode: the orientation of every pose becomes the rotation vector of
// R_VE R_goal^T, continuous along the demonstration from its end (the principal value).
void ToRotationVectors(const Mat3& R_goal, Traj* poses) {
  Vec3 reference = Vec3::Zero();
  for (auto it = poses->rbegin(); it != poses->rend(); ++it) {
    const Mat3 R_rel = RotationFromRpy(Vec3(it->tail<3>())) * R_goal.transpose();
    reference = dmp_internal::UnwrapRotationVector(LogRotation(R_rel), reference);
    it->tail<3>() = reference;
  }
}

// Mean pose in rpy from the mean in learning coordinates (quaternion mode), unwrapped from
// the goal backwards.
Traj MeanPoseFromRotationVectors(const Traj& mean_z, const Mat3& R_goal, const Vec3& goal_rpy) {
  Traj out(mean_z.size());
  Vec3 reference = goal_rpy;
  for (std::size_t k = mean_z.size(); k-- > 0;) {
    const Mat3 R = dmp_internal::ExpRotation(Vec3(mean_z[k].tail<3>())).toRotationMatrix() * R_goal;
    reference = dmp_internal::UnwrapRpyNear(RpyFromRotation(R), reference);
    out[k] << mean_z[k].head<3>(), reference;
  }
  return out;
}

Traj MeanOf(const std::vector<Traj>& trajs, int N) {
  Traj mean(static_cast<std::size_t>(N), Vec6::Zero());
  for (const Traj& t : trajs) {
    for (int k = 0; k < N; ++k) mean[k] += t[k] / static_cast<double>(trajs.size());
  }
  return mean;
}

// Quaternion mode: R_goal (through its rpy, so a saved model reproduces it bit for bit), the
// poses as rotation vectors, the mean pose back in rpy.
void PrepareQuaternion(std::vector<Traj>* poses, Data* data) {
  std::vector<Mat3> ends;
  for (const Traj& x : *poses) ends.push_back(RotationFromRpy(Vec3(x.back().tail<3>())));
  data->goal_rpy = dmp_internal::UnwrapRpyNear(RpyFromRotation(MeanRotation(ends)),
                                               data->mean_pose.back().tail<3>());
  const Mat3 R_goal = RotationFromRpy(data->goal_rpy);
  for (Traj& x : *poses) ToRotationVectors(R_goal, &x);
  const Traj mean_z = MeanOf(*poses, data->N);
  data->mean_pose = MeanPoseFromRotationVectors(mean_z, R_goal, data->goal_rpy);
  data->goal_coords << mean_z.back().head<3>(), Vec3::Zero();  // the chart's origin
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
  data.mean_pose = MeanOf(poses, data.N);
  if (p.orientation == "quaternion") {
    PrepareQuaternion(&poses, &data);
  } else {
    data.goal_rpy = data.mean_pose.back().tail<3>();
    for (const Traj& x : poses) data.goal_coords += x.back() / data.num_demos;
  }
  for (Traj& x : poses) {
    Traj xd = Differentiate(Smooth(x, p.smoothing_points), data.dt);
    data.xdd.push_back(Differentiate(Smooth(xd, p.smoothing_points), data.dt));
    data.xd.push_back(std::move(xd));
    data.x.push_back(std::move(x));
  }
  return data;
}

// Row k: the weights at tau_k.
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

// Regularised least squares H M = B for the K x 6 matrix M (step 3 of core/dmp.hpp): the
// normal equations plus ridge * mean(diag H^T H) * (M - B(c_i)); with `pinned`, the last row
// of M is fixed.
Matrix SolveAttractors(const Matrix& H, const Matrix& B, const Vec6* pinned, double ridge) {
  const Eigen::Index K = H.cols(), N = H.rows();
  const Eigen::Index free = pinned ? K - 1 : K;
  Matrix rhs = B;
  if (pinned) rhs -= H.col(K - 1) * pinned->transpose();
  Matrix A = Matrix::Zero(free, free);
  A.selfadjointView<Eigen::Lower>().rankUpdate(H.leftCols(free).transpose());
  A = A.selfadjointView<Eigen::Lower>();
  Matrix b = H.leftCols(free).transpose() * rhs;
  const double lambda = ridge * A.trace() / static_cast<double>(free);
  for (Eigen::Index i = 0; i < free; ++i) {
    // The target at the sample nearest the centre c_i = i T/(K-1).
    const Eigen::Index k = static_cast<Eigen::Index>(
        std::llround(static_cast<double>(i * (N - 1)) / static_cast<double>(K - 1)));
    A(i, i) += lambda;
    b.row(i) += lambda * B.row(k);
  }
  Eigen::LDLT<Matrix> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-15)) {
    throw std::invalid_argument(
        "LearnDmp: the attractors are not identifiable (singular least squares); use fewer "
        "Gaussians (dmp.num_basis), more samples (dmp.num_samples) or a dmp.ridge > 0");
  }
  Matrix M(K, 6);
  M.topRows(free) = ldlt.solve(b);
  if (pinned) M.row(K - 1) = pinned->transpose();
  return M;
}

Vec6 Target(const Data& d, int m, int k, double kp, double kv) {
  return d.x[m][k] + d.xd[m][k] * (kv / kp) + d.xdd[m][k] / kp;
}

// The h_i-weighted residual covariances S_i / sum_k h_ik of step 4. With the mean target
// ybar_k and the across-demonstration covariance C_k at each sample,
// sum_m (y_mk - mu)(y_mk - mu)^T = M (C_k + (ybar_k - mu)(ybar_k - mu)^T), so the work is
// per sample, not per sample and demonstration.
std::vector<Mat6> ResidualCovariances(const Data& data, const Matrix& H, const Matrix& MU,
                                      const DmpParams& p, double kv) {
  const Eigen::Index K = H.cols();
  std::vector<Mat6> S(static_cast<std::size_t>(K), Mat6::Zero());
  std::vector<double> wsum(static_cast<std::size_t>(K), 0.0);
  std::vector<Vec6> y(static_cast<std::size_t>(data.num_demos));
  for (int k = 0; k < data.N; ++k) {
    Vec6 ybar = Vec6::Zero();
    for (int m = 0; m < data.num_demos; ++m) {
      y[m] = Target(data, m, k, p.kp, kv);
      ybar += y[m] / data.num_demos;
    }
    Mat6 C = Mat6::Zero();
    for (const Vec6& ym : y) C.noalias() += (ym - ybar) * (ym - ybar).transpose();
    C /= data.num_demos;
    for (Eigen::Index i = 0; i < K; ++i) {
      const double h = H(k, i);
      if (h == 0.0) continue;
      const Vec6 e = ybar - MU.row(i).transpose();
      S[i].noalias() += h * (C + e * e.transpose());
      wsum[i] += h;
    }
  }
  for (std::size_t i = 0; i < S.size(); ++i) S[i] /= wsum[i];
  return S;
}

// Step 4 of core/dmp.hpp: W_i = (S_i + reg I)^-1, eigenvalues rescaled together.
std::vector<Mat6> LearnStiffness(const Data& data, const Matrix& H, const Matrix& MU,
                                 const DmpParams& p, double kv) {
  const std::vector<Mat6> S = ResidualCovariances(data, H, MU, p, kv);
  std::vector<Mat6> V(S.size());
  std::vector<Vec6> lambda(S.size());
  double lmin = std::numeric_limits<double>::infinity(), lmax = 0.0;
  for (std::size_t i = 0; i < S.size(); ++i) {
    Eigen::SelfAdjointEigenSolver<Mat6> es(S[i] + p.regularization * Mat6::Identity());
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
                       const Vec6* pinned, double kv, double ridge) {
  const Matrix xbar = MeanOver(data, [&](int m, int k) { return data.x[m][k]; });
  Matrix B =
      MeanOver(data, [&](int m, int k) { return Vec6(data.xdd[m][k] + kv * data.xd[m][k]); });
  for (int k = 0; k < data.N; ++k) {
    Mat6 Keff = Mat6::Zero();
    for (Eigen::Index i = 0; i < H.cols(); ++i) {
      if (H(k, i) != 0.0) Keff += H(k, i) * Kp[static_cast<std::size_t>(i)];
    }
    B.row(k) += (Keff * xbar.row(k).transpose()).transpose();
  }
  Vec6 pinned_m;
  if (pinned) pinned_m = Kp.back() * *pinned;
  Matrix M = SolveAttractors(H, B, pinned ? &pinned_m : nullptr, ridge);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    M.row(i) = Kp[static_cast<std::size_t>(i)].ldlt().solve(Vec6(M.row(i).transpose())).transpose();
  }
  if (pinned) M.row(M.rows() - 1) = pinned->transpose();  // exactly, not through K^-1 K
  return M;
}

DmpModel ModelFrame(const Data& data, const DmpParams& params) {
  DmpModel model;
  model.params = params;
  model.duration_s = data.T;
  const int K = params.num_basis;
  const double sigma_s = params.basis_width * data.T / (K - 1);
  model.variance_s2 = sigma_s * sigma_s;
  model.kv = params.kv_mode == "critical" ? 2.0 * std::sqrt(params.kp) : params.kv;
  for (int i = 0; i < K; ++i) model.centers_s.push_back(data.T * i / (K - 1));
  model.start = data.mean_pose.front();
  model.goal << data.mean_pose.back().head<3>(), data.goal_rpy;
  model.mean_pose = data.mean_pose;
  return model;
}

}  // namespace

DmpModel LearnDmp(const std::vector<Demonstration>& demos, const DmpParams& params) {
  CheckInputs(demos, params);
  const Data data = Preprocess(demos, params);
  DmpModel model = ModelFrame(data, params);
  const Matrix H = BasisMatrix(model, data);
  const double kp = params.kp, kv = model.kv;
  const Matrix Y = MeanOver(data, [&](int m, int k) { return Target(data, m, k, kp, kv); });
  const Vec6* pinned = params.pin_goal ? &data.goal_coords : nullptr;
  Matrix MU = SolveAttractors(H, Y, pinned, params.ridge);
  if (params.stiffness == "learned") {
    model.stiffness = LearnStiffness(data, H, MU, params, kv);
    if (params.refit_attractors) {
      MU = RefitAttractors(data, H, model.stiffness, pinned, kv, params.ridge);
    }
  } else {
    model.stiffness.assign(static_cast<std::size_t>(params.num_basis), kp * Mat6::Identity());
  }
  for (Eigen::Index i = 0; i < MU.rows(); ++i) model.attractors.emplace_back(MU.row(i).transpose());
  for (const auto& d : demos) {
    model.demo_durations_s.push_back(d.duration_s());
    model.demo_sources.push_back(d.source);
  }
  return model;
}

}  // namespace valvesim
