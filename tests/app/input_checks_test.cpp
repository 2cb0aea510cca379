// The checks commands run up front (app/input_checks.hpp): image headers and limits, the
// scenario's demonstration files and template, every problem at once.
#include "app/input_checks.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "scenarios/demonstration_io.hpp"
#include "scenarios/scenario_io.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;

std::string Encode(const char* ext, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  cv::imencode(ext, image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

std::string InvalidArgumentOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ImageSizeFromHeader, ReadsPngJpegAndBmpWithoutDecoding) {
  const cv::Mat image(37, 53, CV_8UC3, cv::Scalar(1, 2, 3));
  for (const char* ext : {".png", ".jpg", ".bmp"}) {
    EXPECT_EQ(ImageSizeFromHeader(Encode(ext, image)), cv::Size(53, 37)) << ext;
  }
  EXPECT_THAT(InvalidArgumentOf([] { ImageSizeFromHeader("GIF89a...."); }),
              HasSubstr("not a PNG, JPEG or BMP"));
  EXPECT_THAT(InvalidArgumentOf([] { ImageSizeFromHeader(""); }), HasSubstr("an empty file"));
  EXPECT_THAT(InvalidArgumentOf([] { ImageSizeFromHeader("\xff\xd8\xff\xe0\x00\x02garbage!!"); }),
              HasSubstr("a corrupt JPEG"));
}

TEST(DecodeImageBytes, ChecksTheDeclaredSizeBeforeDecoding) {
  const std::string good = Encode(".png", cv::Mat(40, 60, CV_8UC3, cv::Scalar(9, 9, 9)));
  EXPECT_EQ(DecodeImageBytes(good).size(), cv::Size(60, 40));
  EXPECT_THAT(InvalidArgumentOf([&] { DecodeImageBytes(good, 50); }),
              HasSubstr("at most 50 px a side"));
  std::string bomb = good;  // declares 65536 x 65536 in a few bytes
  bomb[17] = 1, bomb[18] = 0, bomb[19] = 0, bomb[21] = 1, bomb[22] = 0, bomb[23] = 0;
  EXPECT_THAT(InvalidArgumentOf([&] { DecodeImageBytes(bomb); }), HasSubstr("at most"));
  EXPECT_THAT(InvalidArgumentOf([] { DecodeImageBytes(Encode(".png", cv::Mat(1, 1, CV_8UC3))); }),
              HasSubstr("at least 16 x 16 px, got 1 x 1"));
  EXPECT_THAT(InvalidArgumentOf([&] { DecodeImageBytes(good.substr(0, 50)); }),
              HasSubstr("a corrupt or truncated image"));
}

class ScenarioInputs : public ::testing::Test {
 protected:
  Scenario Load(const std::string& json) {
    LoadOptions o;
    o.data_dir = testing::SourceDir();
    return LoadScenarioFile(dir_.Write("s.json", json), o);
  }
  std::string ErrorsOf(const Scenario& s, InputNeeds needs) {
    try {
      CheckScenarioInputs(s, "s.json", needs);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }
  testing::TempDir dir_;
};

TEST_F(ScenarioInputs, TheShippedScenarioPasses) {
  LoadOptions o;
  o.data_dir = testing::SourceDir();
  const Scenario s = LoadScenarioFile(testing::SourceDir() / "scenarios" / "nominal.json", o);
  EXPECT_EQ(ErrorsOf(s, {.camera = true}), "");
}

TEST_F(ScenarioInputs, EveryBadFileIsNamedUnderItsField) {
  const std::string header = std::string(kDemonstrationCsvHeader) + "\n";
  dir_.Write("a.csv", header + "0,0,0,0,0,0,0\n1,500,0,0,0,0,0\n");
  dir_.Write("b.csv", "nonsense\n");
  dir_.Write("flat.png", Encode(".png", cv::Mat(100, 160, CV_8UC3, cv::Scalar(80, 80, 80))));
  const Scenario s = Load(R"({"demonstrations": {"files": ["a.csv", "b.csv"]},
                              "panel": {"template_image": "flat.png"}})");
  const std::string e = ErrorsOf(s, {.camera = true});
  EXPECT_THAT(e, HasSubstr("s.json: /demonstrations/files/0: " + (dir_ / "a.csv").string() +
                           ": line 3, column 2 (x_VE_V_m): expected a number in [-100, 100]"));
  EXPECT_THAT(e, HasSubstr("s.json: /demonstrations/files/1: "));
  EXPECT_THAT(e, HasSubstr("s.json: /panel/template_image: " + (dir_ / "flat.png").string() +
                           ": expected a textured panel image"));
  // Without the camera the template is not needed.
  EXPECT_THAT(ErrorsOf(s, {.camera = false}), ::testing::Not(HasSubstr("template_image")));
}

}  // namespace
}  // namespace valvesim
