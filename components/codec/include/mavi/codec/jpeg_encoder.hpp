#pragma once
// rgb8 to JPEG through libturbojpeg, straight from RGB (its colour conversion to YCbCr is part of
// the encode, fused with the downsampling: no cvtColor pass, no BGR copy).
//
// One encoder keeps its libturbojpeg handle and an output buffer of the worst-case size for the
// last picture size (tjBufSize) across frames, so a steady stream allocates nothing inside the
// encode; the bytes are then copied into the caller's vector, whose storage is reused when its
// capacity suffices (a vector handed in empty, such as a fresh message's, gets one allocation of
// the exact size). Not thread-safe: one encoder per thread.
#include <cstdint>
#include <span>
#include <vector>

#include "mavi/codec/jpeg_result.hpp"

namespace mavi::codec {

// Chroma subsampling. 4:2:0 by default: the chroma planes at a quarter of the pixels, as every
// video codec and camera MJPEG stream does; the eye resolves colour edges far more coarsely than
// brightness, and it is the fastest to encode and decode and the smallest.
enum class ChromaSubsampling { k444, k422, k420 };

struct JpegEncoderOptions {
  int quality = 90;  // 1 (worst) .. 100 (best), libjpeg's scale
  ChromaSubsampling subsampling = ChromaSubsampling::k420;
};

class JpegEncoder {
 public:
  // Throws std::invalid_argument for a quality outside 1..100, std::runtime_error when
  // libturbojpeg cannot make a handle (out of memory).
  explicit JpegEncoder(JpegEncoderOptions options = {});
  ~JpegEncoder();
  JpegEncoder(JpegEncoder&& other) noexcept;
  JpegEncoder& operator=(JpegEncoder&& other) noexcept;
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  // Same checks as the constructor.
  void set_options(const JpegEncoderOptions& options);
  const JpegEncoderOptions& options() const { return options_; }

  // Encodes `rgb` (rgb8, rows packed top to bottom: width · height · 3 bytes) into `out`, which
  // holds exactly the JPEG afterwards. On failure `out` is left empty and the result says why
  // (kBadImage: sizes that do not match or lie outside 1..65500 px).
  JpegResult encode(std::span<const std::uint8_t> rgb, int width, int height,
                    std::vector<std::uint8_t>& out);

 private:
  void release();

  JpegEncoderOptions options_;
  void* handle_ = nullptr;           // tjhandle
  unsigned char* buffer_ = nullptr;  // tjAlloc'd, worst case for the last size
  unsigned long buffer_size_ = 0;
};

}  // namespace mavi::codec
