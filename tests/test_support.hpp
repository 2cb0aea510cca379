#pragma once
// Shared test helpers: temporary folders, inline scenario files, tolerance checks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace valvesim::testing {

inline std::filesystem::path SourceDir() { return std::filesystem::path(VALVESIM_SOURCE_DIR); }

/// A fresh folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "valvesim_";
    name += info ? std::string(info->test_suite_name()) + "_" + info->name() : "test";
    // Concurrent runs of the suite do not collide. (Appended piecewise: GCC 12 warns a false
    // -Wrestrict on "_" + std::string.)
    name += '_';
    name += std::to_string(::getpid());
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    if (std::getenv("VALVESIM_KEEP_TEST_DIRS") != nullptr) return;  // to inspect a failure
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

  /// Writes `text` to a file in this folder and returns its path.
  std::filesystem::path Write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Expects |a - b| <= tol, printing both.
#define VALVESIM_EXPECT_NEAR_VEC(a, b, tol) \
  EXPECT_LE(((a) - (b)).norm(), (tol)) << "a = " << (a).transpose() << "\nb = " << (b).transpose()

}  // namespace valvesim::testing
