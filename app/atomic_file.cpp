#include "app/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace valvesim {
namespace {

constexpr std::size_t kBufferBytes = std::size_t{1} << 16;

}  // namespace

AtomicFile::FdBuffer::FdBuffer(int fd) : fd_(fd), buffer_(new char[kBufferBytes]) {
  setp(buffer_.get(), buffer_.get() + kBufferBytes);
}

bool AtomicFile::FdBuffer::Flush() {
  const char* p = pbase();
  std::size_t left = static_cast<std::size_t>(pptr() - pbase());
  while (left > 0 && error_ == 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno != EINTR) error_ = errno;
      continue;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  setp(buffer_.get(), buffer_.get() + kBufferBytes);
  return error_ == 0;
}

AtomicFile::FdBuffer::int_type AtomicFile::FdBuffer::overflow(int_type ch) {
  if (!Flush()) return traits_type::eof();
  if (!traits_type::eq_int_type(ch, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(ch);
    pbump(1);
  }
  return traits_type::not_eof(ch);
}

std::streamsize AtomicFile::FdBuffer::xsputn(const char* s, std::streamsize n) {
  std::streamsize done = 0;
  while (done < n) {
    if (pptr() == epptr() && !Flush()) return done;
    const std::streamsize room = epptr() - pptr();
    const std::streamsize chunk = std::min(room, n - done);
    std::memcpy(pptr(), s + done, static_cast<std::size_t>(chunk));
    pbump(static_cast<int>(chunk));
    done += chunk;
  }
  return done;
}

AtomicFile::AtomicFile(std::filesystem::path destination)
    : destination_(std::move(destination)), temporary_(TemporaryPathFor(destination_)) {
  CheckOutputFile(destination_, "the output file");
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw OutputError("cannot write " + destination_.string() + " (creating its temporary " +
                      temporary_.filename().string() + "): " + DescribeErrno(errno));
  }
  buffer_ = std::make_unique<FdBuffer>(fd_);
  out_.rdbuf(buffer_.get());
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(temporary_.c_str());
}

void AtomicFile::Commit() {
  int error_number = buffer_->Flush() ? 0 : buffer_->error();
  if (error_number == 0 && ::fsync(fd_) != 0) error_number = errno;
  if (::close(fd_) != 0 && error_number == 0) error_number = errno;
  fd_ = -1;
  if (error_number == 0 && ::rename(temporary_.c_str(), destination_.c_str()) != 0) {
    error_number = errno;
  }
  if (error_number != 0) {
    throw OutputError("cannot write " + destination_.string() + ": " + DescribeErrno(error_number));
  }
  committed_ = true;
}

void WriteFileAtomic(const std::filesystem::path& destination, std::string_view content) {
  AtomicFile file(destination);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.Commit();
}

}  // namespace valvesim
