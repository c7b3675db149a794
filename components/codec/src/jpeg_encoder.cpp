#include "mavi/codec/jpeg_encoder.hpp"

#include <turbojpeg.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace mavi::codec {
namespace {

// The largest side a JPEG's header can carry (libjpeg's JPEG_MAX_DIMENSION).
constexpr int kMaxDimension = 65500;

int tj_subsampling(ChromaSubsampling s) {
  switch (s) {
    case ChromaSubsampling::k444:
      return TJSAMP_444;
    case ChromaSubsampling::k422:
      return TJSAMP_422;
    case ChromaSubsampling::k420:
      break;
  }
  return TJSAMP_420;
}

void check(const JpegEncoderOptions& options) {
  if (options.quality < 1 || options.quality > 100)
    throw std::invalid_argument("JPEG quality " + std::to_string(options.quality) +
                                " is outside 1..100");
}

JpegResult failure(JpegError error, std::string message) {
  JpegResult r;
  r.error = error;
  r.message = std::move(message);
  return r;
}

}  // namespace

JpegEncoder::JpegEncoder(JpegEncoderOptions options) : options_(options) {
  check(options_);
  handle_ = tjInitCompress();
  if (!handle_)
    throw std::runtime_error(std::string("libturbojpeg: no compressor: ") +
                             tjGetErrorStr2(nullptr));
}

JpegEncoder::~JpegEncoder() { release(); }

JpegEncoder::JpegEncoder(JpegEncoder&& other) noexcept
    : options_(other.options_),
      handle_(std::exchange(other.handle_, nullptr)),
      buffer_(std::exchange(other.buffer_, nullptr)),
      buffer_size_(std::exchange(other.buffer_size_, 0)) {}

JpegEncoder& JpegEncoder::operator=(JpegEncoder&& other) noexcept {
  if (this != &other) {
    release();
    options_ = other.options_;
    handle_ = std::exchange(other.handle_, nullptr);
    buffer_ = std::exchange(other.buffer_, nullptr);
    buffer_size_ = std::exchange(other.buffer_size_, 0);
  }
  return *this;
}

void JpegEncoder::release() {
  if (buffer_) tjFree(buffer_);
  if (handle_) tjDestroy(handle_);
  buffer_ = nullptr;
  buffer_size_ = 0;
  handle_ = nullptr;
}

void JpegEncoder::set_options(const JpegEncoderOptions& options) {
  check(options);
  options_ = options;
}

JpegResult JpegEncoder::encode(std::span<const std::uint8_t> rgb, int width, int height,
                               std::vector<std::uint8_t>& out) {
  out.clear();
  if (width < 1 || height < 1 || width > kMaxDimension || height > kMaxDimension)
    return failure(JpegError::kBadImage, "a picture of " + std::to_string(width) + " x " +
                                             std::to_string(height) +
                                             " px: JPEG takes 1..65500 px a side");
  const std::size_t expected = static_cast<std::size_t>(width) * height * 3;
  if (rgb.size() != expected)
    return failure(JpegError::kBadImage, "an rgb8 picture of " + std::to_string(width) + " x " +
                                             std::to_string(height) + " px has " +
                                             std::to_string(expected) + " bytes, not " +
                                             std::to_string(rgb.size()));
  const int subsampling = tj_subsampling(options_.subsampling);
  // The worst case for this size, so that libturbojpeg never reallocates (TJFLAG_NOREALLOC): the
  // buffer is made once for a steady size, and only grows.
  const unsigned long bound = tjBufSize(width, height, subsampling);
  if (bound == static_cast<unsigned long>(-1))
    return failure(JpegError::kEncodeFailed,
                   std::string("libturbojpeg: ") + tjGetErrorStr2(nullptr));
  if (bound > buffer_size_) {
    if (buffer_) tjFree(buffer_);
    buffer_ = tjAlloc(static_cast<int>(bound));
    buffer_size_ = buffer_ ? bound : 0;
    if (!buffer_) return failure(JpegError::kEncodeFailed, "no memory for the JPEG buffer");
  }
  unsigned long size = buffer_size_;
  if (tjCompress2(handle_, rgb.data(), width, width * 3, height, TJPF_RGB, &buffer_, &size,
                  subsampling, options_.quality, TJFLAG_NOREALLOC) != 0)
    return failure(JpegError::kEncodeFailed,
                   std::string("libturbojpeg: ") + tjGetErrorStr2(handle_));
  out.assign(buffer_, buffer_ + size);
  JpegResult r;
  r.width = width;
  r.height = height;
  return r;
}

}  // namespace mavi::codec
