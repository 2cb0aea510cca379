#include "scenarios/output_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace valvesim {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const fs::path& path, const std::string& what, int error_number) {
  throw OutputError("cannot write " + path.string() + " (" + what +
                    "): " + DescribeErrno(error_number));
}

// Writes all of `content` to `fd`; returns 0 or the errno of the failure.
int WriteAll(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    content.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

}  // namespace

std::string DescribeErrno(int error_number) {
  std::string text = std::strerror(error_number);
  switch (error_number) {
    case ENOSPC:
    case EDQUOT:
      return text + ": free space on that file system, or write the output elsewhere";
    case EFBIG:
      return text + ": the file size limit (ulimit -f) or the file system's was reached";
    case EACCES:
    case EPERM:
    case EROFS:
      return text + ": choose a folder you may write";
    case ENOENT:
    case ENOTDIR:
      return text + ": create the folder first, or choose an existing one";
    case EISDIR:
      return text + ": a folder is in the way; give a file name";
    default:
      return text;
  }
}

fs::path TemporaryPathFor(const fs::path& destination) {
  std::string name = ".";
  name += destination.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  return destination.parent_path() / name;
}

void CheckWritableFolder(const fs::path& folder, const std::string& what) {
  const fs::path f = folder.empty() ? fs::path(".") : folder;
  std::error_code ec;
  const fs::file_status st = fs::status(f, ec);
  if (st.type() == fs::file_type::not_found) {
    throw OutputError("cannot write " + what + ": the folder " + f.string() +
                      " does not exist; create it first, or choose an existing one");
  }
  if (ec) throw OutputError("cannot write " + what + " in " + f.string() + ": " + ec.message());
  if (st.type() != fs::file_type::directory) {
    throw OutputError("cannot write " + what + ": " + f.string() + " is not a folder");
  }
  if (::access(f.c_str(), W_OK | X_OK) != 0) {
    throw OutputError("cannot write " + what + " in " + f.string() + ": " + DescribeErrno(errno));
  }
}

void CheckOutputFile(const fs::path& file, const std::string& what) {
  if (file.empty()) throw OutputError("cannot write " + what + ": the output path is empty");
  if (!file.has_filename()) {
    throw OutputError("cannot write " + what + ": " + file.string() +
                      " names a folder; give a file name");
  }
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (st.type() == fs::file_type::directory) {
    throw OutputError("cannot write " + what + ": " + file.string() +
                      " is a folder; give a file name");
  }
  if (ec && st.type() != fs::file_type::not_found) {
    throw OutputError("cannot write " + what + " to " + file.string() + ": " + ec.message());
  }
  if (st.type() != fs::file_type::not_found && st.type() != fs::file_type::regular) {
    throw OutputError("cannot write " + what + ": " + file.string() +
                      " is a device, pipe or socket; give a regular file name");
  }
  CheckWritableFolder(file.parent_path(), what + " " + file.string());
}

void CheckNotAnInput(const fs::path& file, const std::vector<fs::path>& inputs) {
  for (const fs::path& input : inputs) {
    std::error_code ec;
    if (!input.empty() && fs::equivalent(file, input, ec)) {
      throw OutputError("cannot write " + file.string() + ": it is an input of this command (" +
                        input.string() + "); choose another output");
    }
  }
}

void WriteFileAtomically(const fs::path& file, std::string_view content) {
  CheckOutputFile(file, "the file");
  const fs::path tmp = TemporaryPathFor(file);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) Fail(file, "creating " + tmp.filename().string(), errno);
  int error_number = WriteAll(fd, content);
  if (error_number == 0 && ::fsync(fd) != 0) error_number = errno;
  if (::close(fd) != 0 && error_number == 0) error_number = errno;
  if (error_number == 0 && ::rename(tmp.c_str(), file.c_str()) != 0) error_number = errno;
  if (error_number != 0) {
    ::unlink(tmp.c_str());
    Fail(file, "writing", error_number);
  }
}

}  // namespace valvesim
