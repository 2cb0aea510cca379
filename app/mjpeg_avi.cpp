#include "app/mjpeg_avi.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <string>

#include "scenarios/output_files.hpp"

namespace valvesim {
namespace {

// Sizes of the fixed part: RIFF, hdrl with avih and one strl, and the 'movi' list's header.
constexpr std::uint32_t kMainHeaderBytes = 56;    // avih
constexpr std::uint32_t kStreamHeaderBytes = 56;  // strh
constexpr std::uint32_t kFormatBytes = 40;        // strf: BITMAPINFOHEADER
constexpr std::uint32_t kStrlBytes = 4 + (8 + kStreamHeaderBytes) + (8 + kFormatBytes);
constexpr std::uint32_t kHdrlBytes = 4 + (8 + kMainHeaderBytes) + (8 + kStrlBytes);
constexpr std::uint32_t kHeaderBytes = 12 + (8 + kHdrlBytes) + 12;  // up to the first chunk
constexpr std::uint32_t kMoviFourccAt = kHeaderBytes - 4;           // idx1 offsets count from it
constexpr std::uint32_t kIndexEntryBytes = 16;
constexpr std::uint32_t kAvifHasIndex = 0x10;
constexpr std::uint32_t kAviifKeyframe = 0x10;

// Little-endian fields, appended to a header being built.
class Bytes {
 public:
  Bytes& Fourcc(const char (&code)[5]) {
    out_.append(code, 4);
    return *this;
  }
  Bytes& U32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out_.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
    return *this;
  }
  Bytes& U16(std::uint16_t v) {
    out_.push_back(static_cast<char>(v & 0xFF));
    out_.push_back(static_cast<char>(v >> 8));
    return *this;
  }
  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

struct HeaderCounts {
  std::uint32_t frames = 0;
  std::uint32_t max_chunk_bytes = 0;  // the largest JPEG, the reader's suggested buffer
  std::uint32_t movi_bytes = 0;       // the 'movi' list's content after its fourcc
  std::uint32_t file_bytes = 0;
};

std::string HeaderBytes(int width_px, int height_px, std::uint32_t period_us,
                        const HeaderCounts& n) {
  const std::uint32_t w = static_cast<std::uint32_t>(width_px);
  const std::uint32_t h = static_cast<std::uint32_t>(height_px);
  // rate / scale = 1e6 / period_us Hz, in lowest terms (10 Hz: 10 / 1).
  const std::uint32_t gcd = std::gcd(std::uint32_t{1000000}, period_us);
  const double bytes_per_s = 1e6 / period_us * n.max_chunk_bytes;
  Bytes b;
  b.Fourcc("RIFF").U32(n.file_bytes - 8).Fourcc("AVI ");
  b.Fourcc("LIST").U32(kHdrlBytes).Fourcc("hdrl");
  b.Fourcc("avih").U32(kMainHeaderBytes);
  b.U32(period_us).U32(static_cast<std::uint32_t>(std::min(bytes_per_s, 4294967295.0)));
  b.U32(0).U32(kAvifHasIndex).U32(n.frames).U32(0).U32(1).U32(n.max_chunk_bytes);
  b.U32(w).U32(h).U32(0).U32(0).U32(0).U32(0);
  b.Fourcc("LIST").U32(kStrlBytes).Fourcc("strl");
  b.Fourcc("strh").U32(kStreamHeaderBytes).Fourcc("vids").Fourcc("MJPG");
  b.U32(0).U16(0).U16(0).U32(0);  // flags, priority, language, initial
  b.U32(period_us / gcd).U32(1000000 / gcd).U32(0).U32(n.frames);  // scale, rate, start, length
  b.U32(n.max_chunk_bytes).U32(0xFFFFFFFF).U32(0);                 // buffer, quality, sample
  b.U16(0).U16(0).U16(static_cast<std::uint16_t>(w)).U16(static_cast<std::uint16_t>(h));
  b.Fourcc("strf").U32(kFormatBytes).U32(kFormatBytes).U32(w).U32(h).U16(1).U16(24);
  b.Fourcc("MJPG").U32(w * h * 3).U32(0).U32(0).U32(0).U32(0);
  b.Fourcc("LIST").U32(n.movi_bytes + 4).Fourcc("movi");
  return b.str();
}

[[noreturn]] void InternalError(const char* what) {
  std::fprintf(stderr, "valvesim: internal error: %s\n", what);
  std::abort();
}

}  // namespace

MjpegAviFile::MjpegAviFile(const std::filesystem::path& path, std::filesystem::path shown_as,
                           int width_px, int height_px, double rate_hz)
    : shown_as_(std::move(shown_as)), width_px_(width_px), height_px_(height_px) {
  if (width_px < 1 || width_px > 32767 || height_px < 1 || height_px > 32767) {
    InternalError("an AVI frame size outside [1, 32767] px");
  }
  const double period_us = std::round(1e6 / rate_hz);
  if (!(period_us >= 1.0 && period_us <= 4294967295.0)) {
    InternalError("an AVI rate outside [2.4e-4, 1e6] Hz");
  }
  period_us_ = static_cast<std::uint32_t>(period_us);
  file_ = std::fopen(path.c_str(), "wbe");
  if (file_ == nullptr) {
    throw OutputError("cannot write " + shown_as_.string() + " (creating its temporary " +
                      path.filename().string() + "): " + DescribeErrno(errno));
  }
  const std::string header = HeaderBytes(width_px_, height_px_, period_us_, HeaderCounts{});
  Write(header.data(), header.size());
}

MjpegAviFile::~MjpegAviFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void MjpegAviFile::Fail(int error_number) const {
  throw OutputError("cannot write " + shown_as_.string() + ": " + DescribeErrno(error_number));
}

void MjpegAviFile::Write(const void* data, std::size_t bytes) {
  errno = 0;
  if (std::fwrite(data, 1, bytes, file_) != bytes) Fail(errno != 0 ? errno : EIO);
  end_bytes_ += bytes;
}

void MjpegAviFile::AddFrame(std::span<const unsigned char> jpeg) {
  if (file_ == nullptr) InternalError("a video frame after the AVI file was finished");
  const std::uint64_t padded = jpeg.size() + (jpeg.size() & 1);
  const std::uint64_t index_bytes = 8 + kIndexEntryBytes * (chunk_offsets_.size() + 1);
  if (end_bytes_ + 8 + padded + index_bytes > kMaxFileBytes) {
    throw OutputError("cannot write " + shown_as_.string() + ": the video would pass 2 GiB, " +
                      "the most an AVI file holds (shorten sim.duration_s, lower camera.rate_hz " +
                      "or the camera's size, or leave output.video off)");
  }
  const auto size = static_cast<std::uint32_t>(jpeg.size());
  chunk_offsets_.push_back(static_cast<std::uint32_t>(end_bytes_ - kMoviFourccAt));
  jpeg_bytes_.push_back(size);
  if (size > max_chunk_bytes_) max_chunk_bytes_ = size;
  const std::string chunk_header = Bytes().Fourcc("00dc").U32(size).str();
  Write(chunk_header.data(), chunk_header.size());
  Write(jpeg.data(), jpeg.size());
  if (padded != jpeg.size()) Write("", 1);
}

void MjpegAviFile::Finish() {
  if (file_ == nullptr) InternalError("an AVI file finished twice");
  HeaderCounts counts;
  counts.frames = static_cast<std::uint32_t>(chunk_offsets_.size());
  counts.max_chunk_bytes = max_chunk_bytes_;
  counts.movi_bytes = static_cast<std::uint32_t>(end_bytes_ - kHeaderBytes);
  Bytes index;
  index.Fourcc("idx1").U32(kIndexEntryBytes * counts.frames);
  for (std::size_t k = 0; k < chunk_offsets_.size(); ++k) {
    index.Fourcc("00dc").U32(kAviifKeyframe).U32(chunk_offsets_[k]).U32(jpeg_bytes_[k]);
  }
  Write(index.str().data(), index.str().size());
  counts.file_bytes = static_cast<std::uint32_t>(end_bytes_);
  const std::string header = HeaderBytes(width_px_, height_px_, period_us_, counts);
  if (std::fseek(file_, 0, SEEK_SET) != 0) Fail(errno);
  Write(header.data(), header.size());
  int error_number = 0;
  if (std::fflush(file_) != 0 || ::fsync(::fileno(file_)) != 0) error_number = errno;
  if (std::fclose(file_) != 0 && error_number == 0) error_number = errno;
  file_ = nullptr;
  if (error_number != 0) Fail(error_number);
}

}  // namespace valvesim
