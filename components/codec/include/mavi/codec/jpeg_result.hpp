#pragma once
// What a JPEG encode or decode gives back: success with the picture's size, or a typed failure
// with a sentence for the log. Bad input is a value here, never an exception or a crash: a
// picture off the network may be anything.
#include <string>

namespace mavi::codec {

enum class JpegError {
  kNone,
  kEmptyInput,   // no bytes at all
  kNotJpeg,      // the header does not parse: not a JPEG, or its first segments are damaged
  kUnsupported,  // a JPEG, but of a kind not taken (CMYK/YCCK)
  kTooLarge,     // its size is beyond the decoder's limit (nothing was allocated for it)
  kCorrupt,      // the header was good, the data after it is damaged or cut short
  kBadImage,     // encoding: the rgb8 buffer does not match its width and height
  kEncodeFailed  // encoding: libturbojpeg refused (its message says why)
};

struct JpegResult {
  JpegError error = JpegError::kNone;
  std::string message;        // empty on success
  int width = 0, height = 0;  // the picture's size, px (decoded, or encoded)

  bool ok() const { return error == JpegError::kNone; }
  explicit operator bool() const { return ok(); }
};

}  // namespace mavi::codec
