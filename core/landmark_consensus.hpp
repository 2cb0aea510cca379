#pragma once
// Whether the last few panel detections agree on where the panel is in W (docs/architecture.md,
// "Navigation"). The navigator adds the panel landmark to the filter only once several
// detections in a row agree (a single outlier must not become the map: a first sighting 0.47 m
// off once made the filter reject every later, correct, detection), and re-initialises the
// landmark from detections that the filter keeps rejecting while they agree with one another
// (then the map, not the detections, is wrong).
//
// A candidate is the landmark (p_WP_W [m], heading of z_P [rad]) one detection implies, with the
// covariance of the detection's own error mapped into W (the vehicle's position error is common
// to detections a fraction of a second apart, so it is left out of their comparison). Two
// candidates agree when the squared Mahalanobis distance of their difference under the sum of
// their covariances is within a chi-square gate. Fixed capacity, no allocation.
#include <array>

#include "core/frames.hpp"

namespace valvesim {

struct LandmarkCandidate {
  Eigen::Vector4d landmark = Eigen::Vector4d::Zero();  // p_WP_W (m), heading_rad
  Eigen::Matrix4d cov = Eigen::Matrix4d::Identity();
};

class LandmarkConsensus {
 public:
  static constexpr int kMaxNeeded = 16;

  /// needed in [1, kMaxNeeded] candidates in a row must agree pairwise under gate_d2 (> 0).
  /// Aborts on arguments out of range (the scenario loader bounds them).
  LandmarkConsensus(int needed, double gate_d2);

  /// Forgets every candidate.
  void Clear() { count_ = 0; }
  /// Adds a candidate; true when the last `needed` candidates (this one included) agree.
  bool Add(const LandmarkCandidate& candidate);
  int size() const { return count_; }

  /// Squared Mahalanobis distance between two candidates (heading difference wrapped).
  static double DistanceSq(const LandmarkCandidate& a, const LandmarkCandidate& b);

 private:
  const LandmarkCandidate& Back(int i) const;  // i = 0: the latest

  int needed_;
  double gate_d2_;
  std::array<LandmarkCandidate, kMaxNeeded> ring_{};
  int head_ = 0;   // where the next candidate goes
  int count_ = 0;  // valid candidates, at most needed_
};

}  // namespace valvesim
