#pragma once
// Output files that appear whole or not at all. An AtomicFile streams into a hidden temporary
// beside its destination; Commit() flushes, syncs and renames it into place. A file that is
// never committed (error, exception, interrupted run) is removed, and an earlier result at the
// destination is left untouched.
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace valvesim {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path destination);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Makes the content visible at the destination. Throws std::runtime_error on I/O failure.
  void Commit();
  const std::filesystem::path& destination() const { return destination_; }

 private:
  std::filesystem::path destination_;
  std::filesystem::path temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `content` to `destination` atomically.
void WriteFileAtomic(const std::filesystem::path& destination, std::string_view content);

}  // namespace valvesim
