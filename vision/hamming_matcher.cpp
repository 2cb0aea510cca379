#include "vision/hamming_matcher.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace valvesim {
namespace {

// Built twice (with and without the POPCNT instruction) and chosen at load time: the result
// is the same bit count either way.
__attribute__((target_clones("popcnt", "default"))) int Hamming(const Descriptor256& a,
                                                                 const Descriptor256& b) {
  return std::popcount(a[0] ^ b[0]) + std::popcount(a[1] ^ b[1]) + std::popcount(a[2] ^ b[2]) +
         std::popcount(a[3] ^ b[3]);
}

// Best and second best over a range of train indices.
struct Best2 {
  int best = std::numeric_limits<int>::max();
  int second = std::numeric_limits<int>::max();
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
  if (b.second == std::numeric_limits<int>::max()) return b.best <= max_distance / 2;
  return b.best < ratio * b.second;
}

}  // namespace

void PackDescriptors(const cv::Mat& d, std::vector<Descriptor256>* out) {
  out->resize(static_cast<std::size_t>(d.rows));
  if (d.rows == 0) return;
  CV_Assert(d.type() == CV_8U && d.cols == 32);
  for (int r = 0; r < d.rows; ++r) std::memcpy((*out)[static_cast<std::size_t>(r)].data(), d.ptr(r), 32);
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
  // Counting sort of the train indices by cell: stable, so each cell lists indices in order.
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
    order_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] = static_cast<int>(i);
  }
}

void HammingMatcher::MatchAll(const std::vector<Descriptor256>& query, double ratio,
                              int max_distance, std::vector<DescriptorMatch>* out) const {
  out->clear();
  for (std::size_t q = 0; q < query.size(); ++q) {
    Best2 b;
    for (std::size_t t = 0; t < train_.size(); ++t) b.Offer(Hamming(query[q], train_[t]), static_cast<int>(t));
    if (Accept(b, ratio, max_distance)) out->push_back({static_cast<int>(q), b.index, b.best});
  }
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
    Best2 b;
    for (int y = std::max(0, cy - reach); y <= std::min(ny_ - 1, cy + reach); ++y) {
      for (int x = std::max(0, cx - reach); x <= std::min(nx_ - 1, cx + reach); ++x) {
        const auto c = static_cast<std::size_t>(y * nx_ + x);
        for (int k = cell_begin_[c]; k < cell_begin_[c + 1]; ++k) {
          const int t = order_[static_cast<std::size_t>(k)];
          if ((xy_[static_cast<std::size_t>(t)] - p).squaredNorm() > r2) continue;
          b.Offer(Hamming(query[q], train_[static_cast<std::size_t>(t)]), t);
        }
      }
    }
    if (Accept(b, ratio, max_distance)) out->push_back({static_cast<int>(q), b.index, b.best});
  }
}

}  // namespace valvesim
