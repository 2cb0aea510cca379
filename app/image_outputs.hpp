#pragma once
// Image inputs and outputs of the vision commands (template, render, detect): read with the
// limits and messages of app/input_checks.hpp, written atomically (app/atomic_file.hpp).
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>

namespace valvesim {

/// Checked before the work: the folders on the way are created, the file must be writable.
/// Throws OutputError.
void PrepareOutput(const std::filesystem::path& file, const std::string& what);

/// Encodes `image` as PNG and writes it atomically. Throws OutputError (UsageError when the
/// image cannot be encoded).
void WritePng(const std::filesystem::path& file, const cv::Mat& image);

/// ReadImageFile (app/input_checks.hpp) of at most max_side_px per side, as a UsageError
/// "cannot use the WHAT FILE: why" (exit 2).
cv::Mat ReadImage(const std::filesystem::path& file, const char* what, int max_side_px = 1 << 20);

}  // namespace valvesim
