#include "app/camera_video.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scenarios/output_files.hpp"

namespace valvesim {
namespace {

// OpenCV's MJPEG quality in [1, 100], set explicitly so that a change of OpenCV's default
// cannot change the bytes: ~90 kB for a 640 x 480 frame of the scene with its image noise.
constexpr int kJpegQuality = 75;

void Sync(const std::filesystem::path& file, const std::filesystem::path& destination) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  int error_number = fd < 0 ? errno : 0;
  if (fd >= 0 && ::fsync(fd) != 0) error_number = errno;
  if (fd >= 0) ::close(fd);
  if (error_number != 0) {
    throw OutputError("cannot write " + destination.string() + ": " + DescribeErrno(error_number));
  }
}

}  // namespace

CameraVideo::CameraVideo(std::filesystem::path destination, cv::Size frame_size_px, double rate_hz)
    : destination_(std::move(destination)),
      // OpenCV's MJPEG writer wants the ".avi" extension: ".camera.avi.tmp<pid>.avi".
      temporary_(TemporaryPathFor(destination_).string() + ".avi"),
      frame_size_px_(frame_size_px) {
  CheckOutputFile(destination_, "the video");
  writer_.open(temporary_.string(), cv::CAP_OPENCV_MJPEG,
               cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), rate_hz, frame_size_px_);
  // The quality is a property of the open writer (OpenCV 4.6 ignores it among open's params).
  if (!writer_.isOpened() || !writer_.set(cv::VIDEOWRITER_PROP_QUALITY, kJpegQuality)) {
    throw OutputError("cannot write " + destination_.string() + " (creating its temporary " +
                      temporary_.filename().string() + " with OpenCV's MJPEG writer)");
  }
}

CameraVideo::~CameraVideo() {
  if (committed_) return;
  writer_.release();
  std::error_code ec;
  std::filesystem::remove(temporary_, ec);
}

void CameraVideo::Write(const cv::Mat& frame_bgr) {
  if (frame_bgr.size() != frame_size_px_ || frame_bgr.type() != CV_8UC3) {
    std::fprintf(stderr,
                 "valvesim: internal error: a %dx%d video frame of type %d, not %dx%d BGR\n",
                 frame_bgr.cols, frame_bgr.rows, frame_bgr.type(), frame_size_px_.width,
                 frame_size_px_.height);
    std::abort();
  }
  writer_.write(frame_bgr);
  ++frames_;
}

void CameraVideo::Commit() {
  writer_.release();
  // OpenCV's writer reports no I/O error: what it wrote must read back whole (a video of no
  // frames, the camera occluded throughout, is a header only).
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
  Sync(temporary_, destination_);
  std::error_code ec;
  std::filesystem::rename(temporary_, destination_, ec);
  if (ec) throw OutputError("cannot write " + destination_.string() + ": " + ec.message());
  committed_ = true;
}

}  // namespace valvesim
