// Atomic output files and the errors of writing them (scenarios/output_files.hpp).
#include "scenarios/output_files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string OutputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const OutputError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputFiles, WritesWholeAndLeavesNoTemporary) {
  testing::TempDir dir;
  WriteFileAtomically(dir / "a.txt", "first");
  WriteFileAtomically(dir / "a.txt", "second");
  EXPECT_EQ(testing::ReadFile(dir / "a.txt"), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(OutputFiles, EveryUnwritableDestinationIsNamedWithWhatToDo) {
  testing::TempDir dir;
  fs::create_directories(dir / "sub");
  EXPECT_THAT(OutputErrorOf([&] { CheckOutputFile(dir / "sub", "the model file"); }),
              HasSubstr("cannot write the model file: " + (dir / "sub").string() +
                        " is a folder; give a file name"));
  EXPECT_THAT(OutputErrorOf([&] { CheckOutputFile(dir / "none" / "m.json", "the model file"); }),
              HasSubstr((dir / "none").string() + " does not exist; create it first"));
  EXPECT_THAT(OutputErrorOf([&] { CheckOutputFile("", "the model file"); }),
              HasSubstr("the output path is empty"));
  EXPECT_THAT(OutputErrorOf([&] { CheckOutputFile("/dev/null", "the model file"); }),
              HasSubstr("/dev/null is a device, pipe or socket"));
  EXPECT_THAT(OutputErrorOf([&] { CheckOutputFile(dir / "sub" / "", "the model file"); }),
              HasSubstr("names a folder"));
  EXPECT_THAT(OutputErrorOf([&] { WriteFileAtomically(dir / "sub", "x"); }),
              HasSubstr("is a folder"));
}

TEST(OutputFiles, AFullDiskOrFileLimitIsAnOutputErrorWithTheSystemsReason) {
  testing::TempDir dir;
  // In a child process: a 64 kB file size limit stands for a full disk (both fail the write).
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{64 * 1024, 64 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    const std::string message =
        OutputErrorOf([&] { WriteFileAtomically(dir / "big.txt", std::string(1 << 20, 'x')); });
    const bool ok = message.find("File too large") != std::string::npos &&
                    message.find("big.txt") != std::string::npos && !fs::exists(dir / "big.txt") &&
                    fs::directory_iterator(dir.path()) == fs::directory_iterator();
    ::_exit(ok ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

TEST(OutputFiles, DescribesTheUsualReasonsWithAHint) {
  EXPECT_THAT(DescribeErrno(ENOSPC), HasSubstr("No space left on device: free space"));
  EXPECT_THAT(DescribeErrno(EACCES), HasSubstr("choose a folder you may write"));
}

}  // namespace
}  // namespace valvesim
