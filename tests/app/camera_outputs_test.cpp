// The run's camera outputs (app/camera_outputs.hpp, app/camera_video.hpp): camera.avi read back
// with OpenCV's own MJPEG reader, the saved frames named by their time and drawn like the
// video's, the same bytes for the same seed, and a video never committed leaving nothing.
#include "app/camera_outputs.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "app/commands.hpp"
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
  EXPECT_EQ(camera_frames, 30.0);  // ticks at 0.001, 0.101, ..., 2.901 s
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
  EXPECT_EQ(decoded, 30);
}

TEST_F(CameraOutputsRun, SavedFramesAreNamedByTheirTimeAndDrawnAsInTheVideo) {
  for (const char* name :
       {"frame_000000_t0.001s.png", "frame_000010_t1.001s.png", "frame_000020_t2.001s.png"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(Out("frames") / name)) << name;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(Out("frames")),
                          std::filesystem::directory_iterator()),
            3);
  // Video frame 20 is saved frame 20 but for the JPEG's loss.
  const cv::Mat saved = cv::imread((Out("frames") / "frame_000020_t2.001s.png").string());
  cv::VideoCapture video(Out("camera.avi").string(), cv::CAP_OPENCV_MJPEG);
  cv::Mat frame;
  for (int k = 0; k <= 20; ++k) ASSERT_TRUE(video.read(frame));
  ASSERT_EQ(frame.size(), saved.size());
  EXPECT_LT(cv::norm(frame, saved, cv::NORM_L1) / static_cast<double>(saved.total() * 3), 3.0);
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
