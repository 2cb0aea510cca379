// A run's outputs are published as a whole or not at all (app/staged_folder.hpp): the real
// executable is stopped at each of its renames, before and after the call (an LD_PRELOAD
// helper, rename_killer.c, counts them and sends the signal), over an output folder that
// holds an earlier complete result. Each time the folder must hold exactly the earlier result
// or exactly the new one, never a mix, and nothing hidden. With SIGTERM nothing temporary is
// left anywhere and the exit is 143; after SIGKILL the next run removes what was left.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <string>

#include "test_support.hpp"

namespace valvesim {
namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string output;
};

Result Sh(const std::string& cmd) {
  Result r;
  FILE* pipe = ::popen((cmd + " 2>&1 </dev/null").c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) r.output.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// The folder's files and contents; timing.json (wall clock) by presence only.
std::map<std::string, std::string> Contents(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    files[rel] = e.is_directory()       ? "<dir>"
                 : rel == "timing.json" ? "<timing>"
                                        : testing::ReadFile(e.path());
  }
  return files;
}

class InterruptedRun : public ::testing::Test {
 protected:
  InterruptedRun() {
    scenario_ = dir_.Write(
        "s.json", R"({"camera": {"mode": "model"}, "sim": {"duration_s": 4},
      "demonstrations": {"files": [")" +
                      (testing::SourceDir() / "scenarios/demos/demo_00.csv").string() + R"(", ")" +
                      (testing::SourceDir() / "scenarios/demos/demo_01.csv").string() + R"("]}})");
    const Result earlier = Run(dir_ / "earlier", 1, "");
    EXPECT_LE(earlier.exit_code, 1) << earlier.output;
    const Result fresh = Run(dir_ / "new", 2, "");
    EXPECT_LE(fresh.exit_code, 1) << fresh.output;
    earlier_ = Contents(dir_ / "earlier");
    new_ = Contents(dir_ / "new");
    // Counted over an existing result, as every stopped run below meets it.
    const Result counted = StopAt(0, false, 0);
    fs::remove_all(dir_ / "out");
    const std::smatch m = Match(counted.output, std::regex("renames: (\\d+)"));
    renames_ = m.empty() ? 0 : std::stoi(m[1]);
  }

  static std::smatch Match(const std::string& text, const std::regex& re) {
    std::smatch m;
    std::regex_search(text, m, re);
    return m;
  }

  Result Run(const fs::path& out, int seed, const std::string& env) {
    return Sh("env ASAN_OPTIONS=verify_asan_link_order=0:detect_leaks=0 LD_PRELOAD=" +
              std::string(VALVESIM_RENAME_KILLER) + " " + env + " " + VALVESIM_CLI + " run " +
              scenario_.string() + " --no-progress --seed " + std::to_string(seed) + " -o " +
              out.string());
  }

  // out := the earlier result, then a run with seed 2 stopped by `signal` at rename n.
  Result StopAt(int n, bool after, int signal) {
    fs::remove_all(dir_ / "out");
    fs::copy(dir_ / "earlier", dir_ / "out", fs::copy_options::recursive);
    return Run(dir_ / "out", 2,
               "VALVESIM_KILL_AT_RENAME=" + std::to_string(n) + " VALVESIM_KILL_SIGNAL=" +
                   std::to_string(signal) + " VALVESIM_KILL_AFTER=" + (after ? "1" : "0"));
  }

  void ExpectWholeResult(int n, bool after) {
    const auto now = Contents(dir_ / "out");
    EXPECT_TRUE(now == earlier_ || now == new_)
        << "rename " << n << (after ? " (after)" : " (before)") << ": a mix of results";
    for (const auto& [name, content] : now) EXPECT_NE(name.front(), '.') << name;
  }

  // Entries of the work folder other than the scenario and the three result folders.
  std::vector<std::string> Leftovers() {
    std::vector<std::string> extra;
    for (const auto& e : fs::directory_iterator(dir_.path())) {
      const std::string n = e.path().filename().string();
      if (n != "s.json" && n != "earlier" && n != "new" && n != "out") extra.push_back(n);
    }
    return extra;
  }

  testing::TempDir dir_;
  fs::path scenario_;
  std::map<std::string, std::string> earlier_, new_;
  int renames_ = 0;
};

TEST_F(InterruptedRun, TheTwoResultsDifferAndEveryFileIsRenamedIntoPlace) {
  EXPECT_NE(earlier_, new_);
  EXPECT_TRUE(new_.count("metrics.json") && new_.count("trajectory.csv") &&
              new_.count("events.jsonl") && new_.count("scenario.resolved.json"));
  // trajectory, events, model, resolved scenario, metrics, timing, then the folder itself: a
  // rename that fails over the earlier result, and the exchange.
  EXPECT_GE(renames_, 8);
}

TEST_F(InterruptedRun, SigkillAtAnyRenameLeavesTheEarlierOrTheNewResult) {
  for (int n = 1; n <= renames_; ++n) {
    for (bool after : {false, true}) {
      const Result r = StopAt(n, after, SIGKILL);
      EXPECT_NE(r.exit_code, 0);
      ExpectWholeResult(n, after);
    }
  }
  // What the killed runs left beside the folder goes with the next run into it.
  const Result clean = Run(dir_ / "out", 2, "");
  EXPECT_LE(clean.exit_code, 1) << clean.output;
  EXPECT_EQ(Contents(dir_ / "out"), new_);
  EXPECT_TRUE(Leftovers().empty()) << Leftovers().front();
}

TEST_F(InterruptedRun, SigtermAtAnyRenameExitsNonZeroAndLeavesNothingTemporary) {
  for (int n = 1; n <= renames_; ++n) {
    for (bool after : {false, true}) {
      const Result r = StopAt(n, after, SIGTERM);
      EXPECT_EQ(r.exit_code, 128 + SIGTERM) << "rename " << n << "\n" << r.output;
      ExpectWholeResult(n, after);
      EXPECT_TRUE(Leftovers().empty()) << "rename " << n << ": " << Leftovers().front();
    }
  }
}

// A signal in the middle of the work (not at a rename): run and demos stop within a second or
// so, exit 128 + signal, and leave the earlier result and nothing else.
TEST_F(InterruptedRun, SigintOrSigtermMidRunStopsPromptlyAndCleanly) {
  fs::remove_all(dir_ / "out");
  fs::copy(dir_ / "earlier", dir_ / "out", fs::copy_options::recursive);
  const auto scenario = dir_.Write("long.json", testing::ReadFile(scenario_));
  struct Case {
    std::string command;
    int signal;
  };
  const Case cases[] = {
      // Turning the valve at 0.1 mrad/s keeps the run going to the 3000 s limit.
      {"run " + scenario.string() +
           " --no-progress --set sim/duration_s=3000 --set task/turn_rate_rad_s=1e-4 -o " +
           (dir_ / "out").string(),
       SIGINT},
      {"demos " + scenario.string() + " -n 5 -o " + (dir_ / "demos_out").string(), SIGTERM},
  };
  for (const Case& c : cases) {
    // The signal comes 2 s after the start, from outside; the elapsed time is measured.
    const std::string script = std::string(VALVESIM_CLI) + " " + c.command +
                               " & pid=$!; sleep 2; kill -" + std::to_string(c.signal) +
                               " $pid; start=$(date +%s%N); wait $pid; rc=$?; " +
                               "echo rc=$rc ms=$((($(date +%s%N) - start) / 1000000))";
    const Result r = Sh("sh -c '" + script + "'");
    const std::smatch rc = Match(r.output, std::regex("rc=(\\d+) ms=(\\d+)"));
    ASSERT_FALSE(rc.empty()) << r.output;
    EXPECT_EQ(std::stoi(rc[1]), 128 + c.signal) << c.command << "\n" << r.output;
    EXPECT_LT(std::stoi(rc[2]), 3000) << "stopping took too long";
    EXPECT_EQ(Contents(dir_ / "out"), earlier_) << c.command;
    EXPECT_FALSE(fs::exists(dir_ / "demos_out"));
    const auto extra = Leftovers();
    EXPECT_TRUE(extra.size() == 1 && extra[0] == "long.json") << extra.size();
  }
}

}  // namespace
}  // namespace valvesim
