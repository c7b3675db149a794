// mavi_jpeg: round trips within the bound for their quality, buffers reused across frames, and
// every kind of bad input (empty, not a JPEG, cut short, damaged, too large, mismatched) a typed
// failure, never a crash.
#include <gtest/gtest.h>

#include <random>

#include "mavi/codec/jpeg_decoder.hpp"
#include "mavi/codec/jpeg_encoder.hpp"
#include "mavi/codec/testing/test_picture.hpp"

namespace mavi::codec {
namespace {

using testing::mean_abs_diff;
using testing::test_picture;

constexpr int kWidth = 640, kHeight = 480;

std::vector<std::uint8_t> encoded(const std::vector<std::uint8_t>& rgb, int width, int height,
                                  JpegEncoderOptions options = {}) {
  JpegEncoder encoder(options);
  std::vector<std::uint8_t> jpeg;
  const JpegResult r = encoder.encode(rgb, width, height, jpeg);
  EXPECT_TRUE(r) << r.message;
  return jpeg;
}

// Measured on test_picture (640 x 480, seeds 1..4, noise of +-1 level), 4:2:0: the mean absolute
// difference per sample after a round trip was 1.31-1.33 levels at quality 90 (27-29 kB),
// 1.64-1.68 at 75 (18-19 kB), 2.18-2.30 at 50 (13-14 kB); 4:4:4 at 90: 0.98-1.00 (37-40 kB).
// The bounds are those with a margin of about a tenth.
constexpr double kBoundQuality90 = 1.5;

TEST(JpegCodec, RoundTripKeepsTheSizeAndStaysWithinTheBoundForItsQuality) {
  const std::vector<std::pair<int, double>> bounds = {{90, kBoundQuality90}, {75, 1.9}, {50, 2.5}};
  JpegDecoder decoder;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const auto rgb = test_picture(kWidth, kHeight, seed);
    for (const auto& [quality, bound] : bounds) {
      const auto jpeg = encoded(rgb, kWidth, kHeight, {.quality = quality});
      std::vector<std::uint8_t> back;
      const JpegResult r = decoder.decode(jpeg, back);
      ASSERT_TRUE(r) << r.message;
      EXPECT_EQ(r.width, kWidth);
      EXPECT_EQ(r.height, kHeight);
      ASSERT_EQ(back.size(), rgb.size());
      const double diff = mean_abs_diff(rgb, back);
      EXPECT_LE(diff, bound) << "seed " << seed << " quality " << quality;
      RecordProperty("mad_q" + std::to_string(quality) + "_seed" + std::to_string(seed),
                     std::to_string(diff));
    }
  }
}

TEST(JpegCodec, HigherQualityIsCloserAndLarger) {
  const auto rgb = test_picture(kWidth, kHeight, 7);
  JpegDecoder decoder;
  double last_diff = 1e9;
  std::size_t last_size = 0;
  for (const int quality : {30, 60, 90, 98}) {
    const auto jpeg = encoded(rgb, kWidth, kHeight, {.quality = quality});
    std::vector<std::uint8_t> back;
    ASSERT_TRUE(decoder.decode(jpeg, back));
    const double diff = mean_abs_diff(rgb, back);
    EXPECT_LT(diff, last_diff) << "quality " << quality;
    EXPECT_GT(jpeg.size(), last_size) << "quality " << quality;
    last_diff = diff;
    last_size = jpeg.size();
  }
}

// 4:2:0 halves the chroma both ways: on sharp colour edges 4:4:4 is closer, and larger.
TEST(JpegCodec, FullChromaIsCloserThanSubsampledOnColourEdges) {
  const auto rgb = test_picture(kWidth, kHeight, 3);
  JpegDecoder decoder;
  std::vector<std::uint8_t> full, sub;
  const auto full_jpeg =
      encoded(rgb, kWidth, kHeight, {.quality = 90, .subsampling = ChromaSubsampling::k444});
  const auto sub_jpeg = encoded(rgb, kWidth, kHeight, {.quality = 90});
  ASSERT_TRUE(decoder.decode(full_jpeg, full));
  ASSERT_TRUE(decoder.decode(sub_jpeg, sub));
  EXPECT_LT(mean_abs_diff(rgb, full), mean_abs_diff(rgb, sub));
  EXPECT_GT(full_jpeg.size(), sub_jpeg.size());
}

// Sizes that are not whole 16 x 16 blocks (4:2:0's MCU), down to one pixel. The small ones are
// mostly edges (test_picture's objects are a fifth of its width), hence the looser bound.
TEST(JpegCodec, OddSizesRoundTrip) {
  JpegDecoder decoder;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {33, 17}, {641, 479}}) {
    const auto rgb = test_picture(w, h, 5);
    std::vector<std::uint8_t> back;
    const JpegResult r = decoder.decode(encoded(rgb, w, h), back);
    ASSERT_TRUE(r) << w << " x " << h << ": " << r.message;
    EXPECT_EQ(r.width, w);
    EXPECT_EQ(r.height, h);
    ASSERT_EQ(back.size(), rgb.size());
    EXPECT_LE(mean_abs_diff(rgb, back), w > 100 ? kBoundQuality90 : 10.0) << w << " x " << h;
  }
}

TEST(JpegCodec, ASteadyStreamDecodesIntoTheSameStorage) {
  JpegEncoder encoder;
  JpegDecoder decoder;
  std::vector<std::uint8_t> jpeg, rgb;
  ASSERT_TRUE(encoder.encode(test_picture(kWidth, kHeight, 1), kWidth, kHeight, jpeg));
  ASSERT_TRUE(decoder.decode(jpeg, rgb));
  const std::uint8_t* storage = rgb.data();
  const std::size_t capacity = rgb.capacity();
  for (std::uint32_t seed = 2; seed < 8; ++seed) {
    const auto picture = test_picture(kWidth, kHeight, seed);
    ASSERT_TRUE(encoder.encode(picture, kWidth, kHeight, jpeg));
    ASSERT_TRUE(decoder.decode(jpeg, rgb));
    EXPECT_EQ(rgb.data(), storage) << "frame " << seed;
    EXPECT_EQ(rgb.capacity(), capacity);
    EXPECT_LE(mean_abs_diff(picture, rgb), kBoundQuality90)
        << "it is this frame's picture, not the first's";
  }
}

TEST(JpegCodec, TheEncoderFillsTheCallersVectorInPlace) {
  JpegEncoder encoder;
  const auto rgb = test_picture(kWidth, kHeight, 2);
  std::vector<std::uint8_t> first, out;
  ASSERT_TRUE(encoder.encode(rgb, kWidth, kHeight, first));
  out.reserve(first.size());
  const std::uint8_t* storage = out.data();
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(encoder.encode(rgb, kWidth, kHeight, out));
    EXPECT_EQ(out.data(), storage);
    EXPECT_EQ(out, first) << "the same picture gives the same bytes";
  }
}

TEST(JpegCodec, AnEmptyInputIsRejected) {
  JpegDecoder decoder;
  std::vector<std::uint8_t> rgb(12, 7);
  const JpegResult r = decoder.decode({}, rgb);
  EXPECT_EQ(r.error, JpegError::kEmptyInput);
  EXPECT_FALSE(r.message.empty());
  EXPECT_EQ(rgb, std::vector<std::uint8_t>(12, 7)) << "untouched";
}

TEST(JpegCodec, BytesThatAreNoJpegAreRejected) {
  JpegDecoder decoder;
  std::vector<std::uint8_t> rgb;
  std::mt19937 rng(11);
  std::vector<std::uint8_t> noise(5000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  const std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13};
  const std::vector<std::uint8_t> soi_only = {0xff, 0xd8};
  for (const auto& bytes : {noise, png, soi_only}) {
    const JpegResult r = decoder.decode(bytes, rgb);
    EXPECT_EQ(r.error, JpegError::kNotJpeg) << r.message;
    EXPECT_NE(r.message.find("not a JPEG"), std::string::npos) << r.message;
    EXPECT_TRUE(rgb.empty());
  }
}

// Every cut of a picture, from one byte to all but the last: cut in its header it is no JPEG, cut
// in its data it is damaged; never a picture, never a crash.
TEST(JpegCodec, EveryTruncationIsRejected) {
  const auto jpeg = encoded(test_picture(64, 48, 4), 64, 48);
  JpegDecoder decoder;
  std::vector<std::uint8_t> rgb;
  int not_jpeg = 0, damaged = 0;
  for (std::size_t n = 1; n < jpeg.size(); ++n) {
    const JpegResult r = decoder.decode(std::span(jpeg).first(n), rgb);
    ASSERT_FALSE(r) << "cut at " << n << " of " << jpeg.size() << " bytes";
    not_jpeg += r.error == JpegError::kNotJpeg;
    damaged += r.error == JpegError::kCorrupt;
  }
  EXPECT_EQ(not_jpeg + damaged, static_cast<int>(jpeg.size()) - 1);
  EXPECT_GT(not_jpeg, 100) << "the header's tables are a few hundred bytes";
  EXPECT_GT(damaged, 100);
  EXPECT_TRUE(decoder.decode(jpeg, rgb)) << "the whole of it still decodes";
}

// libturbojpeg 2.1 leaves its handle mid-header after a bad header; the decoder renews it.
TEST(JpegCodec, AGoodPictureDecodesAfterABadHeader) {
  const auto rgb = test_picture(64, 48, 4);
  const auto jpeg = encoded(rgb, 64, 48);
  JpegDecoder decoder;
  std::vector<std::uint8_t> back;
  ASSERT_EQ(decoder.decode(std::span(jpeg).first(400), back).error, JpegError::kNotJpeg)
      << "cut inside its Huffman tables";
  const JpegResult r = decoder.decode(jpeg, back);
  ASSERT_TRUE(r) << r.message;
  EXPECT_LE(mean_abs_diff(rgb, back), 10.0);
}

// Bytes overwritten at random inside the picture: the decoder may or may not notice (entropy-coded
// data has little redundancy), but it gives either a picture of the header's size or a failure.
TEST(JpegCodec, DamagedBytesGiveAFailureOrAPictureOfItsSizeNeverACrash) {
  const auto jpeg = encoded(test_picture(160, 120, 6), 160, 120);
  JpegDecoder decoder;
  std::mt19937 rng(12);
  std::uniform_int_distribution<std::size_t> where(0, jpeg.size() - 1);
  int rejected = 0;
  for (int trial = 0; trial < 500; ++trial) {
    auto damaged = jpeg;
    for (int k = 0; k < 1 + trial % 8; ++k) damaged[where(rng)] = static_cast<std::uint8_t>(rng());
    std::vector<std::uint8_t> rgb;
    const JpegResult r = decoder.decode(damaged, rgb);
    if (r) {
      EXPECT_EQ(rgb.size(), static_cast<std::size_t>(r.width) * r.height * 3);
    } else {
      ++rejected;
      EXPECT_FALSE(r.message.empty());
    }
  }
  EXPECT_GT(rejected, 50);
  std::vector<std::uint8_t> rgb;
  EXPECT_TRUE(decoder.decode(jpeg, rgb)) << "the decoder is fine after them";
}

TEST(JpegCodec, APictureBeyondTheLimitIsRejectedBeforeAnyMemoryIsSized) {
  const auto jpeg = encoded(test_picture(100, 50, 8), 100, 50);
  JpegDecoder small({.max_width = 64, .max_height = 64});
  std::vector<std::uint8_t> rgb;
  const JpegResult r = small.decode(jpeg, rgb);
  EXPECT_EQ(r.error, JpegError::kTooLarge);
  EXPECT_NE(r.message.find("100 x 50"), std::string::npos) << r.message;
  EXPECT_EQ(rgb.capacity(), 0u);
  EXPECT_TRUE(JpegDecoder({.max_width = 100, .max_height = 50}).decode(jpeg, rgb))
      << "at the limit";

  // A small file whose frame header claims 60000 x 60000 px (the SOF0 segment's height and
  // width): the default limit (4096) turns it away from its header alone.
  auto huge = jpeg;
  bool patched = false;
  for (std::size_t i = 0; i + 8 < huge.size(); ++i) {
    if (huge[i] == 0xff && huge[i + 1] == 0xc0) {
      huge[i + 5] = 0xea;  // 60000 = 0xea60
      huge[i + 6] = 0x60;
      huge[i + 7] = 0xea;
      huge[i + 8] = 0x60;
      patched = true;
      break;
    }
  }
  ASSERT_TRUE(patched);
  JpegDecoder decoder;
  std::vector<std::uint8_t> none;
  const JpegResult big = decoder.decode(huge, none);
  EXPECT_EQ(big.error, JpegError::kTooLarge) << big.message;
  EXPECT_NE(big.message.find("60000 x 60000"), std::string::npos) << big.message;
  EXPECT_EQ(none.capacity(), 0u);
}

TEST(JpegCodec, ReadHeaderGivesTheSizeWithoutDecoding) {
  const auto jpeg = encoded(test_picture(320, 200, 9), 320, 200);
  JpegDecoder decoder;
  const JpegResult r = decoder.read_header(jpeg);
  ASSERT_TRUE(r) << r.message;
  EXPECT_EQ(r.width, 320);
  EXPECT_EQ(r.height, 200);
}

TEST(JpegCodec, TheEncoderRejectsAPictureThatDoesNotMatchItsSize) {
  JpegEncoder encoder;
  std::vector<std::uint8_t> out = {1, 2, 3};
  const std::vector<std::uint8_t> rgb(64 * 48 * 3, 100);
  JpegResult r = encoder.encode(rgb, 64, 47, out);
  EXPECT_EQ(r.error, JpegError::kBadImage);
  EXPECT_NE(r.message.find("has 9024 bytes, not 9216"), std::string::npos) << "it names the size";
  EXPECT_TRUE(out.empty());
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{0, 48}, {64, -1}, {70000, 1}}) {
    r = encoder.encode(rgb, w, h, out);
    EXPECT_EQ(r.error, JpegError::kBadImage) << w << " x " << h;
  }
  EXPECT_TRUE(encoder.encode(rgb, 64, 48, out)) << "and goes on after";
}

TEST(JpegCodec, AQualityOutsideOneToHundredIsAnError) {
  EXPECT_THROW(JpegEncoder({.quality = 0}), std::invalid_argument);
  EXPECT_THROW(JpegEncoder({.quality = 101}), std::invalid_argument);
  JpegEncoder encoder;
  EXPECT_THROW(encoder.set_options({.quality = -5}), std::invalid_argument);
  EXPECT_EQ(encoder.options().quality, 90) << "unchanged";
  EXPECT_THROW(JpegDecoder({.max_width = 0}), std::invalid_argument);
}

TEST(JpegCodec, AMovedCodecKeepsWorking) {
  JpegEncoder a;
  JpegEncoder encoder = std::move(a);
  JpegDecoder b;
  JpegDecoder decoder = std::move(b);
  const auto rgb = test_picture(32, 32, 10);
  std::vector<std::uint8_t> jpeg, back;
  ASSERT_TRUE(encoder.encode(rgb, 32, 32, jpeg));
  ASSERT_TRUE(decoder.decode(jpeg, back));
  EXPECT_EQ(back.size(), rgb.size());
}

}  // namespace
}  // namespace mavi::codec
