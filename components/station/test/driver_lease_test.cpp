#include "mavi/station/driver_lease.hpp"

#include <gtest/gtest.h>

namespace mavi::station {
namespace {

TEST(DriverLease, TheFirstToTakeDrivesAndTheOthersWatch) {
  DriverLease l;
  l.connect(1);
  l.connect(2);
  EXPECT_FALSE(l.driver());
  EXPECT_EQ(l.who_drives(1), "nobody drives: take control first");
  const auto first = l.take(1);
  EXPECT_TRUE(first.ok);
  EXPECT_TRUE(first.changed);
  EXPECT_TRUE(l.drives(1));
  const auto second = l.take(2);
  EXPECT_FALSE(second.ok);
  EXPECT_NE(second.reason.find("client 1 drives"), std::string::npos) << second.reason;
  EXPECT_TRUE(l.drives(1));
  const auto again = l.take(1);  // taking what it has: fine, no change
  EXPECT_TRUE(again.ok);
  EXPECT_FALSE(again.changed);
  EXPECT_FALSE(l.take(9).ok) << "not connected";
}

TEST(DriverLease, OnlyTheDriverReleasesOrHandsOver) {
  DriverLease l;
  for (ClientId c : {1, 2, 3}) l.connect(c);
  ASSERT_TRUE(l.take(1).ok);
  EXPECT_FALSE(l.release(2).ok);
  EXPECT_FALSE(l.hand_over(2, 3).ok);
  EXPECT_FALSE(l.hand_over(1, 7).ok) << "to a page that is not there";
  EXPECT_TRUE(l.drives(1));
  const auto h = l.hand_over(1, 2);
  EXPECT_TRUE(h.ok);
  EXPECT_TRUE(h.changed);
  EXPECT_TRUE(l.drives(2));
  EXPECT_FALSE(l.release(1).ok);
  const auto r = l.release(2);
  EXPECT_TRUE(r.ok && r.changed);
  EXPECT_FALSE(l.driver());
  EXPECT_TRUE(l.take(3).ok);
}

TEST(DriverLease, TheDriverGoingAwayFreesIt) {
  DriverLease l;
  l.connect(1);
  l.connect(2);
  ASSERT_TRUE(l.take(2).ok);
  const auto watcher = l.disconnect(1);
  EXPECT_FALSE(watcher.changed);
  EXPECT_TRUE(l.drives(2));
  const auto driver = l.disconnect(2);
  EXPECT_TRUE(driver.changed);
  EXPECT_FALSE(l.driver());
  EXPECT_TRUE(l.clients().empty());
}

}  // namespace
}  // namespace mavi::station
