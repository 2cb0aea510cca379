#pragma once
// An MJPEG AVI file (AVI 1.0): one video stream ('vids', handler 'MJPG') whose frames are whole
// JPEG images, each in its own '00dc' chunk, with an 'idx1' index; any player and OpenCV's own
// reader open it. Layout (RIFF, little-endian, sizes in bytes):
//
//   RIFF 'AVI '
//     LIST 'hdrl'  avih (56: period, counts, size)
//                  LIST 'strl'  strh (56: rate = dwRate / dwScale Hz, frames)
//                               strf (40: BITMAPINFOHEADER, 'MJPG')
//     LIST 'movi'  '00dc' chunks, an odd size padded with one zero byte
//     idx1         16 bytes a frame: '00dc', keyframe, offset from the 'movi' fourcc, JPEG size
//
// Written in order with stdio: the header with zero counts, the frames as they come, the index,
// then the header again with the counts. Every write is checked: the first failure (a full disk,
// a file size limit) throws an OutputError naming the file and the system's reason. The file is
// at most kMaxFileBytes (what 32-bit readers, OpenCV's among them, can seek in).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <vector>

namespace valvesim {

class MjpegAviFile {
 public:
  static constexpr std::uint64_t kMaxFileBytes = (std::uint64_t{1} << 31) - 1;

  /// Creates (or truncates) `path`; errors name `shown_as` (the destination of a temporary).
  /// width_px, height_px in [1, 32767]; rate_hz > 0, the playback rate, stored exactly when its
  /// period is a whole number of microseconds (every camera rate that divides a 1 kHz step).
  /// Throws OutputError when the file cannot be created.
  MjpegAviFile(const std::filesystem::path& path, std::filesystem::path shown_as, int width_px,
               int height_px, double rate_hz);
  /// Closes the file if Finish did not; removing it is the owner's job.
  ~MjpegAviFile();
  MjpegAviFile(const MjpegAviFile&) = delete;
  MjpegAviFile& operator=(const MjpegAviFile&) = delete;

  /// Appends one frame, a whole JPEG image of width_px x height_px. Throws OutputError when the
  /// write fails or the file would pass kMaxFileBytes.
  void AddFrame(std::span<const unsigned char> jpeg);

  /// Writes the index and the final header, flushes, syncs and closes. Throws OutputError.
  void Finish();

  std::int64_t frames() const { return static_cast<std::int64_t>(chunk_offsets_.size()); }

 private:
  void Write(const void* data, std::size_t bytes);
  [[noreturn]] void Fail(int error_number) const;

  std::filesystem::path shown_as_;
  std::FILE* file_ = nullptr;
  int width_px_;
  int height_px_;
  std::uint32_t period_us_;
  std::uint64_t end_bytes_ = 0;  // bytes written so far
  std::uint32_t max_chunk_bytes_ = 0;
  std::vector<std::uint32_t> chunk_offsets_;  // from the 'movi' fourcc, one a frame
  std::vector<std::uint32_t> jpeg_bytes_;     // unpadded, one a frame
};

}  // namespace valvesim
