#include "mavi/station/binary_frame.hpp"

#include <gtest/gtest.h>

namespace mavi::station {
namespace {

TEST(BinaryFrame, LayoutIsKindPadLengthMetaPayload) {
  const std::vector<std::uint8_t> jpeg = {0xff, 0xd8, 0xff, 0xd9};
  const std::string meta = R"({"stream":"stereo/left"})";
  const auto f = encode_frame(FrameKind::kVideo, meta, jpeg);
  ASSERT_EQ(f.size(), 8 + meta.size() + jpeg.size());
  EXPECT_EQ(f[0], 1);
  EXPECT_EQ(f[1], 0);
  EXPECT_EQ(f[2], 0);
  EXPECT_EQ(f[3], 0);
  EXPECT_EQ(f[4], meta.size());  // little-endian u32
  EXPECT_EQ(f[5], 0);
  EXPECT_EQ(f[6], 0);
  EXPECT_EQ(f[7], 0);
  EXPECT_EQ(std::string(f.begin() + 8, f.begin() + 8 + static_cast<long>(meta.size())), meta);
  EXPECT_EQ(f[8 + meta.size()], 0xff);
  const auto d = decode_frame(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->kind, 1);
  EXPECT_EQ(d->meta, meta);
  EXPECT_EQ(std::vector<std::uint8_t>(d->payload.begin(), d->payload.end()), jpeg);
}

TEST(BinaryFrame, LongMetaAndEmptyPayload) {
  const std::string meta(70000, 'm');  // beyond 16 bits
  const auto f = encode_frame(FrameKind::kMap, meta, {});
  EXPECT_EQ(f[4], 70000 & 0xff);
  EXPECT_EQ(f[5], (70000 >> 8) & 0xff);
  EXPECT_EQ(f[6], 70000 >> 16);
  const auto d = decode_frame(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->kind, 2);
  EXPECT_EQ(d->meta.size(), 70000u);
  EXPECT_TRUE(d->payload.empty());
}

TEST(BinaryFrame, CutOrPaddedWrongFramesDoNotDecode) {
  auto f = encode_frame(FrameKind::kVideo, "{}", std::vector<std::uint8_t>{1, 2});
  EXPECT_FALSE(decode_frame(std::span(f).first(7)));
  EXPECT_FALSE(decode_frame(std::span(f).first(9))) << "meta cut short";
  f[2] = 1;
  EXPECT_FALSE(decode_frame(f));
}

}  // namespace
}  // namespace mavi::station
