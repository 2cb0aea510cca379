#include "app/atomic_file.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace valvesim {
namespace {

using testing::ReadFile;
using testing::TempDir;

std::size_t CountFiles(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, ContentAppearsOnlyAtCommit) {
  TempDir dir;
  const auto dest = dir / "out.txt";
  AtomicFile f(dest);
  f.stream() << "hello";
  f.stream().flush();
  EXPECT_FALSE(std::filesystem::exists(dest));
  f.Commit();
  EXPECT_EQ(ReadFile(dest), "hello");
  EXPECT_EQ(CountFiles(dir.path()), 1u);  // no temporary left behind
}

TEST(AtomicFile, AnAbandonedFileLeavesTheEarlierResultUntouched) {
  TempDir dir;
  const auto dest = dir / "metrics.json";
  WriteFileAtomic(dest, "old result");
  {
    AtomicFile f(dest);
    f.stream() << "half of a new res";
    // destroyed without Commit: as when a run throws midway
  }
  EXPECT_EQ(ReadFile(dest), "old result");
  EXPECT_EQ(CountFiles(dir.path()), 1u);
}

TEST(AtomicFile, CommitReplacesTheEarlierResultWhole) {
  TempDir dir;
  const auto dest = dir / "a.csv";
  WriteFileAtomic(dest, "1,2,3\n");
  WriteFileAtomic(dest, "4,5\n");
  EXPECT_EQ(ReadFile(dest), "4,5\n");
}

TEST(AtomicFile, UnwritableDestinationThrows) {
  EXPECT_THROW(AtomicFile(std::filesystem::path("/nonexistent-dir/x/y.txt")), std::runtime_error);
}

}  // namespace
}  // namespace valvesim
