#pragma once
// An output folder published as a whole, or not at all (docs: README "Outputs").
//
// A command writes everything into a hidden staging folder beside the destination,
// ".NAME.tmp<pid>", then Publish() puts it in the destination's place in one atomic rename:
// rename(2) when NAME does not exist, renameat2(RENAME_EXCHANGE) when it does (the earlier
// result then sits at the staging name and is removed). At every instant NAME is either the
// complete earlier result or the complete new one, never a mix, so an aggregator reading
// NAME/metrics.json can trust the folder. A command that fails or is interrupted removes its
// staging folder (destructor); one killed outright (SIGKILL) leaves it, and the next
// StagedFolder for the same destination removes it (its process is gone).
//
// Only a folder this command writes is ever replaced: an existing destination must be empty
// or hold nothing but names `owns` accepts (an earlier result of the same command).
#include <filesystem>
#include <functional>
#include <string>

namespace valvesim {

class StagedFolder {
 public:
  using Owns = std::function<bool(const std::string& name)>;

  /// Checks the destination (see above) and its parent folder (writable; created when
  /// missing), removes staging folders left by dead processes, creates the staging folder.
  /// Throws OutputError naming the path, what is wrong and what to do.
  StagedFolder(std::filesystem::path destination, Owns owns);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Where the command writes its outputs until Publish().
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& destination() const { return destination_; }

  /// Makes the staged content the destination, atomically; SIGINT/SIGTERM wait until it is
  /// done. Throws OutputError (the staging folder is then removed, the destination untouched).
  void Publish();

 private:
  std::filesystem::path destination_;
  std::filesystem::path staging_;
  bool published_ = false;
};

/// The names `valvesim run` writes in its output folder.
bool IsRunOutputName(const std::string& name);
/// The names `valvesim demos` writes: demos.json, demo_NN.csv, demo_NN/.
bool IsDemosOutputName(const std::string& name);

}  // namespace valvesim
