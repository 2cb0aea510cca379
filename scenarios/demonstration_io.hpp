#pragma once
// Demonstration files: CSV, one row per sample of the pose of E in the valve frame V
// (docs/demonstration_format.md; the struct is core/demonstration.hpp):
//
//   # comment lines start with '#'; blank lines are ignored
//   t_s,x_VE_V_m,y_VE_V_m,z_VE_V_m,roll_VE_rad,pitch_VE_rad,yaw_VE_rad
//   0,0.25,-0.15,-0.45,0.3,-0.25,2.8
//   ...
//
// Reading is strict: the header must be exactly that, every row has 7 finite numbers, time
// increases strictly, and there are at least 2 rows. Each problem is reported as a
// ScenarioError naming the file, the line and column, what was expected and what was found.
// Angles are read as written (learning unwraps them; see core/dmp.hpp).
#include <filesystem>
#include <string>
#include <string_view>

#include "core/demonstration.hpp"

namespace valvesim {

/// Hard limits of a demonstration file, checked as it is read (files are also at most
/// kMaxInputFileBytes, scenarios/scenario_io.hpp):
///  - its duration (last time minus first): an hour, 24 times the pilot's timeout; learning and
///    `learn`'s summary rollout step through it at the control rate;
///  - |position| per axis: 100 m, far beyond any arm's reach of the valve;
///  - |angle|: 1000 rad (159 turns, unwrapped); |time|: 1e6 s.
/// Bounded values keep the least squares of learning finite (squares of 1e300 overflow).
inline constexpr double kMaxDemonstrationDuration_s = 3600.0;
inline constexpr double kMaxDemonstrationPosition_m = 100.0;
inline constexpr double kMaxDemonstrationAngle_rad = 1000.0;
inline constexpr double kMaxDemonstrationTime_s = 1e6;

/// The header row, without line end.
inline constexpr std::string_view kDemonstrationCsvHeader =
    "t_s,x_VE_V_m,y_VE_V_m,z_VE_V_m,roll_VE_rad,pitch_VE_rad,yaw_VE_rad";

/// Reads `file`; the result's `source` is the path as given. Throws ScenarioError (file, line,
/// column, expected, got) on unreadable or malformed input.
Demonstration ReadDemonstrationCsv(const std::filesystem::path& file);

/// Parses CSV text; `source` names it in errors and becomes the result's `source`.
/// Throws ScenarioError.
Demonstration ParseDemonstrationCsv(std::string_view text, const std::string& source);

/// The CSV text of `d`: a comment naming the format (and d.source, if any), the header, then
/// one row per sample with the shortest decimal form that reads back to the same double.
/// Throws std::invalid_argument if DemonstrationProblem(d) is not "".
std::string DemonstrationCsvText(const Demonstration& d);

/// Writes DemonstrationCsvText(d) to `file` atomically. Throws std::invalid_argument for a
/// malformed `d`, OutputError (scenarios/output_files.hpp, naming the file) on I/O failure.
void WriteDemonstrationCsv(const std::filesystem::path& file, const Demonstration& d);

/// Writes `text` to a hidden temporary beside `file`, then renames it into place, so readers
/// see the old content or the new, never a part (WriteFileAtomically). Throws OutputError.
void WriteTextFileAtomic(const std::filesystem::path& file, std::string_view text);

}  // namespace valvesim
