#pragma once
// Per-stage cost of the camera pipeline, measured only through a clock the caller injects
// (the loop's WallClock, a benchmark's steady clock). Vision never reads a clock itself, and
// nothing it computes depends on the timings.
#include <array>
#include <cstdint>
#include <functional>

namespace valvesim {

enum class VisionStage : int {
  kRender = 0,  // OSMesa draw + readback
  kNoise,       // blur + noise, colour -> grey
  kOrb,         // ORB keypoints + descriptors on the frame
  kMatching,    // descriptor matching + ratio test
  kPose,        // RANSAC homography, checks, PnP, covariance
  kValves,      // Canny + Hough valve angles
};
inline constexpr int kNumVisionStages = 6;

/// "render", "noise", "orb", "matching", "pose", "valves".
const char* VisionStageName(VisionStage stage);

/// Accumulated seconds per stage and the number of frames they cover; of those frames, how
/// many the tracking search (around the prior) answered, and how many needed the full frame.
struct VisionTimings {
  std::array<double, kNumVisionStages> seconds{};
  std::int64_t frames = 0;
  std::int64_t tracked_frames = 0;
  std::int64_t full_frame_searches = 0;
  std::int64_t region_renders = 0;  // frames drawn only where tracking reads (CameraPipeline)
  double total() const;
};

/// Returns seconds from any fixed origin (monotonic).
using SecondsClock = std::function<double()>;

/// Adds the time between consecutive laps to a VisionTimings; a no-op without a clock.
class StageTimer {
 public:
  StageTimer(const SecondsClock* clock, VisionTimings* timings);
  /// Charges the time since the previous lap (or construction) to `stage`.
  void Lap(VisionStage stage);

 private:
  const SecondsClock* clock_;
  VisionTimings* timings_;
  double last_ = 0.0;
};

}  // namespace valvesim
