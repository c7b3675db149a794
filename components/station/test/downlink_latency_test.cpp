#include "mavi/station/downlink_latency.hpp"

#include <gtest/gtest.h>

namespace mavi::station {
namespace {

TEST(DownlinkLatency, TheMedianOfTheLastSecondThenEmpty) {
  DownlinkLatency d;
  EXPECT_FALSE(d.take_median(1.0));
  for (double l : {0.050, 0.060, 0.055, 0.900, 0.052}) d.add(0.5, l);  // one frame held up
  EXPECT_DOUBLE_EQ(*d.take_median(1.0), 0.055);
  EXPECT_FALSE(d.take_median(2.0)) << "taken";
  d.add(2.1, 0.04);
  d.add(2.2, 0.06);
  EXPECT_DOUBLE_EQ(*d.take_median(3.0), 0.05) << "even count: the mean of the middle two";
}

TEST(DownlinkLatency, SamplesOlderThanASecondAreDropped) {
  DownlinkLatency d;
  d.add(1.0, 0.5);
  d.add(2.5, 0.07);
  EXPECT_DOUBLE_EQ(*d.take_median(3.0), 0.07);
  d.add(3.5, 0.08);
  d.add(5.0, 0.09);  // after `now`: kept for the next
  EXPECT_DOUBLE_EQ(*d.take_median(4.0), 0.08);
  EXPECT_DOUBLE_EQ(*d.take_median(5.0), 0.09);
}

}  // namespace
}  // namespace mavi::station
