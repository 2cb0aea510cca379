// The bad-input corpus: well over a hundred mistakes a user can make, across every command,
// each run through the real executable. Every one must exit 2 with a message naming the file,
// the JSON path (or option) and what was expected; leave nothing behind (the whole work folder
// is compared, hidden files included); and leave an earlier result at the output untouched.
// The cases are in bad_input_cases.hpp; the files they refer to are made by Workspace below.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "bad_input_cases.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Json = nlohmann::ordered_json;

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

// Every file under `root` (hidden ones too) with its content; folders as "<dir>", links as
// "<link>" (not followed: the corpus has a link loop).
void Walk(const fs::path& root, const fs::path& dir, std::map<std::string, std::string>* files) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string rel = entry.path().lexically_relative(root).string();
    const fs::file_status st = fs::symlink_status(entry.path());
    if (fs::is_symlink(st)) {
      (*files)[rel] = "<link>";
    } else if (fs::is_directory(st)) {
      (*files)[rel] = "<dir>";
      Walk(root, entry.path(), files);
    } else if (fs::file_size(entry.path()) < (1u << 20)) {
      (*files)[rel] = testing::ReadFile(entry.path());
    } else {
      (*files)[rel] = "<size " + std::to_string(fs::file_size(entry.path())) + ">";
    }
  }
}

std::map<std::string, std::string> Snapshot(const fs::path& root) {
  std::map<std::string, std::string> files;
  Walk(root, root, &files);
  return files;
}

std::string Png(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  cv::imencode(".png", image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

// The files the cases refer to, in a fresh folder per case.
class Workspace {
 public:
  Workspace() {
    const fs::path& d = dir_.path();
    // A valid scenario in model mode learning from the shipped demonstrations: each case
    // changes one thing, so that it is the only problem.
    base_ = Json::parse(R"({"camera": {"mode": "model"}, "sim": {"duration_s": 30}})");
    Json files = Json::array();
    for (int k = 0; k < 5; ++k) {
      files.push_back(
          (testing::SourceDir() / "scenarios" / "demos" / ("demo_0" + std::to_string(k) + ".csv"))
              .string());
    }
    base_["demonstrations"]["files"] = files;
    dir_.Write("good.json", base_.dump(2));
    dir_.Write("text.png", "this is not an image\n");
    dir_.Write("empty.png", "");
    std::string corrupt = Png(cv::Mat(64, 64, CV_8UC3, cv::Scalar(10, 200, 30)));
    corrupt.resize(60);  // the header survives, the data does not
    dir_.Write("corrupt.png", corrupt);
    dir_.Write("tiny.png", Png(cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3))));
    dir_.Write("flat.png", Png(cv::Mat(200, 320, CV_8UC3, cv::Scalar(90, 90, 90))));
    std::string huge = Png(cv::Mat(16, 16, CV_8UC3, cv::Scalar(0, 0, 0)));
    for (int i : {16, 17, 18, 19, 20, 21, 22, 23})
      huge[i] = i % 4 == 1 ? 0x01 : 0x00;  // 65536 x 65536
    dir_.Write("huge.png", huge);
    fs::create_directories(d / "folder");
    fs::create_directories(d / "folder.png");
    fs::create_symlink(d / "loop.csv", d / "loop.csv");
    const std::string header =
        "t_s,x_VE_V_m,y_VE_V_m,z_VE_V_m,roll_VE_rad,pitch_VE_rad,yaw_VE_rad\n";
    dir_.Write("demo_huge_values.csv", header + "0,0,0,0,0,0,0\n1,1e300,0,0,0,0,0\n");
    dir_.Write("demo_long.csv", header + "0,0,0,0,0,0,0\n1e9,0.1,0,0,0,0,0\n");
    dir_.Write("demo_hour.csv", header + "0,0,0,0,0,0,0\n5000,0.1,0,0,0,0,0\n");
    dir_.Write("demo_header.csv", "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n");
    dir_.Write("demo_one_row.csv", header + "0,0,0,0,0,0,0\n");
    dir_.Write("demo_overflow.csv", header + "0,0,0,0,0,0,0\n1,1e999,0,0,0,0,0\n");
    dir_.Write("demo_backwards.csv", header + "0,0,0,0,0,0,0\n2,0,0,0,0,0,0\n1,0,0,0,0,0,0\n");
    std::string deep = "{\"seed\": ";
    deep += std::string(120000, '[') + std::string(120000, ']') + "}";
    dir_.Write("deep.json", deep);
    dir_.Write("camera_overflow.json", R"({"fx_px": 1e999})");
    dir_.Write("camera_duplicate.json", R"({"fx_px": 500, "fx_px": 600})");
    dir_.Write("camera_big_fx.json", R"({"fx_px": 1e300})");
    dir_.Write("camera_size.json", R"({"width_px": 320, "height_px": 240})");
    dir_.Write("image.png",
               testing::ReadFile(testing::SourceDir() / "assets" / "panel_template.png"));
    fs::resize_file(dir_.Write("big.json", "{}"), (std::uintmax_t{65} << 20));
    // An earlier result at each kind of output.
    fs::create_directories(d / "out");
    dir_.Write("out/metrics.json", "{\"earlier\": true}\n");
    dir_.Write("out/trajectory.csv", "earlier\n");
    fs::create_directories(d / "demos_out");
    dir_.Write("demos_out/demos.json", "[\"earlier\"]\n");
    dir_.Write("model.json", "earlier model\n");
    dir_.Write("frame.png", "earlier frame\n");
    fs::create_directories(d / "foreign");
    dir_.Write("foreign/notes.txt", "mine\n");
  }

  const fs::path& path() const { return dir_.path(); }

  // The scenario of a case: the base with `patch` merged in, or `raw` text as is.
  void WriteScenario(const BadInputCase& c) {
    if (c.raw_scenario) {
      dir_.Write("s.json", Replace(c.scenario, "{dir}", dir_.path().string()));
    } else if (!c.scenario.empty()) {
      Json s = base_;
      s.merge_patch(Json::parse(Replace(c.scenario, "{dir}", dir_.path().string())));
      dir_.Write("s.json", s.dump(2));
    }
  }

 private:
  testing::TempDir dir_;
  Json base_;
};

struct Result {
  int exit_code = -1;
  std::string output;
};

Result RunCli(const std::string& args) {
  const std::string cmd = std::string(VALVESIM_CLI) + " " + args + " 2>&1 </dev/null";
  Result r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) r.output.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

class BadInput : public ::testing::TestWithParam<BadInputCase> {};

}  // namespace

void PrintTo(const BadInputCase& c, std::ostream* os) { *os << c.name << ": " << c.args; }

namespace {

TEST_P(BadInput, ExitsTwoWithAMessageAndLeavesNothingBehind) {
  const BadInputCase& c = GetParam();
  Workspace w;
  w.WriteScenario(c);
  const auto before = Snapshot(w.path());
  const std::string args =
      Replace(Replace(c.args, "{dir}", w.path().string()), "{src}", testing::SourceDir().string());
  const Result r = RunCli(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  for (const std::string& e : c.expect) {
    EXPECT_THAT(r.output, HasSubstr(Replace(e, "{dir}", w.path().string()))) << args;
  }
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("internal error")));
  // Nothing created, changed or removed: the earlier results included.
  EXPECT_EQ(Snapshot(w.path()), before) << args << "\n" << r.output;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(BadInputCases()),
                         [](const ::testing::TestParamInfo<BadInputCase>& info) {
                           return info.param.name;
                         });

TEST(BadInputCorpus, HoldsAtLeastAHundredCasesAcrossEveryCommand) {
  const auto cases = BadInputCases();
  EXPECT_GE(cases.size(), 100u);
  for (const char* command :
       {"run ", "validate ", "demos ", "learn ", "schema ", "template ", "render ", "detect "}) {
    EXPECT_TRUE(std::any_of(cases.begin(), cases.end(), [&](const BadInputCase& c) {
      return c.args.rfind(command, 0) == 0;
    })) << command;
  }
}

}  // namespace
}  // namespace valvesim
