#pragma once
// camera.avi (output.video): the run's camera frames as an MJPEG AVI, written with OpenCV's own
// encoder and container (cv::CAP_OPENCV_MJPEG: no FFmpeg or GStreamer, the same bytes for the
// same frames). Like every output it appears whole or not at all: the frames go to a hidden
// temporary beside the destination (scenarios/output_files.hpp, with ".avi" appended, which
// OpenCV's writer needs) that Commit() closes, reads back, syncs and renames into place; one
// never committed is removed. OpenCV 4.6's encoder drops the last word of a frame whose entropy
// code ends on a 32-bit boundary (about one frame in 32; fixed in OpenCV 4.9): decoders warn
// and that frame's bottom-right corner is off.
#include <cstdint>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <opencv2/videoio.hpp>

namespace valvesim {

class CameraVideo {
 public:
  /// frame_size_px: width x height of every frame; rate_hz: the playback rate (the camera's,
  /// so the video plays in simulated real time). Throws OutputError when the temporary
  /// cannot be opened.
  CameraVideo(std::filesystem::path destination, cv::Size frame_size_px, double rate_hz);
  ~CameraVideo();
  CameraVideo(const CameraVideo&) = delete;
  CameraVideo& operator=(const CameraVideo&) = delete;

  /// Appends one BGR 8-bit frame of frame_size_px (checked: aborts otherwise).
  void Write(const cv::Mat& frame_bgr);
  std::int64_t frames() const { return frames_; }

  /// Closes the container and makes it visible at the destination. Throws OutputError when
  /// what was written does not read back with every frame (a full disk) or cannot be synced
  /// or renamed.
  void Commit();

 private:
  std::filesystem::path destination_;
  std::filesystem::path temporary_;
  cv::Size frame_size_px_;
  cv::VideoWriter writer_;
  std::int64_t frames_ = 0;
  bool committed_ = false;
};

}  // namespace valvesim
