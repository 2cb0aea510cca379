#pragma once
// A demonstration: the pose of the end-effector E relative to the valve frame V (core/frames.hpp)
// sampled along one teleoperated approach, as recorded by the pilot or brought by a user (file
// format: docs/demonstration_format.md, reader/writer in scenarios/demonstration_io.hpp).
//
//   t_s[k]          sample time, s, strictly increasing (any origin)
//   p_VE_V_m[k]     position of E's origin in V, expressed in V, m
//   rpy_VE_rad[k]   roll, pitch, yaw of R_VE (R = Rz(yaw) Ry(pitch) Rx(roll)), rad; unwrapped
//                   along the demonstration (consecutive samples differ by less than pi per
//                   angle), so a yaw crossing +-pi reads 3.1, 3.2, ... rather than 3.1, -3.08
//
// The three vectors have the same size, at least 2. Learning (core/dmp.hpp) re-unwraps the
// angles anyway (UnwrapDemonstration), so wrapped input is accepted there too.
#include <cmath>
#include <string>
#include <vector>

#include "core/frames.hpp"
#include "core/serialize.hpp"

namespace valvesim {

struct Demonstration {
  std::vector<double> t_s;
  std::vector<Vec3> p_VE_V_m;
  std::vector<Vec3> rpy_VE_rad;
  std::string source;  // where it came from (a file path, "pilot 3", ...); metadata only

  std::size_t size() const { return t_s.size(); }
  double duration_s() const { return t_s.empty() ? 0.0 : t_s.back() - t_s.front(); }
};

/// Describes the first violated invariant of `d` (sizes equal, >= 2 samples, finite values,
/// strictly increasing time), or returns "" when `d` is well formed. Never throws.
inline std::string DemonstrationProblem(const Demonstration& d) {
  const std::size_t n = d.t_s.size();
  if (d.p_VE_V_m.size() != n || d.rpy_VE_rad.size() != n) {
    return "t_s, p_VE_V_m and rpy_VE_rad must have the same size, got " + std::to_string(n) + ", " +
           std::to_string(d.p_VE_V_m.size()) + ", " + std::to_string(d.rpy_VE_rad.size());
  }
  if (n < 2) return "needs at least 2 samples, got " + std::to_string(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(d.t_s[k]) || !d.p_VE_V_m[k].allFinite() || !d.rpy_VE_rad[k].allFinite()) {
      return "sample " + std::to_string(k) + " is not finite";
    }
    if (k > 0 && !(d.t_s[k] > d.t_s[k - 1])) {
      return "time must increase strictly: sample " + std::to_string(k) + " has t_s " +
             std::to_string(d.t_s[k]) + " after " + std::to_string(d.t_s[k - 1]);
    }
  }
  return "";
}

/// Makes every angle of `d` the representative closest to the previous sample's (UnwrapNear),
/// so the angles are continuous along the demonstration. Idempotent on unwrapped input.
inline void UnwrapDemonstration(Demonstration* d) {
  for (std::size_t k = 1; k < d->rpy_VE_rad.size(); ++k) {
    for (int a = 0; a < 3; ++a) {
      d->rpy_VE_rad[k][a] = UnwrapNear(d->rpy_VE_rad[k][a], d->rpy_VE_rad[k - 1][a]);
    }
  }
}

/// Where a run's demonstrations come from (scenario section "demonstrations"): the listed CSV
/// files, or, when the list is empty, `pilot_count` recordings by the simulated pilot.
struct DemonstrationSetParams {
  std::vector<std::string> files;  // demonstration CSV files, relative to the scenario file
  int pilot_count = 5;             // demonstrations the pilot records when `files` is empty

  template <class A>
  void Serialize(A* a) {
    a->Visit("files", &files,
             {.doc = "demonstration CSV files (docs/demonstration_format.md), relative to the "
                     "scenario file; empty: record pilot_count with the pilot",
              .is_path = true,
              .max_items = 100});
    // 50 recordings: each is a whole simulated episode of up to pilot.timeout_s.
    a->Visit("pilot_count", &pilot_count,
             {.doc = "demonstrations the pilot records when files is empty", .min = 0, .max = 50});
  }
};

}  // namespace valvesim
