#pragma once
// Output files that appear whole or not at all (scenarios/output_files.hpp). An AtomicFile
// streams into a hidden temporary beside its destination; Commit() flushes, syncs and renames
// it into place. A file that is never committed (error, exception, interrupted run) is
// removed, and an earlier result at the destination is left untouched. Every failure of the
// file system (disk full, file size limit, a folder that went away) is an OutputError naming
// the file and the system's reason (exit 2).
#include <filesystem>
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>

#include "scenarios/output_files.hpp"

namespace valvesim {

class AtomicFile {
 public:
  /// Creates the temporary. Throws OutputError.
  explicit AtomicFile(std::filesystem::path destination);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Makes the content visible at the destination. Throws OutputError on any I/O failure.
  void Commit();
  const std::filesystem::path& destination() const { return destination_; }

 private:
  // Buffered writes to a file descriptor, keeping the errno of the first failure.
  class FdBuffer final : public std::streambuf {
   public:
    explicit FdBuffer(int fd);
    int error() const { return error_; }
    bool Flush();

   protected:
    int_type overflow(int_type ch) override;
    std::streamsize xsputn(const char* s, std::streamsize n) override;
    int sync() override { return Flush() ? 0 : -1; }

   private:
    int fd_;
    int error_ = 0;
    std::unique_ptr<char[]> buffer_;
  };

  std::filesystem::path destination_;
  std::filesystem::path temporary_;
  int fd_ = -1;
  std::unique_ptr<FdBuffer> buffer_;
  std::ostream out_{nullptr};
  bool committed_ = false;
};

/// Writes `content` to `destination` atomically. Throws OutputError.
void WriteFileAtomic(const std::filesystem::path& destination, std::string_view content);

}  // namespace valvesim
