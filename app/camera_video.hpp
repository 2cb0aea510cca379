#pragma once
// camera.avi (output.video): the run's camera frames as an MJPEG AVI (app/mjpeg_avi.hpp), each
// frame a JPEG of quality 75 from cv::imencode, so the same frames give the same bytes. Like
// every output it appears whole or not at all: the frames go to a hidden temporary beside the
// destination (scenarios/output_files.hpp) that Commit() completes, reads back, and renames
// into place; one never committed is removed.
#include <cstdint>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

#include "app/mjpeg_avi.hpp"

namespace valvesim {

class CameraVideo {
 public:
  /// frame_size_px: width x height of every frame; rate_hz: the playback rate (the camera's,
  /// so the video plays in simulated real time). Throws OutputError when the temporary
  /// cannot be created.
  CameraVideo(std::filesystem::path destination, cv::Size frame_size_px, double rate_hz);
  ~CameraVideo();
  CameraVideo(const CameraVideo&) = delete;
  CameraVideo& operator=(const CameraVideo&) = delete;

  /// Appends one BGR 8-bit frame of frame_size_px (checked: aborts otherwise). Throws
  /// OutputError when the write fails (a full disk) or the video would pass 2 GiB.
  void Write(const cv::Mat& frame_bgr);
  std::int64_t frames() const { return frames_; }

  /// Completes the file and makes it visible at the destination. Throws OutputError when it
  /// cannot be written, synced or renamed, or does not read back with every frame.
  void Commit();

 private:
  std::filesystem::path destination_;
  std::filesystem::path temporary_;
  cv::Size frame_size_px_;
  std::optional<MjpegAviFile> file_;
  std::vector<unsigned char> jpeg_;  // the last frame encoded, its capacity reused
  std::int64_t frames_ = 0;
  bool committed_ = false;
};

}  // namespace valvesim
