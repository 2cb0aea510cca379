#pragma once
// Learned DMP models as JSON files, format "valvesim-dmp", version 1. Every key is required
// (except "comment") and unknown keys are errors. Poses are arrays of 6 numbers
// [x_VE_V_m, y_VE_V_m, z_VE_V_m, roll_VE_rad, pitch_VE_rad, yaw_VE_rad]: the pose of the
// end-effector E relative to the valve frame V (core/frames.hpp), R = Rz(yaw) Ry(pitch) Rx(roll).
//
//   {
//     "format": "valvesim-dmp",
//     "version": 1,
//     "comment": "free text (optional)",
//     "params": {...},              // DmpParams, every field (core/dmp_model.hpp)
//     "duration_s": 20.5,           // T, the common (mean) demonstration duration, s
//     "variance_s2": 0.55,          // variance of each Gaussian in phase time, s^2
//     "kv": 5,                      // damping with kv_mode applied, 1/s
//     "centers_s": [K numbers],     // Gaussian centres in phase time, s, increasing
//     "attractors": [K poses],      // mu_i
//     "stiffness": [K 6x6 matrices],  // K_i^P as 6 rows of 6, symmetric positive definite, 1/s^2
//     "start": pose, "goal": pose,  // mean start and end pose of the demonstrations
//     "demonstrations": {"count": M, "durations_s": [M numbers], "sources": [M strings]},
//     "mean_pose": [N poses]        // mean demonstration at phase times k T / (N - 1)
//   }
//
// Numbers are written in the shortest form that reads back to the same double, so a saved
// and reloaded model reproduces bit for bit. Loading collects every problem and throws
// ScenarioError, each entry naming the file, the JSON pointer, what was expected and what
// was found.
#include <filesystem>
#include <string>

#include "core/dmp.hpp"
#include "scenarios/json_archive.hpp"

namespace valvesim {

inline constexpr const char* kDmpFormatName = "valvesim-dmp";
inline constexpr int kDmpFormatVersion = 1;

/// The model as a JSON document of the format above.
Json DmpModelToJson(const DmpModel& model, const std::string& comment = "");

/// The document as text: two-space indentation, arrays of numbers on one line each.
std::string DmpModelText(const DmpModel& model, const std::string& comment = "");

/// Reads a model from a parsed document; `source` names it in errors. Throws ScenarioError.
DmpModel DmpModelFromJson(const Json& j, const std::string& source);

/// Writes DmpModelText atomically. Throws std::runtime_error naming the file on I/O failure.
void SaveDmpModel(const std::filesystem::path& file, const DmpModel& model,
                  const std::string& comment = "");

/// Reads `file` strictly. Throws ScenarioError (unreadable file, invalid JSON, wrong format or
/// version, missing or unknown keys, wrong shapes or types, an unusable model).
DmpModel LoadDmpModel(const std::filesystem::path& file);

}  // namespace valvesim
