#include "core/landmark_consensus.hpp"

#include <Eigen/Cholesky>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace valvesim {

LandmarkConsensus::LandmarkConsensus(int needed, double gate_d2)
    : needed_(needed), gate_d2_(gate_d2) {
  if (needed < 1 || needed > kMaxNeeded || !(gate_d2 > 0.0)) {
    std::fprintf(stderr, "valvesim: LandmarkConsensus: needed %d or gate %g out of range\n", needed,
                 gate_d2);
    std::abort();
  }
}

double LandmarkConsensus::DistanceSq(const LandmarkCandidate& a, const LandmarkCandidate& b) {
  Eigen::Vector4d d = a.landmark - b.landmark;
  d(3) = WrapAngle(d(3));
  const Eigen::Matrix4d S = a.cov + b.cov;
  const Eigen::LLT<Eigen::Matrix4d> llt(S);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return d.dot(llt.solve(d));
}

const LandmarkCandidate& LandmarkConsensus::Back(int i) const {
  return ring_[static_cast<std::size_t>((head_ - 1 - i + kMaxNeeded) % kMaxNeeded)];
}

bool LandmarkConsensus::Add(const LandmarkCandidate& candidate) {
  ring_[static_cast<std::size_t>(head_)] = candidate;
  head_ = (head_ + 1) % kMaxNeeded;
  if (count_ < needed_) ++count_;
  if (count_ < needed_) return false;
  for (int i = 0; i < needed_; ++i) {
    for (int j = i + 1; j < needed_; ++j) {
      if (DistanceSq(Back(i), Back(j)) > gate_d2_) return false;
    }
  }
  return true;
}

}  // namespace valvesim
