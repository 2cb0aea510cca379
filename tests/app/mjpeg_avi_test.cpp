// The AVI container (app/mjpeg_avi.hpp): the header's counts and rate, odd chunks padded, the
// index pointing at every chunk, and a full disk an OutputError that names the file.
#include "app/mjpeg_avi.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <string>
#include <vector>

#include "avi_chunks.hpp"
#include "scenarios/output_files.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using testing::ParseAvi;
using testing::ReadFile;
using testing::TempDir;

// Not a JPEG, but framed as one: SOI, `bytes` in all (>= 3), the last byte EOI's 0xD9.
std::vector<unsigned char> FakeJpeg(std::size_t bytes, unsigned char fill) {
  std::vector<unsigned char> jpeg = {0xFF, 0xD8};
  while (jpeg.size() + 1 < bytes) jpeg.push_back(fill);
  jpeg.push_back(0xD9);
  return jpeg;
}

TEST(MjpegAviFile, HeaderIndexAndPaddingDescribeTheFramesWritten) {
  TempDir dir;
  MjpegAviFile avi(dir / "tmp", dir / "camera.avi", 64, 48, 1000.0 / 7.0);
  avi.AddFrame(FakeJpeg(5, 1));  // odd: padded
  avi.AddFrame(FakeJpeg(8, 2));
  avi.AddFrame(FakeJpeg(7, 3));
  EXPECT_EQ(avi.frames(), 3);
  avi.Finish();
  const std::string f = ReadFile(dir / "tmp");
  const auto a = ParseAvi(f);
  EXPECT_EQ(a.riff_bytes + 8, f.size());
  EXPECT_EQ(a.period_us, 7000u);
  EXPECT_EQ(a.rate, 1000u);  // 1000 / 7 Hz exactly
  EXPECT_EQ(a.scale, 7u);
  EXPECT_EQ(a.total_frames, 3u);
  EXPECT_EQ(a.length, 3u);
  EXPECT_EQ(a.width_px, 64u);
  EXPECT_EQ(a.height_px, 48u);
  EXPECT_EQ(a.stream_type, "vids");
  EXPECT_EQ(a.handler, "MJPG");
  EXPECT_EQ(a.compression, "MJPG");
  EXPECT_TRUE(a.padding_is_zero);
  ASSERT_EQ(a.chunks.size(), 3u);
  ASSERT_EQ(a.index.size(), 3u);
  const std::uint32_t sizes[] = {5, 8, 7};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(a.chunks[k].bytes, sizes[k]);
    EXPECT_EQ(a.index[k].id, "00dc");
    EXPECT_EQ(a.index[k].flags, 0x10u);  // keyframe
    EXPECT_EQ(a.index[k].bytes, sizes[k]);
    // The offset is of the chunk's header, counted from the 'movi' fourcc.
    EXPECT_EQ(a.movi_fourcc_at + a.index[k].offset + 8, a.chunks[k].data_at);
    EXPECT_EQ(static_cast<unsigned char>(f[a.chunks[k].data_at + sizes[k] - 1]), 0xD9);
  }
}

TEST(MjpegAviFile, NoFramesIsAHeaderAndAnEmptyIndex) {
  TempDir dir;
  MjpegAviFile avi(dir / "tmp", dir / "camera.avi", 640, 480, 10.0);
  avi.Finish();
  const std::string f = ReadFile(dir / "tmp");
  const auto a = ParseAvi(f);
  EXPECT_EQ(a.riff_bytes + 8, f.size());
  EXPECT_EQ(a.rate, 10u);
  EXPECT_EQ(a.scale, 1u);
  EXPECT_TRUE(a.chunks.empty());
  EXPECT_TRUE(a.index.empty());
}

TEST(MjpegAviFile, AMissingFolderIsAnOutputErrorNamingTheFile) {
  TempDir dir;
  try {
    MjpegAviFile avi(dir / "gone" / "tmp", dir / "gone" / "camera.avi", 64, 48, 10.0);
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.avi"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

// In a child process: a 64 kB file size limit stands for a full disk (both fail the write).
// The failing write throws, whether it is a frame's or the index's at the end.
TEST(MjpegAviFile, AFullDiskIsAnOutputErrorWithTheSystemsReason) {
  TempDir dir;
  for (const std::size_t frame_bytes : {std::size_t{100000}, std::size_t{2030}}) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      std::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{64 * 1024, 64 * 1024};
      ::setrlimit(RLIMIT_FSIZE, &limit);
      std::string message;
      try {
        MjpegAviFile avi(dir / "tmp", dir / "camera.avi", 640, 480, 10.0);
        // 2030-byte frames: all 32 fit (65440 bytes), their index does not.
        for (int k = 0; k < 32; ++k) avi.AddFrame(FakeJpeg(frame_bytes, 7));
        avi.Finish();
      } catch (const OutputError& e) {
        message = e.what();
      }
      const bool ok = message.find("cannot write ") != std::string::npos &&
                      message.find("camera.avi: File too large") != std::string::npos;
      if (!ok) std::fprintf(stderr, "message: %s\n", message.c_str());
      ::_exit(ok ? 0 : 1);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << frame_bytes << " bytes a frame";
  }
}

}  // namespace
}  // namespace valvesim
