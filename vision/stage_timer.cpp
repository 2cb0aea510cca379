#include "vision/stage_timer.hpp"

namespace valvesim {

const char* VisionStageName(VisionStage stage) {
  switch (stage) {
    case VisionStage::kRender:
      return "render";
    case VisionStage::kNoise:
      return "noise";
    case VisionStage::kOrb:
      return "orb";
    case VisionStage::kMatching:
      return "matching";
    case VisionStage::kPose:
      return "pose";
    case VisionStage::kValves:
      return "valves";
  }
  return "?";
}

double VisionTimings::total() const {
  double t = 0.0;
  for (double s : seconds) t += s;
  return t;
}

StageTimer::StageTimer(const SecondsClock* clock, VisionTimings* timings)
    : clock_(clock && *clock ? clock : nullptr), timings_(timings) {
  if (clock_) last_ = (*clock_)();
}

void StageTimer::Lap(VisionStage stage) {
  if (!clock_ || !timings_) return;
  const double now = (*clock_)();
  timings_->seconds[static_cast<std::size_t>(stage)] += now - last_;
  last_ = now;
}

}  // namespace valvesim
