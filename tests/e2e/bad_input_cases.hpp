#pragma once
// The cases of the bad-input corpus (bad_input_corpus_test.cpp). In `args` and `scenario`,
// {dir} is the case's work folder (files made by Workspace; s.json is the case's scenario) and
// {src} the source tree. `scenario` is merged into a valid base scenario (model camera, the
// shipped demonstrations), unless raw_scenario says it is the whole text. Every string in
// `expect` must appear in the output: the file, the JSON path or option, the expectation.
#include <string>
#include <vector>

namespace valvesim {

struct BadInputCase {
  std::string name;
  std::string args;
  std::vector<std::string> expect;
  std::string scenario = "";
  bool raw_scenario = false;
};

inline std::vector<BadInputCase> ScenarioCases() {
  // {name, patch, pointer, expectation}: each run through validate.
  struct Patch {
    const char* name;
    const char* patch;
    const char* pointer;
    const char* expected;
  };
  const Patch patches[] = {
      {"PhysicsStepZero", R"({"sim": {"physics_dt_s": 0}})", "/sim/physics_dt_s",
       "expected a number in [1e-05, 0.01]"},
      {"SeedNegative", R"({"seed": -1})", "/seed", "expected a non-negative integer"},
      {"SeedTooLarge", R"({"seed": 18446744073709551616})", "/seed",
       "expected a non-negative integer"},
      {"UnknownKey", R"({"vehicle": {"mass_kgs": 3}})", "/vehicle/mass_kgs", "did you mean"},
      {"WrongType", R"({"name": 5})", "/name", "expected a string"},
      {"UnknownOption", R"({"camera": {"mode": "magic"}})", "/camera/mode", "expected one of"},
      {"PilotSpeedRange", R"({"pilot": {"speed_min_m_s": 0.05, "speed_max_m_s": 0.04}})",
       "/pilot/speed_max_m_s", "expected speed_max_m_s >= speed_min_m_s"},
      {"PilotReactionRange", R"({"pilot": {"reaction_min_s": 0.5, "reaction_max_s": 0.2}})",
       "/pilot/reaction_max_s", "expected reaction_max_s >= reaction_min_s"},
      {"PilotDampingRange", R"({"pilot": {"damping_min": 1.5, "damping_max": 0.9}})",
       "/pilot/damping_max", "expected damping_max >= damping_min"},
      {"PilotStandoffRange", R"({"pilot": {"standoff_min_m": 0.1, "standoff_max_m": 0.05}})",
       "/pilot/standoff_max_m", "expected standoff_max_m >= standoff_min_m"},
      {"ControllerAlignHysteresis", R"({"controller": {"align_exit_deg": 5, "align_enter_deg": 2}})",
       "/controller/align_exit_deg", "expected align_exit_deg <= align_enter_deg"},
      {"ControllerIkMargins",
       R"({"controller": {"ik_enter_margin_rad": 0.2, "goal_margin_rad": 0.08}})",
       "/controller/ik_enter_margin_rad", "expected ik_enter_margin_rad <= goal_margin_rad"},
      {"ArmElbowOffPlane", R"({"arm": {"elbow_offset_m": [0.23, 0.02, 0]}})",
       "/arm/elbow_offset_m/1", "a planar arm"},
      {"ArmToolOffAxis", R"({"arm": {"tool_offset_m": [0.01, 0, 0.05]}})", "/arm/tool_offset_m/0",
       "a planar arm"},
      {"ArmJointLimits", R"({"arm": {"elbow": {"min_rad": 1, "max_rad": 0.5}}})",
       "/arm/elbow/max_rad", "expected max_rad > min_rad"},
      {"GripperWidths", R"({"arm": {"gripper": {"closed_width_m": 0.07}}})",
       "/arm/gripper/closed_width_m", "expected closed_width_m < open_width_m"},
      {"CameraFocalHuge", R"({"camera": {"fx_px": 1e300}})", "/camera/fx_px",
       "expected a number in [1, 100000]"},
      {"CameraBlurHuge", R"({"camera": {"blur_sigma_px": 1e6}})", "/camera/blur_sigma_px",
       "expected a number in [0, 20]"},
      {"CameraNearFar", R"({"camera": {"near_m": 5, "far_m": 1}})", "/camera/far_m",
       "expected far_m > near_m"},
      {"CameraPrincipalPoint", R"({"camera": {"cx_px": 900}})", "/camera/cx_px",
       "a principal point in the image"},
      {"CameraRate", R"({"camera": {"rate_hz": 7}})", "/camera/rate_hz",
       "divides the physics rate"},
      {"ControlRate", R"({"sim": {"control_rate_hz": 3}})", "/sim/control_rate_hz",
       "divides the physics rate"},
      {"ImuRate", R"({"sensors": {"imu": {"rate_hz": 300}}})", "/sensors/imu/rate_hz",
       "divides the physics rate"},
      {"DmpBasisHuge", R"({"dmp": {"num_basis": 20000}})", "/dmp/num_basis",
       "expected an integer in [0, 500]"},
      {"DmpSamplesHuge", R"({"dmp": {"num_samples": 2e9}})", "/dmp/num_samples",
       "expected an integer in [0, 20000]"},
      {"DmpStiffnessRange", R"({"dmp": {"kp_min": 70}})", "/dmp/kp_max", "kp_min <= dmp.kp_max"},
      {"ValveIndex", R"({"task": {"valve_index": 9}})", "/task/valve_index",
       "expected valve_index < the number of panel.valves"},
      {"ValveOffFace", R"({"panel": {"valves": [{"position_P_m": [2, 0]}]}})",
       "/panel/valves/0/position_P_m", "a position on the panel face"},
      {"TooManyRows", R"({"sim": {"duration_s": 36000, "log_rate_hz": 1000}})",
       "/sim/log_rate_hz", "rows of trajectory.csv"},
      {"TooManyPixels",
       R"({"sim": {"duration_s": 36000}, "camera": {"mode": "render", "rate_hz": 100}})",
       "/camera/rate_hz", "rendered pixels"},
      {"TooManySavedFrames",
       R"({"sim": {"duration_s": 3000}, "camera": {"mode": "render"}, "output": {"save_frames_every": 1}})",
       "/output/save_frames_every", "at most 10000 saved frames"},
      {"VideoWithoutRendering", R"({"output": {"video": true}})", "/output/video",
       "expected camera.mode \"render\" (the video is of the rendered camera)"},
      {"TooLongVideo",
       R"({"sim": {"duration_s": 3000}, "camera": {"mode": "render"}, "output": {"video": true}})",
       "/output/video", "at most 18000 video frames"},
      {"PushAfterTheEnd", R"({"perturbations": [{"start_s": 50, "force_N": [10, 0, 0]}]})",
       "/perturbations/0/start_s", "expected start_s < sim.duration_s"},
      {"ImpulseWithForce",
       R"({"perturbations": [{"type": "impulse", "impulse_Ns": [1, 0, 0], "force_N": [1, 0, 0]}]})",
       "/perturbations/0/force_N", "no force_N on a push of type"},
      {"ThrusterName", R"({"vehicle": {"thrusters": [{"name": "Bad Name"}]}})",
       "/vehicle/thrusters/0/name", "1-32 characters"},
      {"AddedMassAnisotropic", R"({"vehicle": {"added_mass_kg": [49, 60, 49]}})",
       "/vehicle/added_mass_kg", "equal values on the three axes"},
      {"PilotCountZero", R"({"demonstrations": {"files": [], "pilot_count": 0}})",
       "/demonstrations/pilot_count", "pilot_count >= 1"},
      {"PilotCountHuge", R"({"demonstrations": {"files": [], "pilot_count": 1000}})",
       "/demonstrations/pilot_count", "expected an integer in [0, 50]"},
      {"ValueBeyondDefaultBound", R"({"vehicle": {"mass_kg": 1e300}})", "/vehicle/mass_kg",
       "expected a number in (0, 1e+06]"},
      {"TemplateIsText", R"({"camera": {"mode": "render"}, "panel": {"template_image": "{dir}/text.png"}})",
       "/panel/template_image", "not a PNG, JPEG or BMP image"},
      {"TemplateIsEmpty", R"({"camera": {"mode": "render"}, "panel": {"template_image": "{dir}/empty.png"}})",
       "/panel/template_image", "an empty file"},
      {"TemplateIsCorrupt", R"({"camera": {"mode": "render"}, "panel": {"template_image": "{dir}/corrupt.png"}})",
       "/panel/template_image", "a corrupt or truncated image"},
      {"TemplateIsOnePixel", R"({"camera": {"mode": "render"}, "panel": {"template_image": "{dir}/tiny.png"}})",
       "/panel/template_image", "at least 16 x 16 px, got 1 x 1"},
      {"TemplateIsFeatureless", R"({"camera": {"mode": "render"}, "panel": {"template_image": "{dir}/flat.png"}})",
       "/panel/template_image", "find features in"},
      {"TemplateIsHuge", R"({"camera": {"mode": "render"}, "panel": {"template_image": "{dir}/huge.png"}})",
       "/panel/template_image", "at most 8192 px a side"},
      {"TemplateIsAFolder", R"({"panel": {"template_image": "{dir}/folder.png"}})",
       "/panel/template_image", "expected a file, got a folder"},
      {"TemplateMissing", R"({"panel": {"template_image": "{dir}/nope.png"}})",
       "/panel/template_image", "file not found"},
      {"TemplateIsADevice", R"({"panel": {"template_image": "/dev/zero"}})",
       "/panel/template_image", "a device, pipe or socket"},
      {"DemoIsTheScenario", R"({"demonstrations": {"files": ["{dir}/s.json"]}})",
       "/demonstrations/files/0", "the scenario file itself"},
      {"DemoIsALinkLoop", R"({"demonstrations": {"files": ["{dir}/loop.csv"]}})",
       "/demonstrations/files/0", "a symbolic link loop"},
      {"DemoIsAFolder", R"({"demonstrations": {"files": ["{dir}/folder"]}})",
       "/demonstrations/files/0", "got a folder"},
      {"DemoHugeValues", R"({"demonstrations": {"files": ["{dir}/demo_huge_values.csv"]}})",
       "/demonstrations/files/0", "expected a number in [-100, 100]"},
      {"DemoSpansAGigasecond", R"({"demonstrations": {"files": ["{dir}/demo_long.csv"]}})",
       "/demonstrations/files/0", "expected a number in [-1e+06, 1e+06]"},
      {"DemoLongerThanAnHour", R"({"demonstrations": {"files": ["{dir}/demo_hour.csv"]}})",
       "/demonstrations/files/0", "at most 3600 s"},
      {"DemoBadHeader", R"({"demonstrations": {"files": ["{dir}/demo_header.csv"]}})",
       "demo_header.csv: line 1, column 1 (t_s): expected the header name", "\"t_s\""},
      {"DemoOneRow", R"({"demonstrations": {"files": ["{dir}/demo_one_row.csv"]}})",
       "/demonstrations/files/0", "at least 2 data rows"},
      {"DemoOverflow", R"({"demonstrations": {"files": ["{dir}/demo_overflow.csv"]}})",
       "/demonstrations/files/0", "expected a finite number, got \"1e999\""},
      {"DemoBackwards", R"({"demonstrations": {"files": ["{dir}/demo_backwards.csv"]}})",
       "/demonstrations/files/0", "time must increase strictly"},
  };
  std::vector<BadInputCase> cases;
  for (const Patch& p : patches) {
    cases.push_back({std::string("Validate") + p.name, "validate {dir}/s.json",
                     {"s.json: ", p.pointer, p.expected}, p.patch});
  }
  // The same mistakes stop run, demos and render before any work (a sample of each kind).
  for (const Patch& p : patches) {
    const std::string n = p.name;
    const bool demo_file = n.rfind("Demo", 0) == 0;
    if (n == "PilotSpeedRange" || n == "ControllerIkMargins" || n == "ArmElbowOffPlane" ||
        n == "CameraFocalHuge" || n == "DmpBasisHuge" || n == "TemplateIsFeatureless" ||
        n == "TemplateIsOnePixel" || n == "TooManyRows" || demo_file) {
      cases.push_back({"Run" + n, "run {dir}/s.json -o {dir}/out --no-progress",
                       {"s.json: ", p.pointer, p.expected}, p.patch});
    }
    if (n == "PilotDampingRange" || n == "ArmToolOffAxis" || n == "TemplateIsCorrupt") {
      cases.push_back({"Demos" + n, "demos {dir}/s.json -n 1 -o {dir}/demos_out",
                       {"s.json: ", p.pointer, p.expected}, p.patch});
    }
    if (n == "ControllerAlignHysteresis" || n == "DemoIsTheScenario" || n == "TemplateIsText") {
      cases.push_back({"Render" + n, "render {dir}/s.json -o {dir}/frame.png",
                       {"s.json: ", p.pointer, p.expected}, p.patch});
    }
  }
  return cases;
}

inline std::vector<BadInputCase> FileAndSyntaxCases() {
  return {
      {"ValidateDuplicateKey", "validate {dir}/s.json",
       {"s.json: /seed: duplicate key \"seed\""}, R"({"seed": 1, "seed": 2})", true},
      {"ValidateDuplicateNestedKey", "validate {dir}/s.json",
       {"s.json: /sim/duration_s: duplicate key"}, R"({"sim": {"duration_s": 5, "duration_s": 9}})",
       true},
      {"ValidateNumberOverflow", "validate {dir}/s.json",
       {"s.json: ", "within a double's range", "1e999"}, R"({"seed": 1e999})", true},
      {"ValidateDeepNesting", "validate {dir}/deep.json",
       {"deep.json: ", "nested at most 64 levels"}},
      {"RunDeepNesting", "run {dir}/deep.json -o {dir}/out", {"deep.json: ", "nested at most 64"}},
      {"ValidateTopLevelArray", "validate {dir}/s.json", {"s.json: ", "expected an object"},
       "[1, 2]", true},
      {"ValidateEmptyFile", "validate {dir}/s.json", {"s.json: ", "invalid JSON"}, " ", true},
      {"ValidateSyntaxError", "validate {dir}/s.json", {"s.json: invalid JSON", "line 1"},
       "{\"seed\": 1,}", true},
      {"ValidateScenarioMissing", "validate {dir}/none.json", {"none.json: file not found"}},
      {"ValidateScenarioIsAFolder", "validate {dir}/folder", {"folder: expected a file, got a folder"}},
      {"ValidateScenarioIsADevice", "validate /dev/zero", {"/dev/zero: ", "a device, pipe or socket"}},
      {"ValidateScenarioTooLarge", "validate {dir}/big.json", {"big.json: ", "at most 64 MiB"}},
      {"RunScenarioMissing", "run {dir}/none.json -o {dir}/out", {"none.json: file not found"}},
      {"RunSetOverflow", "run {dir}/good.json -o {dir}/out --set vehicle/mass_kg=1e999",
       {"--set vehicle/mass_kg=1e999", "/vehicle/mass_kg", "within a double's range"}},
      {"RunSetUnknownField", "run {dir}/good.json -o {dir}/out --set vehicle/mass=1",
       {"--set vehicle/mass=1", "/vehicle/mass: no such field"}},
      {"RunSetNoValue", "run {dir}/good.json -o {dir}/out --set vehicle/mass_kg",
       {"--set vehicle/mass_kg", "expected path=value"}},
      {"RunSetLeadingZeroIndex", "run {dir}/good.json -o {dir}/out --set vehicle/thrusters/01/max_thrust_N=1",
       {"/vehicle/thrusters/01/max_thrust_N: no such field"}},
      {"RunSetNegativeSeed", "run {dir}/good.json -o {dir}/out --set seed=-1",
       {"(with --set)", "/seed: expected a non-negative integer"}},
      {"RunSetHugeImage", "run {dir}/good.json -o {dir}/out --set camera/width_px=100000",
       {"/camera/width_px: expected an integer in [16, 4096]"}},
      {"RunSetMalformedJson", "run {dir}/good.json -o {dir}/out --set 'perturbations=[{'",
       {"--set perturbations=[{", "invalid JSON"}},
      {"RunSetDuplicateKey",
       "run {dir}/good.json -o {dir}/out --set 'current={\"model\": \"none\", \"model\": \"step\"}'",
       {"/current/model: duplicate key"}},
      {"ValidateSetBad", "validate {dir}/good.json --set sim/duration_s=-5",
       {"(with --set)", "/sim/duration_s: expected a number in (0, 36000]"}},
      {"RunSeedNegative", "run {dir}/good.json -o {dir}/out --seed -1",
       {"--seed: expected an integer in [0, 18446744073709551615], got \"-1\""}},
      {"RunSeedWraps", "run {dir}/good.json -o {dir}/out --seed 18446744073709551616",
       {"--seed: expected an integer in [0, 18446744073709551615]"}},
      {"RunSeedNotANumber", "run {dir}/good.json -o {dir}/out --seed 12abc",
       {"--seed: expected an integer"}},
      {"DemosSeedNegative", "demos {dir}/good.json -o {dir}/demos_out --seed -3",
       {"--seed: expected an integer"}},
      {"DemosCountZero", "demos {dir}/good.json -o {dir}/demos_out -n 0",
       {"-n: expected a count in [1, 100]"}},
      {"DemosCountHuge", "demos {dir}/good.json -o {dir}/demos_out -n 100000",
       {"-n: expected a count in [1, 100]"}},
      {"DemosScenarioMissing", "demos {dir}/none.json -o {dir}/demos_out", {"none.json: file not found"}},
      {"RenderAtNan", "render {dir}/good.json -o {dir}/frame.png --at nan",
       {"--at: expected a time in [0, sim.duration_s = 30] s, got nan"}},
      {"RenderAtNegative", "render {dir}/good.json -o {dir}/frame.png --at -1",
       {"--at: expected a time in [0"}},
      {"RenderAtBeyondTheEnd", "render {dir}/good.json -o {dir}/frame.png --at 1e9",
       {"--at: expected a time in [0"}},
      {"RenderScenarioMissing", "render {dir}/none.json -o {dir}/frame.png", {"none.json: file not found"}},
      {"TemplateWidthZero", "template -o {dir}/frame.png --width 0",
       {"--width: expected a width in [64, 8192] px"}},
      {"TemplateWidthHuge", "template -o {dir}/frame.png --width 100000",
       {"--width: expected a width in [64, 8192] px"}},
      {"TemplateBadScenario", "template -o {dir}/frame.png --scenario {dir}/s.json",
       {"s.json: /panel/width_m"}, R"({"panel": {"width_m": 0}})"},
  };
}

inline std::vector<BadInputCase> OutputCases() {
  return {
      {"RunOutputIsAFile", "run {dir}/good.json -o {dir}/frame.png --no-progress",
       {"frame.png: it exists and is not a folder"}},
      {"RunOutputHoldsForeignFiles", "run {dir}/good.json -o {dir}/foreign --no-progress",
       {"foreign: it holds \"notes.txt\", which is not an output of this command"}},
      {"RunOutputEmpty", "run {dir}/good.json -o '' --no-progress", {"the output folder is empty"}},
      {"RunOutputUnwritable", "run {dir}/good.json -o /proc/valvesim/out --no-progress",
       {"/proc/valvesim", "cannot write"}},
      {"DemosOutputIsAFile", "demos {dir}/good.json -n 1 -o {dir}/model.json",
       {"model.json: it exists and is not a folder"}},
      {"DemosOutputHoldsForeignFiles", "demos {dir}/good.json -n 1 -o {dir}/foreign",
       {"it holds \"notes.txt\""}},
      {"LearnOutputIsAFolder", "learn {src}/scenarios/demos/demo_00.csv -o {dir}/folder",
       {"cannot write the model file: ", "folder is a folder"}},
      {"LearnOutputInMissingFolder", "learn {src}/scenarios/demos/demo_00.csv -o {dir}/none/m.json",
       {"none does not exist"}},
      {"LearnOutputEmpty", "learn {src}/scenarios/demos/demo_00.csv -o ''",
       {"the output path is empty"}},
      {"LearnOutputUnwritable", "learn {src}/scenarios/demos/demo_00.csv -o /proc/valvesim/m.json",
       {"/proc/valvesim"}},
      {"LearnOutputIsADevice", "learn {src}/scenarios/demos/demo_00.csv -o /dev/null",
       {"/dev/null is a device, pipe or socket"}},
      {"SchemaOutputIsAFolder", "schema -o {dir}/folder", {"folder is a folder"}},
      {"SchemaOutputInMissingFolder", "schema -o {dir}/none/schema.json", {"none does not exist"}},
      {"SchemaOutputEmpty", "schema -o ''", {"the output path is empty"}},
      {"TemplateOutputIsAFolder", "template -o {dir}/folder", {"folder is a folder"}},
      {"TemplateOutputUnwritable", "template -o /proc/valvesim/t.png", {"/proc/valvesim"}},
      {"RenderOutputIsAFolder", "render {dir}/good.json -o {dir}/folder",
       {"cannot write the frame: ", "folder is a folder"}},
      {"LearnOutputIsTheDemonstration", "learn {dir}/demo_header.csv -o {dir}/demo_header.csv",
       {"demo_header.csv: it is an input of this command"}},
      {"RenderOutputIsTheScenario", "render {dir}/good.json -o {dir}/good.json",
       {"good.json: it is an input of this command"}},
      {"DetectAnnotatedIsTheImage", "detect {dir}/image.png -o {dir}/image.png",
       {"image.png: it is an input of this command"}},
      {"DetectAnnotatedIsAFolder", "detect {dir}/image.png -o {dir}/folder",
       {"cannot write the annotated image: ", "folder is a folder"}},
  };
}

inline std::vector<BadInputCase> LearnAndDetectCases() {
  return {
      {"LearnDemoMissing", "learn {dir}/none.csv -o {dir}/model.json", {"none.csv: ", "file not found"}},
      {"LearnDemoIsAFolder", "learn {dir}/folder -o {dir}/model.json", {"folder: expected a file, got a folder"}},
      {"LearnDemoLinkLoop", "learn {dir}/loop.csv -o {dir}/model.json", {"loop.csv: ", "symbolic link loop"}},
      {"LearnDemoBadHeader", "learn {dir}/demo_header.csv -o {dir}/model.json",
       {"demo_header.csv: line 1", "expected the header name"}},
      {"LearnDemoHugeValues", "learn {dir}/demo_huge_values.csv -o {dir}/model.json",
       {"demo_huge_values.csv: line 3, column 2 (x_VE_V_m): expected a number in [-100, 100]"}},
      {"LearnDemoSpansAGigasecond", "learn {dir}/demo_long.csv -o {dir}/model.json",
       {"demo_long.csv: line 3, column 1 (t_s): expected a number in [-1e+06, 1e+06]"}},
      {"LearnDemoLongerThanAnHour", "learn {dir}/demo_hour.csv -o {dir}/model.json",
       {"demo_hour.csv: line 3, column 1 (t_s): expected a demonstration of at most 3600 s"}},
      {"LearnDemoIsAScenario", "learn {dir}/good.json -o {dir}/model.json",
       {"good.json: line 1", "expected the header"}},
      {"LearnBasisHuge", "learn {src}/scenarios/demos/demo_00.csv -o {dir}/model.json --set dmp/num_basis=20000",
       {"(with --set)", "/dmp/num_basis: expected an integer in [0, 500]"}},
      {"LearnSamplesHuge", "learn {src}/scenarios/demos/demo_00.csv -o {dir}/model.json --set dmp/num_samples=2e9",
       {"/dmp/num_samples: expected an integer in [0, 20000]"}},
      {"LearnNoDemonstrations", "learn -o {dir}/model.json", {"learn: no demonstrations"}},
      {"LearnBadScenario", "learn -o {dir}/model.json --scenario {dir}/s.json",
       {"s.json: /dmp/kp_max"}, R"({"dmp": {"kp_min": 80}})"},
      {"DetectImageIsText", "detect {dir}/text.png", {"text.png: not a PNG, JPEG or BMP image"}},
      {"DetectImageIsEmpty", "detect {dir}/empty.png", {"empty.png: an empty file"}},
      {"DetectImageOnePixel", "detect {dir}/tiny.png", {"tiny.png: expected an image of at least 16 x 16 px, got 1 x 1"}},
      {"DetectImageCorrupt", "detect {dir}/corrupt.png", {"corrupt.png: a corrupt or truncated image"}},
      {"DetectImageHuge", "detect {dir}/huge.png", {"huge.png: expected an image of at most"}},
      {"DetectImageMissing", "detect {dir}/none.png", {"none.png: ", "file not found"}},
      {"DetectImageIsAFolder", "detect {dir}/folder.png", {"folder.png: ", "got a folder"}},
      {"DetectTemplateFeatureless", "detect {dir}/image.png --template {dir}/flat.png",
       {"cannot use the template ", "flat.png", "too few ORB features"}},
      {"DetectTemplateOnePixel", "detect {dir}/image.png --template {dir}/tiny.png",
       {"cannot use the template ", "at least 16 x 16"}},
      {"DetectCameraOverflow", "detect {dir}/image.png --camera {dir}/camera_overflow.json",
       {"camera_overflow.json: ", "within a double's range"}},
      {"DetectCameraDuplicateKey", "detect {dir}/image.png --camera {dir}/camera_duplicate.json",
       {"camera_duplicate.json: /fx_px: duplicate key"}},
      {"DetectCameraHugeFocal", "detect {dir}/image.png --camera {dir}/camera_big_fx.json",
       {"camera_big_fx.json: /fx_px: expected a number in [1, 100000]"}},
      {"DetectCameraSizeMismatch", "detect {dir}/image.png --camera {dir}/camera_size.json",
       {"camera_size.json is 320 x 240 px but the image"}},
      {"DetectCameraMissing", "detect {dir}/image.png --camera {dir}/none.json", {"none.json: file not found"}},
      {"UnknownCommand", "fly", {"A subcommand is required"}},
      {"UnknownOption", "run --warp 9", {"--warp"}},
  };
}

inline std::vector<BadInputCase> BadInputCases() {
  std::vector<BadInputCase> all;
  for (auto part : {ScenarioCases(), FileAndSyntaxCases(), OutputCases(), LearnAndDetectCases()}) {
    all.insert(all.end(), part.begin(), part.end());
  }
  return all;
}

}  // namespace valvesim
