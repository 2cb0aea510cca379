#pragma once
// Learned DMP models as JSON files, format "valvesim-dmp", version 2 (docs/dmp.md). Every key
// is required (except "comment") and unknown keys are errors. Poses are arrays of 6 numbers
// [x_VE_V_m, y_VE_V_m, z_VE_V_m, roll_VE_rad, pitch_VE_rad, yaw_VE_rad]: the pose of the
// end-effector E relative to the valve frame V (core/frames.hpp), R = Rz(yaw) Ry(pitch) Rx(roll).
//
//   {
//     "format": "valvesim-dmp",
//     "version": 2,
//     "comment": "free text (optional)",
//     "params": {...},              // DmpParams, every field (core/dmp_model.hpp)
//     "duration_s": 20.5,           // T, the common (mean) demonstration duration, s
//     "variance_s2": 0.25,          // (basis_width T/(K-1))^2, s^2
//     "kv": 5,                      // damping with kv_mode applied, 1/s
//     "centers_s": [K numbers],     // Gaussian centres i T/(K-1), s
//     "attractors": [K vectors],    // mu_i in learning coordinates: poses with orientation
//                                   // "rpy"; with "quaternion" [x, y, z, rx, ry, rz], r the
//                                   // rotation vector of R_mu R_goal^T, rad (may exceed pi)
//     "stiffness": [K 6x6 matrices],  // K_i^P as 6 rows of 6, symmetric positive definite, 1/s^2
//     "start": pose, "goal": pose,  // mean start and end pose; R_goal = R(goal's rpy)
//     "demonstrations": {"count": M, "origin": "files", "durations_s": [M numbers],
//                        "sources": [M strings]},
//     "mean_pose": [N poses]        // mean demonstration at phase times k T / (N - 1)
//   }
//
// Version 1 (before the basis width was relative to the spacing and the end blend) is refused
// with a request to learn the model again. Numbers are written in the shortest form that
// reads back to the same double, so a saved and reloaded model reproduces bit for bit.
// Loading is strict and safe: finite numbers only, bounded counts (at most 1000 Gaussians,
// 100000 mean poses and demonstrations), sizes consistent with the parameters, the derived
// fields consistent with them (DmpModelProblem). It collects every problem and throws
// ScenarioError, each entry naming the file, the JSON pointer, what was expected and what
// was found.
#include <filesystem>
#include <string>

#include "core/dmp.hpp"
#include "core/dmp_report.hpp"
#include "scenarios/json_archive.hpp"

namespace valvesim {

inline constexpr const char* kDmpFormatName = "valvesim-dmp";
inline constexpr int kDmpFormatVersion = 2;

/// The model as a JSON document of the format above.
Json DmpModelToJson(const DmpModel& model, const std::string& comment = "");

/// The document as text: two-space indentation, arrays of numbers on one line each.
std::string DmpModelText(const DmpModel& model, const std::string& comment = "");

/// Reads a model from a parsed document; `source` names it in errors. Throws ScenarioError.
DmpModel DmpModelFromJson(const Json& j, const std::string& source);

/// Writes DmpModelText atomically. Throws std::runtime_error naming the file on I/O failure.
void SaveDmpModel(const std::filesystem::path& file, const DmpModel& model,
                  const std::string& comment = "");

/// The learning report as JSON (written beside a model as MODEL.report.json): every field
/// of DmpReport under its name, fit_rms keyed by pose column, and "verdict": "ok" or the
/// DmpReportProblem text.
Json DmpReportToJson(const DmpModel& model, const DmpReport& report);

/// Where the report of a model file goes: "dir/model.json" -> "dir/model.report.json".
std::filesystem::path DmpReportPath(const std::filesystem::path& model_file);

/// Reads `file` strictly. Throws ScenarioError (unreadable file, invalid JSON, wrong format or
/// version, missing or unknown keys, wrong shapes or types, an unusable model).
DmpModel LoadDmpModel(const std::filesystem::path& file);

}  // namespace valvesim
