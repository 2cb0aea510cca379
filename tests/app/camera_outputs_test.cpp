// The run's camera outputs (app/camera_outputs.hpp, app/camera_video.hpp): camera.avi read back
// with OpenCV's own MJPEG reader and with FFmpeg's, every frame a whole JPEG that decodes without
// a warning, the saved frames named by their time and drawn like the video's, the same bytes for
// the same seed, and a video never committed leaving nothing.
#include "app/camera_outputs.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "app/commands.hpp"
#include "avi_chunks.hpp"
#include "scenarios/output_files.hpp"
#include "scenarios/scenario_io.hpp"
#include "synthetic_demos.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using testing::ReadFile;
using testing::TempDir;

// Three seconds of the rendered loop (10 Hz camera) with the video and every 10th frame saved,
// run twice with the same seed.
class CameraOutputsRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    const auto scenario = testing::WriteScenarioWithSyntheticDemos(
        dir_->path(), "video.json",
        R"({"name": "video", "seed": 5, "sim": {"duration_s": 3.0},
            "output": {"video": true, "save_frames_every": 10, "trajectory_csv": false}})",
        2, testing::SourceDir());
    for (const char* out : {"a", "b"}) {
      RunOptions run;
      run.scenario = scenario;
      run.out_dir = *dir_ / out;
      run.progress = false;
      std::ostringstream sink;
      RunCommand(run, sink);
    }
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::filesystem::path Out(const char* name) { return *dir_ / "a" / name; }

  static std::unique_ptr<TempDir> dir_;
};
std::unique_ptr<TempDir> CameraOutputsRun::dir_;

TEST_F(CameraOutputsRun, TheVideoHoldsEveryCameraFrameAtTheCameraRate) {
  const Json timing = Json::parse(ReadFile(Out("timing.json")));
  const double camera_frames = timing.at("vision_stages").at("frames").get<double>();
  EXPECT_EQ(camera_frames, 31.0);  // ticks at 0, 0.1, ..., 3.0 s (the final state too)
  cv::VideoCapture video(Out("camera.avi").string(), cv::CAP_OPENCV_MJPEG);
  ASSERT_TRUE(video.isOpened());
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_COUNT), camera_frames);
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_WIDTH), 640.0);
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_HEIGHT), 480.0);
  EXPECT_NEAR(video.get(cv::CAP_PROP_FPS), 10.0, 1e-9);
  int decoded = 0;
  cv::Mat previous_band;
  for (cv::Mat frame; video.read(frame); ++decoded) {
    ASSERT_EQ(frame.size(), cv::Size(640, 480));
    cv::Scalar mean, stddev;
    cv::meanStdDev(frame, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0) << "frame " << decoded << " is blank";
    // The stamp in the bottom-left corner changes with the time from one frame to the next.
    const cv::Mat band = frame(cv::Rect(0, 450, 200, 30)).clone();
    if (!previous_band.empty()) {
      EXPECT_GT(cv::norm(band, previous_band, cv::NORM_L1), 0.0);
    }
    previous_band = band;
  }
  EXPECT_EQ(decoded, 31);
}

// Each '00dc' chunk is one whole JPEG (SOI ... EOI) of the camera's size; libjpeg decodes every
// one, through cv::imdecode and through both readers, without a word on stderr (a truncated
// frame prints "Corrupt JPEG data: premature end of data segment").
TEST_F(CameraOutputsRun, EveryFrameIsAWholeJpegThatDecodesWithoutWarnings) {
  const std::string file = ReadFile(Out("camera.avi"));
  const auto avi = testing::ParseAvi(file);
  EXPECT_EQ(avi.riff_bytes + 8, file.size());
  EXPECT_EQ(avi.total_frames, 31u);
  EXPECT_EQ(avi.rate, 10u);
  EXPECT_EQ(avi.scale, 1u);
  ASSERT_EQ(avi.chunks.size(), 31u);
  ASSERT_EQ(avi.index.size(), 31u);
  ::testing::internal::CaptureStderr();
  for (std::size_t k = 0; k < avi.chunks.size(); ++k) {
    const auto* data = reinterpret_cast<const unsigned char*>(file.data()) + avi.chunks[k].data_at;
    const std::size_t bytes = avi.chunks[k].bytes;
    ASSERT_GT(bytes, 4u);
    EXPECT_EQ(avi.index[k].bytes, bytes);
    EXPECT_EQ(data[0], 0xFF);
    EXPECT_EQ(data[1], 0xD8);
    EXPECT_EQ(data[bytes - 2], 0xFF) << "frame " << k;
    EXPECT_EQ(data[bytes - 1], 0xD9) << "frame " << k;
    const cv::Mat frame =
        cv::imdecode(cv::Mat(1, static_cast<int>(bytes), CV_8U, const_cast<unsigned char*>(data)),
                     cv::IMREAD_COLOR);
    EXPECT_EQ(frame.size(), cv::Size(640, 480)) << "frame " << k;
  }
  int read = 0;
  for (const int backend : {cv::CAP_OPENCV_MJPEG, cv::CAP_FFMPEG}) {
    cv::VideoCapture video(Out("camera.avi").string(), backend);
    for (cv::Mat frame; video.read(frame);) ++read;
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_TRUE(read == 31 || read == 62) << read;  // FFmpeg's reader is optional in OpenCV
}

// A player's reader (OpenCV's FFmpeg backend, when OpenCV has it) sees what OpenCV's own does,
// but for its own JPEG decoder and colour conversion (2.4 to 2.7 grey levels on average).
TEST_F(CameraOutputsRun, FfmpegReadsTheSameFramesCountSizeAndRate) {
  cv::VideoCapture video(Out("camera.avi").string(), cv::CAP_FFMPEG);
  if (!video.isOpened()) GTEST_SKIP() << "this OpenCV has no FFmpeg backend";
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_COUNT), 31.0);
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_WIDTH), 640.0);
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_HEIGHT), 480.0);
  EXPECT_NEAR(video.get(cv::CAP_PROP_FPS), 10.0, 1e-9);
  cv::VideoCapture own(Out("camera.avi").string(), cv::CAP_OPENCV_MJPEG);
  int frames = 0;
  for (cv::Mat a, b; video.read(a) && own.read(b); ++frames) {
    ASSERT_EQ(a.size(), b.size());
    EXPECT_LT(cv::norm(a, b, cv::NORM_L1) / static_cast<double>(a.total() * 3), 4.0)
        << "frame " << frames;
  }
  EXPECT_EQ(frames, 31);
}

TEST_F(CameraOutputsRun, SavedFramesAreNamedByTheirTimeAndDrawnAsInTheVideo) {
  for (const char* name : {"frame_000000_t0.000s.png", "frame_000010_t1.000s.png",
                           "frame_000020_t2.000s.png", "frame_000030_t3.000s.png"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(Out("frames") / name)) << name;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(Out("frames")),
                          std::filesystem::directory_iterator()),
            4);
  // Video frame 20 is saved frame 20 but for the JPEG's loss (quality 75, chroma at half
  // resolution: 4 grey levels on average, the image noise the most of it).
  const cv::Mat saved = cv::imread((Out("frames") / "frame_000020_t2.000s.png").string());
  cv::VideoCapture video(Out("camera.avi").string(), cv::CAP_OPENCV_MJPEG);
  cv::Mat frame;
  for (int k = 0; k <= 20; ++k) ASSERT_TRUE(video.read(frame));
  ASSERT_EQ(frame.size(), saved.size());
  EXPECT_LT(cv::norm(frame, saved, cv::NORM_L1) / static_cast<double>(saved.total() * 3), 5.0);
}

TEST_F(CameraOutputsRun, TheSameSeedWritesTheSameVideoBytes) {
  const std::string a = ReadFile(*dir_ / "a" / "camera.avi");
  EXPECT_GT(a.size(), 30u * 10000u);
  EXPECT_EQ(a, ReadFile(*dir_ / "b" / "camera.avi"));
  EXPECT_EQ(ReadFile(*dir_ / "a" / "frames" / "frame_000010_t1.001s.png"),
            ReadFile(*dir_ / "b" / "frames" / "frame_000010_t1.001s.png"));
}

TEST(CameraVideo, AVideoNeverCommittedLeavesNothing) {
  TempDir dir;
  const cv::Mat grey(48, 64, CV_8UC3, cv::Scalar(90, 120, 150));
  {
    CameraVideo video(dir / "camera.avi", grey.size(), 10.0);
    video.Write(grey);
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  CameraVideo video(dir / "camera.avi", grey.size(), 10.0);
  video.Write(grey);
  video.Write(grey);
  EXPECT_FALSE(std::filesystem::exists(dir / "camera.avi"));  // until committed
  video.Commit();
  cv::VideoCapture back((dir / "camera.avi").string(), cv::CAP_OPENCV_MJPEG);
  EXPECT_EQ(back.get(cv::CAP_PROP_FRAME_COUNT), 2.0);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
}

TEST(CameraVideo, AFolderInItsPlaceIsAnOutputError) {
  TempDir dir;
  std::filesystem::create_directories(dir / "camera.avi");
  try {
    CameraVideo video(dir / "camera.avi", cv::Size(64, 48), 10.0);
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.avi"), std::string::npos) << e.what();
  }
}

TEST(CameraOutputs, SavedFrameNamesSortByIndexAndShowTheTime) {
  EXPECT_EQ(SavedFrameName(20, 2.001), "frame_000020_t2.001s.png");
  EXPECT_EQ(SavedFrameName(1234, 123.4), "frame_001234_t123.400s.png");
  EXPECT_STREQ(PhaseLabel(nullptr, false), "start");
  EXPECT_STREQ(PhaseLabel(nullptr, true), "passive");
}

}  // namespace
}  // namespace valvesim
