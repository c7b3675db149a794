#include "mavi/station/command_watchdog.hpp"

#include <gtest/gtest.h>

namespace mavi::station {
namespace {

TEST(CommandWatchdog, SilenceAfterAMovingCommandGivesOneZero) {
  CommandWatchdog w(0.25);
  EXPECT_FALSE(w.expired(10));  // nothing sent yet: nothing to stop
  w.command(10.0, true);
  EXPECT_FALSE(w.expired(10.2));
  EXPECT_FALSE(w.expired(10.249));
  EXPECT_TRUE(w.expired(10.25));
  EXPECT_FALSE(w.expired(10.3)) << "one zero, then nothing";
  EXPECT_FALSE(w.expired(20));
}

TEST(CommandWatchdog, CommandsAt20HzKeepItQuiet) {
  CommandWatchdog w(0.25);
  for (int i = 0; i < 100; ++i) {
    w.command(i * 0.05, true);
    EXPECT_FALSE(w.expired(i * 0.05 + 0.049));
  }
}

TEST(CommandWatchdog, AZeroCommandIsItsOwnStop) {
  CommandWatchdog w(0.25);
  w.command(1.0, true);
  w.command(1.05, false);  // the page's release
  EXPECT_FALSE(w.expired(2.0));
  EXPECT_FALSE(w.cut());
}

TEST(CommandWatchdog, CuttingTheStreamStopsAMovingOneOnce) {
  CommandWatchdog w(0.25);
  w.command(1.0, true);
  EXPECT_TRUE(w.cut());
  EXPECT_FALSE(w.cut());
  EXPECT_FALSE(w.expired(5.0)) << "already stopped";
}

}  // namespace
}  // namespace mavi::station
