// LearnDmp: attractors by regularised least squares, stiffness from the residual covariance
// (the steps are documented in core/dmp.hpp; preprocessing is core/dmp_preprocess.cpp).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/dmp.hpp"
#include "core/dmp_internal.hpp"
#include "core/dmp_preprocess.hpp"

namespace valvesim {
namespace {

using Matrix = Eigen::MatrixXd;
using dmp_internal::GridSample;
using dmp_internal::LearningData;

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

// The basis matrix H (N x K, H(k, i) = h_i(tau_k)) by rows of the same width W: each row is
// the window of its non-zero weights (core/dmp.cpp), so the products below cost N W^2, not
// N K^2, with the same sums (the entries left out are exactly 0).
class Basis {
 public:
  Basis(const DmpModel& model, const LearningData& data)
      : K_(model.num_basis()),
        W_(std::min(K_, 2 * dmp_internal::BasisWindowReach(model) + 1)),
        first_(static_cast<std::size_t>(data.N)),
        h_(static_cast<std::size_t>(data.N) * static_cast<std::size_t>(W_)) {
    std::vector<double> h(static_cast<std::size_t>(K_));
    for (int k = 0; k < data.N; ++k) {
      int lo = 0, hi = 0;
      dmp_internal::BasisWeightsWindow(model, k * data.dt, h.data(), &lo, &hi);
      const int first = std::min(lo, K_ - W_);  // hi - lo <= W
      first_[static_cast<std::size_t>(k)] = first;
      double* row = &h_[static_cast<std::size_t>(k) * static_cast<std::size_t>(W_)];
      for (int j = 0; j < W_; ++j) {
        const int i = first + j;
        row[j] = i >= lo && i < hi ? h[static_cast<std::size_t>(i)] : 0.0;
      }
    }
  }

  int cols() const { return K_; }
  int width() const { return W_; }
  // Row k holds H(k, first(k) + j), j < width().
  int first(int k) const { return first_[static_cast<std::size_t>(k)]; }
  const double* row(int k) const {
    return &h_[static_cast<std::size_t>(k) * static_cast<std::size_t>(W_)];
  }

 private:
  int K_, W_;
  std::vector<int> first_;
  std::vector<double> h_;
};

// Regularised least squares H M = B for the K x 6 matrix M (step 3 of core/dmp.hpp): the
// normal equations plus ridge * mean(diag H^T H) * (M - B(c_i)); with `pinned`, the last row
// of M is fixed. The matrix and its factorisation depend on H alone, so the refit of step 5
// reuses them.
class AttractorSolver {
 public:
  AttractorSolver(const Basis& H, int N, bool pinned, double ridge)
      : H_(H), N_(N), free_(pinned ? H.cols() - 1 : H.cols()) {
    // The lower triangle of H^T H over the free columns, then mirrored.
    Matrix A = Matrix::Zero(free_, free_);
    for (int k = 0; k < N; ++k) {
      const double* h = H.row(k);
      const int first = H.first(k);
      for (int a = 0; a < H.width() && first + a < free_; ++a) {
        for (int b = 0; b <= a; ++b) A(first + a, first + b) += h[a] * h[b];
      }
    }
    A = A.selfadjointView<Eigen::Lower>();
    lambda_ = ridge * A.trace() / static_cast<double>(free_);
    const int K = H.cols();
    nearest_.resize(static_cast<std::size_t>(free_));
    for (int i = 0; i < free_; ++i) {
      // The target at the sample nearest the centre c_i = i T/(K-1).
      nearest_[static_cast<std::size_t>(i)] = static_cast<int>(
          std::llround(static_cast<double>(i * (N - 1)) / static_cast<double>(K - 1)));
      A(i, i) += lambda_;
    }
    ldlt_.compute(A);
    if (ldlt_.info() != Eigen::Success || !(ldlt_.rcond() > 1e-15)) {
      throw std::invalid_argument(
          "LearnDmp: the attractors are not identifiable (singular least squares); use fewer "
          "Gaussians (dmp.num_basis), more samples (dmp.num_samples) or a dmp.ridge > 0");
    }
  }

  // target(k): the 6-vector B_k of sample k, taken once per sample in order; pinned: the last
  // row of M when constructed with `pinned`.
  template <typename Target>
  Matrix Solve(const Target& target, const Vec6* pinned) const {
    const int K = H_.cols();
    Matrix b = Matrix::Zero(free_, 6);
    Matrix at_centres(free_, 6);  // B at the samples nearest the centres
    std::size_t next = 0;
    for (int k = 0; k < N_; ++k) {
      const Vec6 B = target(k);
      while (next < nearest_.size() && nearest_[next] == k) {
        at_centres.row(static_cast<Eigen::Index>(next++)) = B.transpose();
      }
      const double* h = H_.row(k);
      const int first = H_.first(k);
      Vec6 r = B;
      if (pinned && first + H_.width() == K) r -= h[K - 1 - first] * *pinned;
      for (int a = 0; a < H_.width() && first + a < free_; ++a) {
        b.row(first + a) += h[a] * r.transpose();
      }
    }
    b += lambda_ * at_centres;
    Matrix M(K, 6);
    M.topRows(free_) = ldlt_.solve(b);
    if (pinned) M.row(K - 1) = pinned->transpose();
    return M;
  }

 private:
  const Basis& H_;
  int N_;
  int free_;
  double lambda_ = 0.0;
  std::vector<int> nearest_;
  Eigen::LDLT<Matrix> ldlt_;
};

// The h_i-weighted residual covariances S_i / sum_k h_ik of step 4. With the mean target
// ybar_k and the across-demonstration covariance C_k at each sample,
// sum_m (y_mk - mu)(y_mk - mu)^T = M (C_k + (ybar_k - mu)(ybar_k - mu)^T), so the work is
// per sample, not per sample and demonstration.
std::vector<Mat6> ResidualCovariances(const LearningData& data, const Basis& H, const Matrix& MU) {
  const int K = H.cols();
  std::vector<Mat6> S(static_cast<std::size_t>(K), Mat6::Zero());
  std::vector<double> wsum(static_cast<std::size_t>(K), 0.0);
  for (int k = 0; k < data.N; ++k) {
    const GridSample& s = data.samples[static_cast<std::size_t>(k)];
    const double* row = H.row(k);
    for (int j = 0; j < H.width(); ++j) {
      const double h = row[j];
      if (h == 0.0) continue;
      const std::size_t i = static_cast<std::size_t>(H.first(k)) + static_cast<std::size_t>(j);
      const Vec6 e = s.y - MU.row(static_cast<Eigen::Index>(i)).transpose();
      S[i].noalias() += h * (s.y_cov + e * e.transpose());
      wsum[i] += h;
    }
  }
  for (std::size_t i = 0; i < S.size(); ++i) S[i] /= wsum[i];
  return S;
}

// kp * T^2 of the softest spring that still follows a movement of duration T, 1/s^2 * s^2.
constexpr double kFollowingStiffness = 20.0;

// Step 4 of core/dmp.hpp: W_i = (S_i + reg I)^-1, eigenvalues rescaled together.
std::vector<Mat6> LearnStiffness(const LearningData& data, const Basis& H, const Matrix& MU,
                                 const DmpParams& p) {
  const std::vector<Mat6> S = ResidualCovariances(data, H, MU);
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
  // The softest spring must be able to follow a movement of duration T: a period of at most
  // 1.4 T, kp >= (2 pi / 1.4 T)^2 ~ 20 / T^2. Only movements shorter than about 2 s raise
  // kp_min (a 1 s movement with kp_min = 5, a 2.8 s period, strays 1-2.4% after T).
  const double kp_floor =
      std::min(p.kp_max, std::max(p.kp_min, kFollowingStiffness / (data.T * data.T)));
  std::vector<Mat6> stiffness(S.size());
  const bool flat = !(lmax - lmin > 1e-12 * lmax);
  for (std::size_t i = 0; i < S.size(); ++i) {
    Vec6 mapped;
    for (int a = 0; a < 6; ++a) {
      mapped[a] = flat ? std::clamp(p.kp, kp_floor, p.kp_max)
                       : kp_floor + (p.kp_max - kp_floor) * (lambda[i][a] - lmin) / (lmax - lmin);
    }
    const Mat6 Ki = V[i] * mapped.asDiagonal() * V[i].transpose();
    stiffness[i] = 0.5 * (Ki + Ki.transpose());  // exactly symmetric
  }
  return stiffness;
}

// Step 5 of core/dmp.hpp: with m_i = K_i mu_i the problem is linear with the same H.
Matrix RefitAttractors(const LearningData& data, const Basis& H, const std::vector<Mat6>& Kp,
                       const AttractorSolver& solver, const Vec6* pinned, double kv) {
  const auto target = [&](int k) {
    const GridSample& s = data.samples[static_cast<std::size_t>(k)];
    const double* row = H.row(k);
    Mat6 Keff = Mat6::Zero();
    for (int j = 0; j < H.width(); ++j) {
      if (row[j] != 0.0)
        Keff += row[j] * Kp[static_cast<std::size_t>(H.first(k)) + static_cast<std::size_t>(j)];
    }
    return Vec6(s.xdd + kv * s.xd + Keff * s.x);
  };
  Vec6 pinned_m;
  if (pinned) pinned_m = Kp.back() * *pinned;
  Matrix M = solver.Solve(target, pinned ? &pinned_m : nullptr);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    M.row(i) = Kp[static_cast<std::size_t>(i)].ldlt().solve(Vec6(M.row(i).transpose())).transpose();
  }
  if (pinned) M.row(M.rows() - 1) = pinned->transpose();  // exactly, not through K^-1 K
  return M;
}

// The model without attractors and stiffness; takes data->mean_pose.
DmpModel ModelFrame(LearningData* data_in, const DmpParams& params) {
  const LearningData& data = *data_in;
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
  model.mean_pose = std::move(data_in->mean_pose);
  return model;
}

}  // namespace

DmpModel LearnDmp(const std::vector<Demonstration>& demos, const DmpParams& params) {
  CheckInputs(demos, params);
  const double kv = params.kv_mode == "critical" ? 2.0 * std::sqrt(params.kp) : params.kv;
  LearningData data = dmp_internal::PreprocessDemonstrations(demos, params, kv);
  DmpModel model = ModelFrame(&data, params);
  const Basis H(model, data);
  const Vec6* pinned = params.pin_goal ? &data.goal_coords : nullptr;
  const AttractorSolver solver(H, data.N, pinned != nullptr, params.ridge);
  Matrix MU =
      solver.Solve([&](int k) { return data.samples[static_cast<std::size_t>(k)].y; }, pinned);
  if (params.stiffness == "learned") {
    model.stiffness = LearnStiffness(data, H, MU, params);
    if (params.refit_attractors) {
      MU = RefitAttractors(data, H, model.stiffness, solver, pinned, kv);
    }
  } else {
    model.stiffness.assign(static_cast<std::size_t>(params.num_basis),
                           params.kp * Mat6::Identity());
  }
  for (Eigen::Index i = 0; i < MU.rows(); ++i) model.attractors.emplace_back(MU.row(i).transpose());
  for (const auto& d : demos) {
    model.demo_durations_s.push_back(d.duration_s());
    model.demo_sources.push_back(d.source);
  }
  return model;
}

}  // namespace valvesim
