#include "app/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <stdexcept>
#include <system_error>

namespace valvesim {
namespace {

// ".name.tmp<pid>": hidden, beside the destination (same file system, so rename is atomic).
std::filesystem::path TemporaryFor(const std::filesystem::path& destination) {
  std::string name = ".";
  name += destination.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  return destination.parent_path() / name;
}

void SyncFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path destination)
    : destination_(std::move(destination)), temporary_(TemporaryFor(destination_)) {
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot create " + temporary_.string());
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void AtomicFile::Commit() {
  out_.flush();
  if (!out_) throw std::runtime_error("error while writing " + destination_.string());
  out_.close();
  SyncFile(temporary_);
  std::error_code ec;
  std::filesystem::rename(temporary_, destination_, ec);
  if (ec) throw std::runtime_error("cannot rename into " + destination_.string() + ": " + ec.message());
  committed_ = true;
}

void WriteFileAtomic(const std::filesystem::path& destination, std::string_view content) {
  AtomicFile file(destination);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.Commit();
}

}  // namespace valvesim
