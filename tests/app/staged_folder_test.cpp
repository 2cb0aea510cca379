// Output folders published as a whole (app/staged_folder.hpp).
#include "app/staged_folder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenarios/output_files.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(StagedFolder, NothingIsVisibleUntilPublishedThenAllOfIt) {
  testing::TempDir dir;
  StagedFolder folder(dir / "out", IsRunOutputName);
  WriteFileAtomically(folder.path() / "metrics.json", "{}");
  EXPECT_FALSE(fs::exists(dir / "out"));
  folder.Publish();
  EXPECT_EQ(testing::ReadFile(dir / "out" / "metrics.json"), "{}");
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"out"});
}

TEST(StagedFolder, ReplacesAnEarlierResultWholeWithoutAMix) {
  testing::TempDir dir;
  fs::create_directories(dir / "out" / "frames");
  dir.Write("out/metrics.json", "old");
  dir.Write("out/trajectory.csv", "old");
  dir.Write("out/frames/frame_000000.png", "old");
  StagedFolder folder(dir / "out", IsRunOutputName);
  WriteFileAtomically(folder.path() / "metrics.json", "new");
  EXPECT_EQ(testing::ReadFile(dir / "out" / "metrics.json"), "old");
  folder.Publish();
  EXPECT_EQ(Names(dir / "out"), std::vector<std::string>{"metrics.json"});  // old files gone too
  EXPECT_EQ(testing::ReadFile(dir / "out" / "metrics.json"), "new");
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"out"});
}

TEST(StagedFolder, AnAbandonedFolderLeavesTheEarlierResultAndNoTrace) {
  testing::TempDir dir;
  fs::create_directories(dir / "out");
  dir.Write("out/metrics.json", "old");
  {
    StagedFolder folder(dir / "out", IsRunOutputName);
    WriteFileAtomically(folder.path() / "metrics.json", "new");
  }
  EXPECT_EQ(testing::ReadFile(dir / "out" / "metrics.json"), "old");
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"out"});
}

TEST(StagedFolder, NeverReplacesAFolderThatIsNotAResult) {
  testing::TempDir dir;
  fs::create_directories(dir / "home");
  dir.Write("home/thesis.tex", "precious");
  try {
    StagedFolder folder(dir / "home", IsRunOutputName);
    FAIL() << "no exception";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("it holds \"thesis.tex\", which is not an output"));
  }
  dir.Write("file", "x");
  EXPECT_THROW(StagedFolder(dir / "file", IsRunOutputName), OutputError);
  EXPECT_THROW(StagedFolder("", IsRunOutputName), OutputError);
  EXPECT_EQ(testing::ReadFile(dir / "home" / "thesis.tex"), "precious");
}

TEST(StagedFolder, RemovesWhatDeadProcessesLeftButNotTheLiving) {
  testing::TempDir dir;
  fs::create_directories(dir / ".out.tmp999999999");  // no such process
  fs::create_directories(dir / ".out.tmp1");          // init: alive
  fs::create_directories(dir / ".other.tmp999999999");
  StagedFolder folder(dir / "out", IsRunOutputName);
  EXPECT_FALSE(fs::exists(dir / ".out.tmp999999999"));
  EXPECT_TRUE(fs::exists(dir / ".out.tmp1"));
  EXPECT_TRUE(fs::exists(dir / ".other.tmp999999999"));
}

TEST(StagedFolder, KnowsTheNamesOfEachCommand) {
  EXPECT_TRUE(IsRunOutputName("events.jsonl"));
  EXPECT_FALSE(IsRunOutputName("notes.txt"));
  EXPECT_TRUE(IsDemosOutputName("demo_07.csv"));
  EXPECT_TRUE(IsDemosOutputName("demo_07"));
  EXPECT_TRUE(IsDemosOutputName("demos.json"));
  EXPECT_FALSE(IsDemosOutputName("demo_x.csv"));
  EXPECT_FALSE(IsDemosOutputName("demo_.csv"));
}

}  // namespace
}  // namespace valvesim
