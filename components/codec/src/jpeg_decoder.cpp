#include "mavi/codec/jpeg_decoder.hpp"

#include <turbojpeg.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace mavi::codec {
namespace {

JpegResult failure(JpegError error, std::string message) {
  JpegResult r;
  r.error = error;
  r.message = std::move(message);
  return r;
}

}  // namespace

// libturbojpeg 2.1's tjDecompressHeader3 returns from a libjpeg error without aborting the
// decompressor: the handle stays mid-header, and every later call fails ("Bogus Huffman table
// definition" for a good picture). So after any failure the handle is made anew; a bad picture is
// rare, the steady stream never gets here.
void JpegDecoder::renew_handle() {
  if (handle_) tjDestroy(handle_);
  handle_ = tjInitDecompress();
}

JpegDecoder::JpegDecoder(JpegDecoderLimits limits) : limits_(limits) {
  if (limits_.max_width < 1 || limits_.max_height < 1)
    throw std::invalid_argument("JPEG decoder limits of " + std::to_string(limits_.max_width) +
                                " x " + std::to_string(limits_.max_height) +
                                " px: both must be at least 1");
  handle_ = tjInitDecompress();
  if (!handle_)
    throw std::runtime_error(std::string("libturbojpeg: no decompressor: ") +
                             tjGetErrorStr2(nullptr));
}

JpegDecoder::~JpegDecoder() {
  if (handle_) tjDestroy(handle_);
}

JpegDecoder::JpegDecoder(JpegDecoder&& other) noexcept
    : limits_(other.limits_), handle_(std::exchange(other.handle_, nullptr)) {}

JpegDecoder& JpegDecoder::operator=(JpegDecoder&& other) noexcept {
  if (this != &other) {
    if (handle_) tjDestroy(handle_);
    limits_ = other.limits_;
    handle_ = std::exchange(other.handle_, nullptr);
  }
  return *this;
}

JpegResult JpegDecoder::read_header(std::span<const std::uint8_t> jpeg) {
  if (jpeg.empty()) return failure(JpegError::kEmptyInput, "an empty JPEG (no bytes)");
  if (!handle_) renew_handle();
  if (!handle_) return failure(JpegError::kNotJpeg, "not decoded: libturbojpeg has no memory");
  int width = 0, height = 0, subsampling = 0, colorspace = 0;
  if (tjDecompressHeader3(handle_, jpeg.data(), jpeg.size(), &width, &height, &subsampling,
                          &colorspace) != 0) {
    JpegResult r = failure(JpegError::kNotJpeg, "not a JPEG (" + std::to_string(jpeg.size()) +
                                                    " bytes): " + tjGetErrorStr2(handle_));
    renew_handle();
    return r;
  }
  // A tables-only stream (or a start-of-image marker and nothing more) parses as a header of no
  // picture.
  if (width < 1 || height < 1)
    return failure(JpegError::kNotJpeg, "not a JPEG picture (" + std::to_string(jpeg.size()) +
                                            " bytes): a header of " + std::to_string(width) +
                                            " x " + std::to_string(height) + " px");
  if (colorspace == TJCS_CMYK || colorspace == TJCS_YCCK)
    return failure(JpegError::kUnsupported, "a CMYK JPEG: only YCbCr, RGB and grey are taken");
  if (width > limits_.max_width || height > limits_.max_height)
    return failure(JpegError::kTooLarge, "a JPEG of " + std::to_string(width) + " x " +
                                             std::to_string(height) + " px, beyond the limit of " +
                                             std::to_string(limits_.max_width) + " x " +
                                             std::to_string(limits_.max_height));
  JpegResult r;
  r.width = width;
  r.height = height;
  return r;
}

JpegResult JpegDecoder::decode(std::span<const std::uint8_t> jpeg, std::vector<std::uint8_t>& rgb) {
  JpegResult r = read_header(jpeg);
  if (!r) return r;
  // Same size as the last picture: no reallocation, no fill.
  rgb.resize(static_cast<std::size_t>(r.width) * r.height * 3);
  // Warnings (data cut short, a corrupt segment) stop the decode: what they would leave is partly
  // made-up grey, which must not be shown as a picture.
  if (tjDecompress2(handle_, jpeg.data(), jpeg.size(), rgb.data(), r.width, r.width * 3, r.height,
                    TJPF_RGB, TJFLAG_STOPONWARNING | TJFLAG_LIMITSCANS) != 0) {
    r = failure(JpegError::kCorrupt, "a damaged JPEG (" + std::to_string(jpeg.size()) + " bytes, " +
                                         std::to_string(r.width) + " x " +
                                         std::to_string(r.height) +
                                         " px): " + tjGetErrorStr2(handle_));
    renew_handle();
  }
  return r;
}

}  // namespace mavi::codec
