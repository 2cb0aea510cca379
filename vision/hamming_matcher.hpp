#pragma once
// Nearest-neighbour matching of 256-bit binary descriptors (ORB) by Hamming distance, with
// Lowe's ratio test, either against every template descriptor (acquisition) or only against
// those whose panel position lies near a predicted one (tracking, "guided" matching).
// Deterministic: ties go to the lower template index. No allocation after Reserve/first use.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace valvesim {

using Descriptor256 = std::array<std::uint64_t, 4>;

struct DescriptorMatch {
  int query = 0;     // frame keypoint index
  int train = 0;     // template keypoint index
  int distance = 0;  // Hamming, bits
};

/// Copies ORB descriptors (CV_8U, n x 32) into packed 256-bit words.
void PackDescriptors(const cv::Mat& descriptors, std::vector<Descriptor256>* out);

class HammingMatcher {
 public:
  /// `train` descriptors and their panel positions (x_P, y_P) in m, in the same order.
  HammingMatcher(std::vector<Descriptor256> train, std::vector<Eigen::Vector2d> train_xy_P_m,
                 double grid_cell_m);

  /// Best match of each query whose distance <= max_distance and < ratio x the second best.
  void MatchAll(const std::vector<Descriptor256>& query, double ratio, int max_distance,
                std::vector<DescriptorMatch>* out) const;

  /// As MatchAll, but query i is compared only with train descriptors within radius_m of
  /// predicted_xy_P_m[i] (entries with a non-finite prediction are skipped).
  void MatchGuided(const std::vector<Descriptor256>& query,
                   const std::vector<Eigen::Vector2d>& predicted_xy_P_m, double radius_m,
                   double ratio, int max_distance, std::vector<DescriptorMatch>* out) const;

  std::size_t size() const { return train_.size(); }
  const Eigen::Vector2d& train_xy_P_m(int i) const { return xy_[static_cast<std::size_t>(i)]; }
  const std::vector<Eigen::Vector2d>& train_xy_P_m() const { return xy_; }

 private:
  std::vector<Descriptor256> train_;
  std::vector<Eigen::Vector2d> xy_;
  // Spatial grid over the train positions: cell -> [begin, end) into order_.
  double cell_m_;
  Eigen::Vector2d origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_begin_;
  std::vector<int> order_;
  std::vector<Descriptor256> grid_train_;  // train_ and xy_ in order_'s order
  std::vector<Eigen::Vector2d> grid_xy_;
};

}  // namespace valvesim
