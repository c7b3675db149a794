#pragma once
// JPEG to rgb8 through libturbojpeg, straight into RGB (no BGR image, no cvtColor pass), into a
// buffer the caller keeps across frames.
//
// The header is read first: the picture's size is checked against the limits before any memory is
// sized for it (a 40-byte file may claim 65500 × 65500 px), and the caller's vector is resized to
// width · height · 3, which reuses its storage whenever the size is steady. The libturbojpeg handle
// is kept across frames. Anything malformed (empty, not a JPEG, damaged or cut short, a kind not
// taken) is a JpegResult with a sentence, never a crash; libjpeg's warnings (cut-short data among
// them) count as failures too, as the picture they leave is partly grey. Progressive JPEGs are
// held to libturbojpeg's scan limit (TJFLAG_LIMITSCANS), which guards against the many-scan
// denial of service. Not thread-safe: one decoder per thread.
#include <cstdint>
#include <span>
#include <vector>

#include "mavi/codec/jpeg_result.hpp"

namespace mavi::codec {

// The largest picture taken, px; the cameras' own parameters stop at 4096 × 4096.
struct JpegDecoderLimits {
  int max_width = 4096;
  int max_height = 4096;
};

class JpegDecoder {
 public:
  // Throws std::invalid_argument for limits below 1 px, std::runtime_error when libturbojpeg
  // cannot make a handle (out of memory).
  explicit JpegDecoder(JpegDecoderLimits limits = {});
  ~JpegDecoder();
  JpegDecoder(JpegDecoder&& other) noexcept;
  JpegDecoder& operator=(JpegDecoder&& other) noexcept;
  JpegDecoder(const JpegDecoder&) = delete;
  JpegDecoder& operator=(const JpegDecoder&) = delete;

  const JpegDecoderLimits& limits() const { return limits_; }

  // The picture's size from its header alone, with every check decode() makes before decoding.
  JpegResult read_header(std::span<const std::uint8_t> jpeg);

  // Decodes `jpeg` into `rgb` (rgb8, rows packed top to bottom), resized to width · height · 3.
  // On a failure found in the header `rgb` is untouched; on one found in the data after it `rgb`
  // has the picture's size and partly decoded contents, so a caller that must keep its previous
  // picture decodes into a spare buffer and swaps.
  JpegResult decode(std::span<const std::uint8_t> jpeg, std::vector<std::uint8_t>& rgb);

 private:
  void renew_handle();

  JpegDecoderLimits limits_;
  void* handle_ = nullptr;  // tjhandle
};

}  // namespace mavi::codec
