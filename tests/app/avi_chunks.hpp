#pragma once
// Reads back the layout app/mjpeg_avi.hpp writes, field by field, for the tests: the header's
// counts, every '00dc' chunk of the 'movi' list (with its padding) and the idx1 entries.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace valvesim::testing {

struct AviChunk {
  std::size_t data_at = 0;  // file offset of the chunk's data
  std::uint32_t bytes = 0;  // its size field (unpadded)
};

struct AviIndexEntry {
  std::string id;
  std::uint32_t flags = 0, offset = 0, bytes = 0;
};

struct AviLayout {
  std::uint32_t riff_bytes = 0, period_us = 0, total_frames = 0, width_px = 0, height_px = 0;
  std::string stream_type, handler, compression;
  std::uint32_t scale = 0, rate = 0, length = 0;
  std::size_t movi_fourcc_at = 0;
  std::vector<AviChunk> chunks;
  std::vector<AviIndexEntry> index;
  bool padding_is_zero = true;
};

inline std::uint32_t U32At(const std::string& f, std::size_t at) {
  if (at + 4 > f.size()) {
    ADD_FAILURE() << "read past the end at " << at;
    return 0;
  }
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(f[at + k]);
  return v;
}

/// The layout of `file`, with a test failure for anything not where it should be.
inline AviLayout ParseAvi(const std::string& f) {
  AviLayout a;
  EXPECT_EQ(f.substr(0, 4), "RIFF");
  EXPECT_EQ(f.substr(8, 4), "AVI ");
  a.riff_bytes = U32At(f, 4);
  EXPECT_EQ(f.substr(12, 4), "LIST");
  EXPECT_EQ(f.substr(20, 8), "hdrlavih");
  const std::size_t avih = 32;  // avih's data
  a.period_us = U32At(f, avih);
  a.total_frames = U32At(f, avih + 16);
  a.width_px = U32At(f, avih + 32);
  a.height_px = U32At(f, avih + 36);
  EXPECT_EQ(f.substr(avih + 56, 4), "LIST");
  EXPECT_EQ(f.substr(avih + 64, 8), "strlstrh");
  const std::size_t strh = avih + 76;
  a.stream_type = f.substr(strh, 4);
  a.handler = f.substr(strh + 4, 4);
  a.scale = U32At(f, strh + 20);
  a.rate = U32At(f, strh + 24);
  a.length = U32At(f, strh + 32);
  EXPECT_EQ(f.substr(strh + 56, 4), "strf");
  a.compression = f.substr(strh + 64 + 16, 4);
  const std::size_t movi = strh + 56 + 8 + 40;
  EXPECT_EQ(f.substr(movi, 4), "LIST");
  EXPECT_EQ(f.substr(movi + 8, 4), "movi");
  a.movi_fourcc_at = movi + 8;
  const std::size_t movi_end = movi + 8 + U32At(f, movi + 4);
  for (std::size_t at = movi + 12; at + 8 <= movi_end && at + 8 <= f.size();) {
    EXPECT_EQ(f.substr(at, 4), "00dc") << "at " << at;
    const AviChunk c{at + 8, U32At(f, at + 4)};
    a.chunks.push_back(c);
    at = c.data_at + c.bytes;
    if (c.bytes % 2 == 1) {
      a.padding_is_zero = a.padding_is_zero && at < f.size() && f[at] == '\0';
      ++at;
    }
  }
  EXPECT_EQ(f.substr(movi_end, 4), "idx1");
  const std::uint32_t index_bytes = U32At(f, movi_end + 4);
  EXPECT_EQ(movi_end + 8 + index_bytes, f.size());
  for (std::size_t at = movi_end + 8; at + 16 <= f.size(); at += 16) {
    a.index.push_back({f.substr(at, 4), U32At(f, at + 4), U32At(f, at + 8), U32At(f, at + 12)});
  }
  return a;
}

}  // namespace valvesim::testing
