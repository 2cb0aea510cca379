#include "vision/hamming_matcher.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace valvesim {
namespace {

constexpr int kNone = std::numeric_limits<int>::max();

inline int Hamming(const Descriptor256& a, const Descriptor256& b) {
  return std::popcount(a[0] ^ b[0]) + std::popcount(a[1] ^ b[1]) + std::popcount(a[2] ^ b[2]) +
         std::popcount(a[3] ^ b[3]);
}

// Best and second best over a set of train indices, whatever the order they are offered in:
// best = the smallest distance (ties to the lower index), second = the next one (equal to best
// when two candidates share it).
struct Best2 {
  int best = kNone;
  int second = kNone;
  int index = -1;
  void Offer(int d, int i) {
    if (d < best || (d == best && i < index)) {
      second = best;
      best = d;
      index = i;
    } else if (d < second) {
      second = d;
    }
  }
};

bool Accept(const Best2& b, double ratio, int max_distance) {
  if (b.index < 0 || b.best > max_distance) return false;
  // No second candidate (guided search, sparse area): only a clearly close match passes.
  if (b.second == kNone) return b.best <= max_distance / 2;
  return b.best < ratio * b.second;
}

// The matching loops are built twice (with and without the POPCNT instruction) and chosen at
// load time, with Hamming inlined into each; the bit counts are the same either way.
__attribute__((target_clones("popcnt", "default"))) void MatchAllLoop(
    const std::vector<Descriptor256>& query, const std::vector<Descriptor256>& train, double ratio,
    int max_distance, std::vector<DescriptorMatch>* out) {
  out->clear();
  for (std::size_t q = 0; q < query.size(); ++q) {
    Best2 b;
    for (std::size_t t = 0; t < train.size(); ++t) {
      b.Offer(Hamming(query[q], train[t]), static_cast<int>(t));
    }
    if (Accept(b, ratio, max_distance)) out->push_back({static_cast<int>(q), b.index, b.best});
  }
}

// Candidates [begin, end) of the grid-ordered train set, those farther than r2 from p scored
// kNone without a branch (the in/out test is a coin toss the predictor cannot learn); an
// offer of kNone never changes b.
__attribute__((target_clones("popcnt", "default"))) void OfferRange(
    const Descriptor256& q, const Eigen::Vector2d& p, double r2, const Descriptor256* train,
    const Eigen::Vector2d* xy, const int* index, int begin, int end, Best2* b) {
  for (int k = begin; k < end; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const int d = Hamming(q, train[i]);
    const int scored = (xy[i] - p).squaredNorm() > r2 ? kNone : d;
    if (scored <= b->second) b->Offer(scored, index[i]);
  }
}

}  // namespace

void PackDescriptors(const cv::Mat& d, std::vector<Descriptor256>* out) {
  out->resize(static_cast<std::size_t>(d.rows));
  if (d.rows == 0) return;
  CV_Assert(d.type() == CV_8U && d.cols == 32);
  for (int r = 0; r < d.rows; ++r)
    std::memcpy((*out)[static_cast<std::size_t>(r)].data(), d.ptr(r), 32);
}

HammingMatcher::HammingMatcher(std::vector<Descriptor256> train,
                               std::vector<Eigen::Vector2d> train_xy_P_m, double grid_cell_m)
    : train_(std::move(train)), xy_(std::move(train_xy_P_m)), cell_m_(grid_cell_m) {
  CV_Assert(train_.size() == xy_.size() && cell_m_ > 0.0);
  Eigen::Vector2d lo(0, 0), hi(0, 0);
  if (!xy_.empty()) {
    lo = hi = xy_.front();
    for (const auto& p : xy_) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  origin_ = lo;
  nx_ = static_cast<int>((hi.x() - lo.x()) / cell_m_) + 1;
  ny_ = static_cast<int>((hi.y() - lo.y()) / cell_m_) + 1;
  // Counting sort of the train indices by cell (row-major): stable, so each cell lists its
  // indices in order, and the cells of one grid row are contiguous.
  std::vector<int> cell_of(xy_.size());
  cell_begin_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
  for (std::size_t i = 0; i < xy_.size(); ++i) {
    const int cx = static_cast<int>((xy_[i].x() - origin_.x()) / cell_m_);
    const int cy = static_cast<int>((xy_[i].y() - origin_.y()) / cell_m_);
    cell_of[i] = cy * nx_ + cx;
    ++cell_begin_[static_cast<std::size_t>(cell_of[i] + 1)];
  }
  for (std::size_t c = 1; c < cell_begin_.size(); ++c) cell_begin_[c] += cell_begin_[c - 1];
  order_.resize(xy_.size());
  std::vector<int> fill(cell_begin_.begin(), cell_begin_.end() - 1);
  for (std::size_t i = 0; i < xy_.size(); ++i) {
    order_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] =
        static_cast<int>(i);
  }
  // Copies in grid order, for contiguous scans in MatchGuided.
  grid_train_.resize(order_.size());
  grid_xy_.resize(order_.size());
  for (std::size_t k = 0; k < order_.size(); ++k) {
    grid_train_[k] = train_[static_cast<std::size_t>(order_[k])];
    grid_xy_[k] = xy_[static_cast<std::size_t>(order_[k])];
  }
}

void HammingMatcher::MatchAll(const std::vector<Descriptor256>& query, double ratio,
                              int max_distance, std::vector<DescriptorMatch>* out) const {
  MatchAllLoop(query, train_, ratio, max_distance, out);
}

void HammingMatcher::MatchGuided(const std::vector<Descriptor256>& query,
                                 const std::vector<Eigen::Vector2d>& predicted, double radius_m,
                                 double ratio, int max_distance,
                                 std::vector<DescriptorMatch>* out) const {
  out->clear();
  const double r2 = radius_m * radius_m;
  const int reach = static_cast<int>(std::ceil(radius_m / cell_m_));
  for (std::size_t q = 0; q < query.size(); ++q) {
    const Eigen::Vector2d& p = predicted[q];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    const double fx = (p.x() - origin_.x()) / cell_m_;
    const double fy = (p.y() - origin_.y()) / cell_m_;
    if (fx < -reach - 1 || fy < -reach - 1 || fx > nx_ + reach || fy > ny_ + reach) continue;
    const int cx = static_cast<int>(std::floor(fx));
    const int cy = static_cast<int>(std::floor(fy));
    const int x0 = std::max(0, cx - reach);
    const int x1 = std::min(nx_ - 1, cx + reach);
    if (x0 > x1) continue;
    Best2 b;
    for (int y = std::max(0, cy - reach); y <= std::min(ny_ - 1, cy + reach); ++y) {
      const auto row = static_cast<std::size_t>(y * nx_);
      OfferRange(query[q], p, r2, grid_train_.data(), grid_xy_.data(), order_.data(),
                 cell_begin_[row + static_cast<std::size_t>(x0)],
                 cell_begin_[row + static_cast<std::size_t>(x1) + 1], &b);
    }
    if (Accept(b, ratio, max_distance)) out->push_back({static_cast<int>(q), b.index, b.best});
  }
}

}  // namespace valvesim
