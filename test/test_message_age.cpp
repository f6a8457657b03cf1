#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "diff_drive_nav/core/message_age.h"

namespace diff_drive_nav
{
namespace
{
bool refusedFor(double stamp, double now, const std::string& reason)
{
  const std::string error = stalenessError(stamp, now, 1.0);
  return error.find(reason) != std::string::npos;
}

TEST(MessageAge, CurrentTimesAreAccepted)
{
  EXPECT_EQ(stalenessError(100.0, 100.0, 1.0), "");
  EXPECT_EQ(stalenessError(99.0, 100.0, 1.0), "");   // the bound itself
  EXPECT_EQ(stalenessError(100.5, 100.0, 1.0), "");  // a little ahead (clocks of two hosts)
  EXPECT_EQ(stalenessError(0.2, 0.5, 1.0), "");      // early simulated time
}

/// A latched plan or trajectory handed to a restarted node again.
TEST(MessageAge, ReplaysUnsetAndFutureTimesAreRefusedByName)
{
  EXPECT_TRUE(refusedFor(90.0, 100.0, "10 s in the past"));
  EXPECT_TRUE(refusedFor(98.9, 100.0, "in the past"));
  EXPECT_TRUE(refusedFor(0.0, 100.0, "not set"));
  EXPECT_TRUE(refusedFor(0.0, 0.5, "not set"));
  EXPECT_TRUE(refusedFor(1e9, 100.0, "in the future"));
  EXPECT_TRUE(refusedFor(NAN, 100.0, "not finite"));
}

/// A generator restarted within max_plan_age of the last plan.
TEST(MessageAge, CommandsFromBeforeTheStartAreReplays)
{
  EXPECT_EQ(predatesError(100.0, 100.0), "");  // made as the node started
  EXPECT_EQ(predatesError(100.5, 100.0), "");
  EXPECT_EQ(predatesError(99.5, 0.0), "");  // start unknown: the age rule alone
  const std::string why = predatesError(99.5, 100.0);
  EXPECT_NE(why.find("0.5 s before this node started"), std::string::npos) << why;
  EXPECT_NE(predatesError(NAN, 100.0), "") << "a NaN time must not pass";
}

}  // namespace
}  // namespace diff_drive_nav
