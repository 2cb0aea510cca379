#include "app/camera_video.hpp"

#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "scenarios/output_files.hpp"

namespace valvesim {
namespace {

// JPEG quality in [1, 100], set explicitly so that a change of OpenCV's default cannot change
// the bytes: ~43 kB for a 640 x 480 frame of the scene with its image noise.
constexpr int kJpegQuality = 75;

[[noreturn]] void InternalError(const std::string& what) {
  std::fprintf(stderr, "valvesim: internal error: %s\n", what.c_str());
  std::abort();
}

}  // namespace

CameraVideo::CameraVideo(std::filesystem::path destination, cv::Size frame_size_px, double rate_hz)
    : destination_(std::move(destination)),
      temporary_(TemporaryPathFor(destination_)),
      frame_size_px_(frame_size_px) {
  CheckOutputFile(destination_, "the video");
  file_.emplace(temporary_, destination_, frame_size_px_.width, frame_size_px_.height, rate_hz);
}

CameraVideo::~CameraVideo() {
  if (committed_) return;
  file_.reset();
  std::error_code ec;
  std::filesystem::remove(temporary_, ec);
}

void CameraVideo::Write(const cv::Mat& frame_bgr) {
  if (frame_bgr.size() != frame_size_px_ || frame_bgr.type() != CV_8UC3) {
    InternalError("a " + std::to_string(frame_bgr.cols) + "x" + std::to_string(frame_bgr.rows) +
                  " video frame of type " + std::to_string(frame_bgr.type()) + ", not " +
                  std::to_string(frame_size_px_.width) + "x" +
                  std::to_string(frame_size_px_.height) + " BGR");
  }
  if (!cv::imencode(".jpg", frame_bgr, jpeg_, {cv::IMWRITE_JPEG_QUALITY, kJpegQuality})) {
    InternalError("OpenCV could not encode a video frame as JPEG");
  }
  file_->AddFrame(jpeg_);
  ++frames_;
}

void CameraVideo::Commit() {
  file_->Finish();
  // What was written must read back whole, as a player would open it (a video of no frames,
  // the camera occluded throughout, is a header and an empty index, which no reader opens).
  cv::VideoCapture check(temporary_.string(), cv::CAP_OPENCV_MJPEG);
  const double frames_read = check.isOpened() ? check.get(cv::CAP_PROP_FRAME_COUNT) : -1.0;
  check.release();
  if (frames_ > 0 && frames_read != static_cast<double>(frames_)) {
    throw OutputError("cannot write " + destination_.string() + ": it reads back with " +
                      std::to_string(static_cast<long long>(frames_read)) + " of " +
                      std::to_string(frames_) +
                      " frames (is the disk full? free space on that file system or write "
                      "elsewhere)");
  }
  std::error_code ec;
  std::filesystem::rename(temporary_, destination_, ec);
  if (ec) throw OutputError("cannot write " + destination_.string() + ": " + ec.message());
  committed_ = true;
}

}  // namespace valvesim
