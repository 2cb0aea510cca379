#include "app/staged_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "app/interrupt.hpp"
#include "scenarios/output_files.hpp"

namespace valvesim {
namespace {

namespace fs = std::filesystem;

// ".NAME.tmp<pid>" -> pid, or 0 when `entry` is not a staging folder of `name`.
pid_t StagingPid(const std::string& entry, const std::string& name) {
  const std::string prefix = "." + name + ".tmp";
  if (entry.size() <= prefix.size() || entry.compare(0, prefix.size(), prefix) != 0) return 0;
  pid_t pid = 0;
  for (std::size_t i = prefix.size(); i < entry.size(); ++i) {
    if (entry[i] < '0' || entry[i] > '9' || pid > 100000000) return 0;
    pid = pid * 10 + (entry[i] - '0');
  }
  return pid;
}

bool ProcessIsGone(pid_t pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }

void RemoveStaleStaging(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const pid_t pid = StagingPid(entry.path().filename().string(), name);
    if (pid > 0 && pid != ::getpid() && ProcessIsGone(pid)) fs::remove_all(entry.path(), ec);
  }
}

// An existing destination must be ours to replace.
void CheckReplaceable(const fs::path& destination, const StagedFolder::Owns& owns) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(destination, ec);
  if (st.type() == fs::file_type::not_found) return;
  if (st.type() != fs::file_type::directory) {
    throw OutputError("cannot write the output folder " + destination.string() +
                      ": it exists and is not a folder; choose another output folder");
  }
  for (const auto& entry : fs::directory_iterator(destination, ec)) {
    const std::string n = entry.path().filename().string();
    if (owns(n) || (n.front() == '.' && n.find(".tmp") != std::string::npos)) continue;
    throw OutputError("cannot write the output folder " + destination.string() + ": it holds \"" +
                      n +
                      "\", which is not an output of this command (the folder is replaced as a "
                      "whole); choose an empty or new folder, or an earlier result's");
  }
  if (ec) {
    throw OutputError("cannot read the output folder " + destination.string() + ": " +
                      ec.message());
  }
}

int ExchangeOrRename(const fs::path& from, const fs::path& to, bool* exchanged) {
  *exchanged = false;
  if (::rename(from.c_str(), to.c_str()) == 0) return 0;
  if (errno != ENOTEMPTY && errno != EEXIST) return errno;
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) != 0) {
    return errno;
  }
  *exchanged = true;
  return 0;
}

}  // namespace

bool IsRunOutputName(const std::string& name) {
  for (const char* n : {"metrics.json", "scenario.resolved.json", "trajectory.csv", "events.jsonl",
                        "timing.json", "model.json", "demos", "frames", "camera.avi"}) {
    if (name == n) return true;
  }
  return false;
}

bool IsDemosOutputName(const std::string& name) {
  if (name == "demos.json") return true;
  if (name.size() < 7 || name.compare(0, 5, "demo_") != 0) return false;
  const std::string rest = name.substr(5);
  const std::size_t digits = rest.find_first_not_of("0123456789");
  return digits > 0 && (digits == std::string::npos || rest.substr(digits) == ".csv");
}

StagedFolder::StagedFolder(fs::path destination, Owns owns) {
  if (destination.empty()) throw OutputError("the output folder is empty; give a folder name");
  destination_ = fs::absolute(destination).lexically_normal();
  if (!destination_.has_filename()) destination_ = destination_.parent_path();
  const fs::path parent = destination_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);  // "-o out/run" with no out/ yet
  CheckWritableFolder(parent, "the output folder " + destination_.string());
  CheckReplaceable(destination_, owns);
  const std::string name = destination_.filename().string();
  RemoveStaleStaging(parent, name);
  staging_ = TemporaryPathFor(destination_);
  fs::remove_all(staging_, ec);
  if (::mkdir(staging_.c_str(), 0755) != 0) {
    throw OutputError("cannot create the staging folder " + staging_.string() + ": " +
                      DescribeErrno(errno));
  }
}

StagedFolder::~StagedFolder() {
  if (published_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void StagedFolder::Publish() {
  int error_number = 0;
  bool exchanged = false;
  {
    DeferInterrupts defer;
    error_number = ExchangeOrRename(staging_, destination_, &exchanged);
    if (error_number == 0) published_ = true;
  }
  if (error_number != 0) {
    throw OutputError("cannot publish the output folder " + destination_.string() + ": " +
                      DescribeErrno(error_number));
  }
  if (exchanged) {  // the earlier result now sits at the staging name
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
  }
}

}  // namespace valvesim
