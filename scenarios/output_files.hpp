#pragma once
// Output files that appear whole or not at all, and the errors of writing them.
//
// Every file valvesim writes is first written to a hidden temporary beside its destination
// (".NAME.tmp<pid>", same folder, so the final rename is atomic), flushed and synced, then
// renamed into place: a reader sees the old content or the new one, never a part. Whatever
// the file system refuses (a missing or read-only folder, a folder where the file should be,
// a full disk) is an OutputError naming the path, the system's reason and what to do: the
// user's or the machine's problem, exit 2, never an internal error.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace valvesim {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The system's reason for `error_number` (strerror), with a hint for the usual cases
/// ("No space left on device: free space on that file system or write elsewhere").
std::string DescribeErrno(int error_number);

/// The hidden temporary beside `destination` that this process writes: ".NAME.tmp<pid>".
std::filesystem::path TemporaryPathFor(const std::filesystem::path& destination);

/// Throws OutputError unless `file` can be created or replaced: not empty, not a folder, in an
/// existing folder this process may write. `what` names the output ("the model file", ...).
void CheckOutputFile(const std::filesystem::path& file, const std::string& what);

/// Throws OutputError unless `folder` is an existing folder this process may write.
void CheckWritableFolder(const std::filesystem::path& folder, const std::string& what);

/// Throws OutputError when `file` is one of `inputs` (the same file by another name too):
/// writing it would destroy what the command reads.
void CheckNotAnInput(const std::filesystem::path& file,
                     const std::vector<std::filesystem::path>& inputs);

/// Writes `content` to `file` atomically (see above). Throws OutputError.
void WriteFileAtomically(const std::filesystem::path& file, std::string_view content);

}  // namespace valvesim
